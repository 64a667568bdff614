#!/usr/bin/env python3
"""Per-frame overhead of the Python path against the command line, kinematic tracker.

Usage: PYTHONPATH=build/python /usr/bin/python3 scripts/bench_python.py [NOVA_BIN] [KITTI_DIR] [REPEATS]

Both sides track the same frames: the CLI is `nova track --scorer kinematic`, whose own timer
covers tracking only (not reading or writing); the Python side times Tracker.step over frames
already held as numpy arrays (what a Python user has from their detector), finish() included.
Prints min / median / max frames/s of each over REPEATS runs, interleaved, and the ratio of
medians (Python / CLI).
"""
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

import nova

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
NOVA = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build", "apps", "nova", "nova")
DATA = sys.argv[2] if len(sys.argv) > 2 else os.path.join(ROOT, "..", "shared", "data", "kitti-tracking-train")
REPEATS = int(sys.argv[3]) if len(sys.argv) > 3 else 5
PRESET = os.path.join(ROOT, "configs", "kitti.yaml")


def cli_fps():
    with tempfile.TemporaryDirectory() as out:
        r = subprocess.run([NOVA, "track", "--config", PRESET, "--data", DATA, "--out", out, "--scorer", "kinematic"],
                           check=True, capture_output=True, text=True)
    m = re.search(r"(\d+) frames: read [\d.]+ s, tracked ([\d.]+) s", r.stderr)
    return int(m.group(1)) / float(m.group(2))


def python_fps(frames_by_seq, tracker):
    n = 0
    t0 = time.perf_counter()
    for name, frames in frames_by_seq:
        tracker.reset(name)
        for f in frames:
            tracker.step(f["box"], f["label"], f["score"], box2d=f["box2d"], alpha=f["alpha"])
        tracker.finish()
        n += len(frames)
    return n / (time.perf_counter() - t0)


def main():
    seqs = nova.read_kitti(DATA, PRESET)
    frames_by_seq = [(s.name, [s.frame(i) for i in range(s.num_frames)]) for s in seqs]
    tracker = nova.Tracker(PRESET)
    total = sum(len(f) for _, f in frames_by_seq)
    cli, py = [], []
    for _ in range(REPEATS):
        cli.append(cli_fps())
        py.append(python_fps(frames_by_seq, tracker))
    for name, v in (("cli (nova track)", cli), ("python (Tracker.step)", py)):
        print(f"{name:22s} frames/s min {min(v):9.0f}  median {statistics.median(v):9.0f}  max {max(v):9.0f}")
    print(f"{total} frames x {REPEATS} runs; python / cli (medians): {statistics.median(py) / statistics.median(cli):.3f}")


if __name__ == "__main__":
    main()
