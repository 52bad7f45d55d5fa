#!/usr/bin/env python3
"""Writes SCENE without its lights and with its mirrors and glass made
plain: what the direct map alone computes (bench scripts compare the two).
   bench/plain_scene.py SCENE.json OUT.json
Mesh paths stay valid: OUT is written next to SCENE's folder's meshes only
if it sits in the same folder."""
import json
import sys

scene = json.load(open(sys.argv[1]))
scene["lights"] = []
for material in scene.get("materials", {}).values():
    material.pop("reflect", None)
    material.pop("transmit", None)
json.dump(scene, open(sys.argv[2], "w"))
