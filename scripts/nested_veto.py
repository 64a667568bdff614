#!/usr/bin/env python3
"""Nested out-of-fold choice of the LM's veto on the kinematic prior (KITTI).

For each fold of a finished `nova crossval` run (its OUT/summary.json names the folds, and
OUT/models/fold<k> holds the model trained on the other folds), every candidate veto is tried on
the fold's *training* sequences only, with the fold's own model; the choice follows a rule fixed
in advance: the highest sum of per-class sAMOTA among the vetoes that are at or above the
kinematic tracker on every class of those sequences (veto 0 is the kinematic tracker itself, so a
choice always exists). The held-out fold is then tracked once with the chosen veto, and the pooled
held-out results are evaluated once, against the kinematic tracker on the same sequences.

usage: nested_veto.py NOVA PRESET DATA CROSSVAL_OUT WORK_DIR [--vetoes 0,0.01,0.02,0.04]
Standard library only. Prints one line per fold and choice, then both evaluations.
"""
import argparse
import json
import os
import subprocess
import sys


def run(cmd):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        sys.exit("nested_veto.py: command failed (%d): %s\n%s" % (p.returncode, " ".join(cmd), p.stderr.strip()[-2000:]))
    return p.stdout


def gt_view(data, names, where):
    """A ground-truth folder holding only `names` (the protocol reads DIR/seqmap.txt)."""
    os.makedirs(where, exist_ok=True)
    with open(os.path.join(data, "seqmap.txt")) as f:
        lines = [l for l in f if l.split() and l.split()[0] in names]
    with open(os.path.join(where, "seqmap.txt"), "w") as f:
        f.writelines(lines)
    for sub in ("label_02", "calib"):
        link = os.path.join(where, sub)
        if not os.path.exists(link):
            os.symlink(os.path.abspath(os.path.join(data, sub)), link)
    return where


def samota(nova, preset, gt, results, json_path):
    run([nova, "eval", "--protocol", "kitti", "--gt", gt, "--results", results, "--config", preset,
         "--json", json_path, "--no-per-sequence"])
    with open(json_path) as f:
        rep = json.load(f)
    out = {}
    for row in rep["classes"] + rep["aggregates"]:
        for m in row["metrics"]:
            if m["name"] in ("sAMOTA", "HOTA", "IDS", "FRAG", "GT"):
                out.setdefault(row["name"], {})[m["name"]] = m["value"]
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("nova")
    ap.add_argument("preset")
    ap.add_argument("data")
    ap.add_argument("crossval_out")
    ap.add_argument("work")
    ap.add_argument("--vetoes", default="0,0.01,0.02,0.04")
    a = ap.parse_args()
    vetoes = [float(v) for v in a.vetoes.split(",")]
    with open(os.path.join(a.crossval_out, "summary.json")) as f:
        folds = json.load(f)["folds"]
    classes = ("Car", "Pedestrian", "Cyclist")
    pooled = os.path.join(a.work, "pooled_lm")
    for k, held in enumerate(folds):
        training = [s for j, f in enumerate(folds) if j != k for s in f]
        model = os.path.join(a.crossval_out, "models", "fold%d" % (k + 1))
        gt = gt_view(a.data, set(training), os.path.join(a.work, "fold%d" % (k + 1), "gt"))
        base_dir = os.path.join(a.work, "fold%d" % (k + 1), "kinematic")
        run([a.nova, "track", "--config", a.preset, "--data", a.data, "--sequences", ",".join(training),
             "--scorer", "kinematic", "--out", base_dir, "--quiet"])
        base = samota(a.nova, a.preset, gt, base_dir, base_dir + ".json")
        best, best_sum = 0.0, None
        for v in vetoes:
            if v == 0:
                got = base
            else:
                d = os.path.join(a.work, "fold%d" % (k + 1), "veto%g" % v)
                run([a.nova, "track", "--config", a.preset, "--data", a.data, "--sequences", ",".join(training),
                     "--scorer", "lm", "--model", model, "--scorer-opt", "veto=%g" % v, "--out", d, "--quiet"])
                got = samota(a.nova, a.preset, gt, d, d + ".json")
            ok = all(got[c]["sAMOTA"] >= base[c]["sAMOTA"] for c in classes if base.get(c, {}).get("GT", 0) > 0)
            total = sum(got[c]["sAMOTA"] for c in classes if c in got)
            print("fold %d veto %-5g training-fold sAMOTA %s%s" % (
                k + 1, v, " ".join("%s %.2f" % (c, 100 * got[c]["sAMOTA"]) for c in classes if c in got),
                "" if ok else "  (below kinematic)"), flush=True)
            if ok and (best_sum is None or total > best_sum + 1e-12):
                best, best_sum = v, total
        print("fold %d: chose veto %g; tracking held-out %s" % (k + 1, best, " ".join(held)), flush=True)
        if best == 0:
            run([a.nova, "track", "--config", a.preset, "--data", a.data, "--sequences", ",".join(held),
                 "--scorer", "kinematic", "--out", pooled, "--quiet"])
        else:
            run([a.nova, "track", "--config", a.preset, "--data", a.data, "--sequences", ",".join(held),
                 "--scorer", "lm", "--model", model, "--scorer-opt", "veto=%g" % best, "--out", pooled, "--quiet"])
    kin = os.path.join(a.work, "pooled_kinematic")
    run([a.nova, "track", "--config", a.preset, "--data", a.data, "--scorer", "kinematic", "--out", kin, "--quiet"])
    for name, d in (("kinematic", kin), ("lm, nested veto", pooled)):
        r = samota(a.nova, a.preset, a.data, d, d + ".json")
        print("%-16s %s" % (name, "  ".join("%s %.2f / HOTA %.2f / IDS %d / FRAG %d" % (
            c, 100 * r[c]["sAMOTA"], 100 * r[c]["HOTA"], r[c]["IDS"], r[c]["FRAG"]) for c in classes)))


if __name__ == "__main__":
    main()
