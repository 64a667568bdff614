#!/usr/bin/env python3
"""Labels a `nova track --pair-log` CSV with KITTI ground truth and says how well the LM's p_yes
separates the real association decisions, per class.

    python3 scripts/pair_log_vs_gt.py KITTI_DIR PAIRS.csv

A pair is "true" when the candidate is the track's object: the candidate's nearest same-frame
ground-truth centre (bird's-eye view, LiDAR frame, within --det-radius m) has the same track id as
the one nearest the track's predicted centre (within --track-radius m). Pairs whose track is near
no ground truth (clutter tracks) get no label and are only counted. The radii make this an
approximation: a true detection localised worse than --det-radius counts as "false".

Per class it prints the labelled pairs, the true / false split, the ROC-AUC of p_refiner (true
pairs should score higher), and what the veto did: how many pairs it rejected, how many of those
were false, and the share of false and of true pairs it rejected. Then the same ROC-AUC for the
prior's own p_prior on the same pairs (does the LM know something the geometry does not?), and the
false pairs split into clutter (the candidate is near no ground truth) and other objects. Rows of rescue questions
(`question` = rescue: pairs the kinematic scorer rejected) are left out. Standard library only.
"""
import argparse
import csv
import math
import os
import sys


def read_calib(path):
    cal = {}
    with open(path) as f:
        for n, line in enumerate(f, 1):
            if ":" not in line:
                continue
            key, values = line.split(":", 1)
            try:
                cal[key.strip()] = [float(x) for x in values.split()]
            except ValueError:
                sys.exit(f"{path}:{n}: non-numeric calibration value")
    for key, size in (("R0_rect", 9), ("Tr_velo_to_cam", 12)):
        if len(cal.get(key, [])) != size:
            sys.exit(f"{path}: {key}: expected {size} numbers")
    return cal


def inverse3(m):
    a, b, c = m[0]
    d, e, f = m[1]
    g, h, i = m[2]
    det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)
    return [[(e * i - f * h) / det, (c * h - b * i) / det, (b * f - c * e) / det],
            [(f * g - d * i) / det, (a * i - c * g) / det, (c * d - a * f) / det],
            [(d * h - e * g) / det, (b * g - a * h) / det, (a * e - b * d) / det]]


def times(m, v):
    return [sum(m[r][k] * v[k] for k in range(3)) for r in range(3)]


def gt_centres(kitti_dir, sequence):
    """{frame: [(track id, x, y)]}: label_02 box centres moved to the LiDAR frame (as nova reads them)."""
    cal = read_calib(os.path.join(kitti_dir, "calib", sequence + ".txt"))
    r0_inv = inverse3([cal["R0_rect"][0:3], cal["R0_rect"][3:6], cal["R0_rect"][6:9]])
    tr = cal["Tr_velo_to_cam"]
    rot_inv = inverse3([tr[0:3], tr[4:7], tr[8:11]])
    shift = [tr[3], tr[7], tr[11]]
    out = {}
    path = os.path.join(kitti_dir, "label_02", sequence + ".txt")
    with open(path) as f:
        for n, line in enumerate(f, 1):
            field = line.split()
            if len(field) < 17:
                sys.exit(f"{path}:{n}: expected 17 fields, got {len(field)}")
            if field[2] == "DontCare":
                continue
            try:
                frame, tid = int(field[0]), int(field[1])
                h, x, y, z = (float(field[k]) for k in (10, 13, 14, 15))
            except ValueError:
                sys.exit(f"{path}:{n}: non-numeric field")
            cam = times(r0_inv, [x, y - h / 2, z])  # box centre, unrectified camera frame
            lidar = times(rot_inv, [cam[k] - shift[k] for k in range(3)])
            out.setdefault(frame, []).append((tid, lidar[0], lidar[1]))
    return out


def nearest_id(centres, x, y, radius):
    best = None
    for tid, gx, gy in centres:
        d = math.hypot(gx - x, gy - y)
        if d <= radius and (best is None or d < best[0]):
            best = (d, tid)
    return None if best is None else best[1]


