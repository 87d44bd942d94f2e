#!/usr/bin/env python3
"""What the Python module adds to a step: cube_pull (300 frames) stepped
from Python, each step_frame timed from Python and compared with the time
the library measured inside it (World.last_frame_ms), in the same run.

  PYTHONPATH=build/python /usr/bin/python3 scripts/python-overhead.py [--frames N] [--hold-view]

--hold-view keeps each frame's positions view alive across the next
step_frame, as a loop that plots `x = world.positions` does: each
step_frame's first step then moves the world to copies of its arrays, so
the view stays valid (docs/python.md).
"""
import argparse
import pathlib
import time

import csmfrac

parser = argparse.ArgumentParser()
parser.add_argument("--frames", type=int, default=300)
parser.add_argument("--hold-view", action="store_true")
args = parser.parse_args()
root = pathlib.Path(__file__).resolve().parent.parent
scene = csmfrac.load_scene(str(root / "scenes" / "cube_pull.json"), [f"frames={args.frames}"])
world = csmfrac.World.from_scene(scene)
python_ms = library_ms = 0.0
view = None
for _ in range(scene.frames):
    t0 = time.perf_counter()
    world.step_frame()
    python_ms += (time.perf_counter() - t0) * 1000.0
    library_ms += world.last_frame_ms
    if args.hold_view:
        view = world.positions
n = scene.frames
print(f"cube_pull, {n} frames, {world.piece_count} pieces at the end"
      + (", a positions view held across each step" if args.hold_view else ""))
print(f"  from Python:        {python_ms / n:8.3f} ms/frame")
print(f"  inside the library: {library_ms / n:8.3f} ms/frame")
print(f"  Python adds:        {(python_ms - library_ms) / n * 1000.0:8.1f} us/frame "
      f"({(python_ms - library_ms) / library_ms * 100.0:.2f}%)")
