#!/usr/bin/env python3
"""Tears the thesis cube (scenes/cube_pull.json) apart with the csmfrac
Python module, prints each break as it happens, and saves a picture of
the pieces at the end with matplotlib.

  PYTHONPATH=build/python python3 examples/tear_cube.py [tear.png]
"""
import pathlib
import sys

import matplotlib
matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt
import numpy as np

import csmfrac

here = pathlib.Path(__file__).resolve().parent
out = sys.argv[1] if len(sys.argv) > 1 else "tear.png"
scene = csmfrac.load_scene(str(here.parent / "scenes" / "cube_pull.json"))
world = csmfrac.World.from_scene(scene)


def on_fracture(event):
    if event["new_pieces"]:
        print(f"t = {event['time']:.2f} s: piece {event['piece']} broke into {event['new_pieces']}")


world.set_fracture_listener(on_fracture)
for _ in range(scene.frames):
    world.step_frame()
print(f"{world.piece_count} pieces after {world.time:.2f} s")

surface = world.surface()
pos = world.positions
fig = plt.figure(figsize=(6, 6))
ax = fig.add_subplot(projection="3d")
colors = plt.cm.tab10(np.linspace(0, 1, 10))
for k, piece in enumerate(np.unique(surface["piece"])):
    tris = surface["triangles"][surface["piece"] == piece]
    ax.plot_trisurf(pos[:, 0], pos[:, 2], pos[:, 1], triangles=tris, color=colors[k % 10], linewidth=0.1,
                    edgecolor="k", alpha=0.9)
ax.set_title(f"cube_pull at t = {world.time:.1f} s: {world.piece_count} pieces")
ax.set_box_aspect((1, 1, 1))
fig.savefig(out, dpi=100)
print(f"saved {out}")