def roc_auc(pos, neg):
    """Mann-Whitney U / (|pos| |neg|), ties counted half."""
    values = sorted([(v, 1) for v in pos] + [(v, 0) for v in neg])
    rank_sum, i = 0.0, 0
    while i < len(values):
        j = i
        while j < len(values) and values[j][0] == values[i][0]:
            j += 1
        rank_sum += (i + j + 1) / 2 * sum(1 for k in range(i, j) if values[k][1])
        i = j
    return (rank_sum - len(pos) * (len(pos) + 1) / 2) / (len(pos) * len(neg))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("kitti_dir", help="KITTI tracking folder (calib/, label_02/)")
    ap.add_argument("pair_log", help="CSV from nova track --pair-log")
    ap.add_argument("--det-radius", type=float, default=1.0, help="[m] candidate to its ground truth")
    ap.add_argument("--track-radius", type=float, default=1.5, help="[m] track prediction to its ground truth")
    a = ap.parse_args()
    centres, rows, unlabelled = {}, [], 0
    with open(a.pair_log) as f:
        reader = csv.DictReader(f)
        need = {"sequence", "frame", "label", "p_prior", "p_refiner", "vetoed", "track_x", "track_y", "det_x", "det_y"}
        if not need <= set(reader.fieldnames or []):
            sys.exit(f"{a.pair_log}:1: not a nova pair log (columns {sorted(need)})")
        for n, r in enumerate(reader, 2):
            if r.get("question", "veto") == "rescue":
                continue  # a pair the prior rejected: not one the veto could have refused
            try:
                frame = int(r["frame"])
                p, vetoed, p_prior = float(r["p_refiner"]), r["vetoed"] == "1", float(r["p_prior"])
                tx, ty, dx, dy = (float(r[k]) for k in ("track_x", "track_y", "det_x", "det_y"))
            except (TypeError, ValueError):
                sys.exit(f"{a.pair_log}:{n}: malformed row")
            seq = r["sequence"]
            if seq not in centres:
                centres[seq] = gt_centres(a.kitti_dir, seq)
            here = centres[seq].get(frame, [])
            track_id = nearest_id(here, tx, ty, a.track_radius)
            if track_id is None:
                unlabelled += 1
                continue
            det_id = nearest_id(here, dx, dy, a.det_radius)
            rows.append((r["label"], track_id == det_id, p, vetoed, p_prior, det_id is None))
    print(f"{len(rows)} labelled pairs, {unlabelled} on tracks near no ground truth")
    for cls in sorted({x[0] for x in rows}) + ["all"]:
        sub = [x for x in rows if cls == "all" or x[0] == cls]
        pos = [x[2] for x in sub if x[1]]
        neg = [x[2] for x in sub if not x[1]]
        vetoed = [x for x in sub if x[3]]
        false_vetoed = sum(1 for x in vetoed if not x[1])
        auc = f"{roc_auc(pos, neg):.3f}" if pos and neg else "n/a"
        prior_pos = [x[4] for x in sub if x[1]]
        prior_neg = [x[4] for x in sub if not x[1]]
        prior_auc = f"{roc_auc(prior_pos, prior_neg):.3f}" if pos and neg else "n/a"
        clutter = sum(1 for x in sub if not x[1] and x[5])
        print(f"{cls:10s} pairs {len(sub):6d}  true {len(pos):6d}  false {len(neg):5d}  AUC {auc}  "
              f"vetoed {len(vetoed):4d} (false {false_vetoed:4d})  "
              f"share of false vetoed {false_vetoed / max(1, len(neg)):.3f}  "
              f"share of true vetoed {(len(vetoed) - false_vetoed) / max(1, len(pos)):.4f}  "
              f"prior-AUC {prior_auc}  false: clutter {clutter} other {len(neg) - clutter}")


if __name__ == "__main__":
    main()
