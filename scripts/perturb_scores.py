#!/usr/bin/env python3
"""Multiplies every score in a folder of KITTI tracking results by 1 + scale·u (u uniform in
[-1, 1], one draw per row), to measure how much the protocol's numbers depend on float rounding
rather than on the tracker: at scale 1e-12 no two tracks change order, yet AB3DMOT's evaluator
(nova eval --score-sum sequential) re-averages track means and drops the ones that drift
(docs/experiments/lm_tracking.md).

    python3 scripts/perturb_scores.py RESULTS_DIR OUT_DIR [--seed N] [--scale S]
    nova eval --protocol kitti --gt KITTI_DIR --results OUT_DIR

Only the 18th field (the score) changes; rows without one are copied as they are. A malformed
score is a one-line error naming the file and line, and nothing is written. Standard library only.
"""
import argparse
import math
import os
import random
import shutil
import sys
import tempfile


def perturb_file(path, rng, scale):
    out = []
    with open(path) as f:
        for n, line in enumerate(f, 1):
            fields = line.split()
            if len(fields) < 18:
                out.append(line.rstrip("\n"))
                continue
            try:
                score = float(fields[17])
            except ValueError:
                raise ValueError(f"{path}:{n}: score '{fields[17]}' is not a number")
            if not math.isfinite(score):
                raise ValueError(f"{path}:{n}: score '{fields[17]}' is not finite")
            fields[17] = repr(score * (1.0 + scale * rng.uniform(-1.0, 1.0)))
            out.append(" ".join(fields))
    return "\n".join(out) + ("\n" if out else "")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("results", help="folder of KITTI tracking results (<seq>.txt)")
    ap.add_argument("out", help="folder to write the perturbed files to (must not exist)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--scale", type=float, default=1e-12, help="relative size of the perturbation")
    a = ap.parse_args()
    if not os.path.isdir(a.results):
        sys.exit(f"perturb_scores: {a.results}: not a folder")
    if os.path.exists(a.out):
        sys.exit(f"perturb_scores: {a.out}: already exists")
    if not (a.scale >= 0 and math.isfinite(a.scale)):
        sys.exit("perturb_scores: --scale must be a finite number >= 0")
    rng = random.Random(a.seed)
    names = sorted(n for n in os.listdir(a.results) if n.endswith(".txt"))
    if not names:
        sys.exit(f"perturb_scores: {a.results}: no <seq>.txt files")
    try:
        texts = {n: perturb_file(os.path.join(a.results, n), rng, a.scale) for n in names}
    except ValueError as e:
        sys.exit(f"perturb_scores: {e}")
    # Written next to the destination and renamed, so a failure leaves nothing behind.
    tmp = tempfile.mkdtemp(prefix=".perturb_", dir=os.path.dirname(os.path.abspath(a.out)))
    try:
        for n, text in texts.items():
            with open(os.path.join(tmp, n), "w") as f:
                f.write(text)
        os.rename(tmp, a.out)
    except OSError as e:
        shutil.rmtree(tmp, ignore_errors=True)
        sys.exit(f"perturb_scores: {a.out}: {e}")
    print(f"perturbed {sum(t.count(chr(10)) for t in texts.values())} rows in {len(names)} files "
          f"(scale {a.scale:g}, seed {a.seed}) into {a.out}")


if __name__ == "__main__":
    main()
