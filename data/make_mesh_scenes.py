#!/usr/bin/python3
"""Writes mesh-scenes/*.json: each mesh of meshes/cgal/ scaled to 2 units tall-ish,
standing on a floor quad, two point lights, perspective camera framing it.
Deterministic. Run from anywhere: /usr/bin/python3 make_mesh_scenes.py"""
import json, math, os, struct

HERE = os.path.dirname(os.path.abspath(__file__))
MESHES = [  # scene name, file, rotate_deg (contract order Rz*Ry*Rx), azimuth, elevation, backfaces
    ('diplodocus', 'diplodocus.off', [0, 0, 0], 30, 15, 'culled'),
    ('man', 'man.off', [-90, 0, 0], 25, 10, 'culled'),
    ('bear', 'bear.off', [0, 0, 0], 30, 15, 'culled'),
    ('mannequin-devil', 'mannequin-devil.off', [0, 0, 0], 200, 10, 'visible'),
    ('camel', 'camel.off', [0, 0, 0], 35, 15, 'culled'),
    ('turbine', 'turbine.off', [0, 0, 0], 35, 30, 'culled'),
    ('lion-head', 'lion-head.off', [0, 0, 0], 20, 10, 'culled'),
    ('mech-holes-shark', 'mech-holes-shark.off', [0, 0, 0], 40, 35, 'culled'),
    ('refined-elephant', 'refined_elephant.off', [-90, 0, 0], 35, 20, 'culled'),
    ('pig', 'pig.stl', [-90, 0, 0], 30, 20, 'visible'),
]
SIZES = [(320, 240, ''), (1280, 960, '-1280')]

def load(path):
    if path.endswith('.stl'):
        d = open(path, 'rb').read(); n = struct.unpack('<I', d[80:84])[0]
        return [struct.unpack('<3f', d[84 + 50*i + 12 + 12*k: 84 + 50*i + 24 + 12*k]) for i in range(n) for k in range(3)]
    toks = [t for line in open(path) for t in line.split('#')[0].split()]
    nv = int(toks[1]); return [tuple(float(x) for x in toks[4 + 3*i: 7 + 3*i]) for i in range(nv)]

def rot(p, deg):
    x, y, z = p; ax, ay, az = (math.radians(a) for a in deg)
    y, z = y*math.cos(ax) - z*math.sin(ax), y*math.sin(ax) + z*math.cos(ax)
    x, z = x*math.cos(ay) + z*math.sin(ay), -x*math.sin(ay) + z*math.cos(ay)
    x, y = x*math.cos(az) - y*math.sin(az), x*math.sin(az) + y*math.cos(az)
    return (x, y, z)

def g(x): return float('%.9g' % x)

for name, file, r, azim, elev, backfaces in MESHES:
    P = [rot(p, r) for p in load(os.path.join(HERE, 'meshes', 'cgal', file))]
    lo = [min(p[k] for p in P) for k in range(3)]; hi = [max(p[k] for p in P) for k in range(3)]
    s = 2.0 / max(hi[k] - lo[k] for k in range(3))
    t = [-(lo[0] + hi[0])/2*s, -lo[1]*s, -(lo[2] + hi[2])/2*s]
    lo = [lo[k]*s + t[k] for k in range(3)]; hi = [hi[k]*s + t[k] for k in range(3)]
    ext = 2.2*max(hi[0] - lo[0], hi[2] - lo[2])
    c = [(lo[k] + hi[k])/2 for k in range(3)]
    rad = 0.5*math.dist(lo, hi); dist = 1.15*rad/math.sin(math.radians(20))
    a, e = math.radians(azim), math.radians(elev)
    eye = [c[0] + dist*math.cos(e)*math.sin(a), c[1] + dist*math.sin(e), c[2] + dist*math.cos(e)*math.cos(a)]
    sz = max(hi[k] - lo[k] for k in range(3))
    lights = [{'type': 'point', 'position': [g(lo[0] - 0.8*sz), g(hi[1] + 2*sz), g(hi[2] + 1.2*sz)], 'color': [1, 1, 1], 'intensity': 1},
              {'type': 'point', 'position': [g(hi[0] + 1.5*sz), g(hi[1] + sz), g(lo[2] - 0.5*sz)], 'color': [0.6, 0.6, 0.7], 'intensity': 0.5}]
    for w, h, suffix in SIZES:
        scene = {'camera': {'eye': [g(v) for v in eye], 'look_at': [g(v) for v in c], 'up': [0, 1, 0],
                            'fov_y_deg': 40, 'width': w, 'height': h, 'near': 0.001},
                 'background': [0.05, 0.05, 0.1], 'lights': lights,
                 'materials': {'floor': {'color': [0.55, 0.55, 0.5]}, 'body': {'color': [0.85, 0.45, 0.2]}},
                 'objects': [{'name': 'floor', 'material': 'floor',
                              'polygons': [[[-g(ext), 0, -g(ext)], [-g(ext), 0, g(ext)], [g(ext), 0, g(ext)], [g(ext), 0, -g(ext)]]]},
                             {'name': name, 'material': 'body', 'mesh': '../meshes/cgal/' + file, 'backfaces': backfaces,
                              'transform': {'scale': g(s), 'rotate_deg': r, 'translate': [g(v) for v in t]}}]}
        with open(os.path.join(HERE, 'mesh-scenes', name + suffix + '.json'), 'w') as fh:
            json.dump(scene, fh, indent=1)
