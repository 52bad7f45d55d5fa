#!/usr/bin/env python3
"""A valid map of N x N unit-square regions (N*N regions, one face each),
written straight to a file: the large maps of bench/check_bench.sh.
    bench/grid_map.py N OUT.json"""
import sys

n = int(sys.argv[1])
with open(sys.argv[2], 'w') as out:
    out.write('{"format": "faisceau-map", "version": 1, "width": %d, "height": %d, '
              '"background": [0, 0, 0], "lights": 0, "regions": [\n' % (n, n))
    for j in range(n):
        rows = []
        for i in range(n):
            k = j * n + i
            # Outer rings turn clockwise on screen (y down): positive area.
            rows.append('{"id": %d, "path": [{"face": %d, "object": "grid", "event": "eye"}], '
                        '"color": [0.5, 0.5, 0.5], "rings": [[[%d, %d], [%d, %d], [%d, %d], [%d, %d]]]}'
                        % (k, k, i, j + 1, i, j, i + 1, j, i + 1, j + 1))
        out.write(',\n'.join(rows) + (',\n' if j + 1 < n else '\n'))
    out.write(']}\n')
