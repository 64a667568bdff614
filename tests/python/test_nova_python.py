"""The Python module against the command line: a tracker driven frame by frame from Python writes
the same files as `nova track` (kinematic on all shared KITTI sequences; lm on one when the LM
module is built), nova.evaluate equals `nova eval --json`, and bad input raises ValueError with the
one-line message while the interpreter carries on.

Run by ctest (tests/CMakeLists.txt) with NOVA_BIN, NOVA_SRC, NOVA_SHARED_DATA and PYTHONPATH set.
"""
import filecmp
import json
import os
import subprocess
import tempfile
import unittest

import numpy as np

import nova

NOVA_BIN = os.environ.get("NOVA_BIN", "build/apps/nova/nova")
SRC = os.environ.get("NOVA_SRC", ".")
KITTI = os.path.join(os.environ.get("NOVA_SHARED_DATA", "../shared/data"), "kitti-tracking-train")
PRESET = os.path.join(SRC, "configs", "kitti.yaml")


def cli(*args):
    return subprocess.run([NOVA_BIN, *args], check=True, capture_output=True, text=True, cwd=SRC)


def same_files(a, b):
    names = sorted(os.listdir(a))
    assert names == sorted(os.listdir(b)), (names, sorted(os.listdir(b)))
    _, mismatch, errors = filecmp.cmpfiles(a, b, names, shallow=False)
    return mismatch + errors


class Version(unittest.TestCase):
    def test_version_is_the_cli_version(self):
        self.assertIn("nova " + nova.__version__ + " ", cli("version").stdout)


@unittest.skipUnless(os.path.isdir(KITTI), "no shared KITTI data")
class FrameByFrameEqualsTheCli(unittest.TestCase):
    def track_both(self, scorer, sequences=None):
        tmp = tempfile.mkdtemp(prefix="nova-py-")
        cli_out, py_out = os.path.join(tmp, "cli"), os.path.join(tmp, "py")
        args = ["track", "--config", PRESET, "--data", KITTI, "--out", cli_out, "--scorer", scorer, "--quiet"]
        if sequences:
            args += ["--sequences", ",".join(sequences)]
        cli(*args)
        tracker = nova.Tracker(PRESET, scorer=scorer)
        results = []
        boxes = 0
        for seq in nova.read_kitti(KITTI, PRESET, sequences=sequences):
            tracker.reset(seq.name)
            for i in range(seq.num_frames):
                f = seq.frame(i)
                out = tracker.step(f["box"], f["label"], f["score"], timestamp=0.1 * i, box2d=f["box2d"],
                                   alpha=f["alpha"])
                self.assertEqual(out["box"].shape, (len(out["id"]), 7))
                boxes += len(out["id"])
            results.append(tracker.finish())
        nova.write_results(py_out, KITTI, results, PRESET)
        self.assertGreater(boxes, 1000)
        return cli_out, py_out

    def test_kinematic_all_sequences_byte_identical(self):
        cli_out, py_out = self.track_both("kinematic")
        self.assertEqual(len(os.listdir(py_out)), 10)
        self.assertEqual(same_files(cli_out, py_out), [])
        # And the evaluation of the Python output is `nova eval --json`'s, number for number.
        report_json = os.path.join(os.path.dirname(cli_out), "cli_eval.json")
        cli("eval", "--protocol", "kitti", "--gt", KITTI, "--results", cli_out, "--config", PRESET,
            "--json", report_json)
        with open(report_json) as f:
            want = json.load(f)
        got = nova.evaluate("kitti", KITTI, py_out, config=PRESET)
        self.assertEqual(got["settings"]["results"], py_out)
        got["settings"]["results"] = cli_out  # the one field that names the folder evaluated
        self.assertEqual(got, want)
        car = {m["name"]: m["value"] for m in next(c for c in got["classes"] if c["name"] == "Car")["metrics"]}
        self.assertGreater(car["sAMOTA"], 0.8)

    def test_lm_one_sequence_byte_identical(self):
        if "not built" in cli("version").stdout:
            self.skipTest("the LM module is not built")
        cli_out, py_out = self.track_both("lm", ["0005"])
        self.assertEqual(same_files(cli_out, py_out), [])


class Simulate(unittest.TestCase):
    def test_simulate_then_read_back(self):
        out = os.path.join(tempfile.mkdtemp(prefix="nova-py-sim-"), "sim")
        nova.simulate(os.path.join(SRC, "configs", "sim", "kitti_demo.yaml"), out, seed=7, scenes=2, format="kitti")
        seqs = nova.read_dataset(out, PRESET, detector="sim_ov", labels=True)
        self.assertEqual(len(seqs), 2)
        self.assertGreater(sum(len(s.frame(i)["score"]) for s in seqs for i in range(s.num_frames)), 10)
        with self.assertRaises(ValueError) as cm:
            nova.simulate(os.path.join(SRC, "configs", "sim", "kitti_demo.yaml"), out + "2", scenes=0)
        self.assertIn("--scenes", str(cm.exception))


class BadInputRaisesValueError(unittest.TestCase):
    def setUp(self):
        self.t = nova.Tracker(PRESET)
        self.box = np.array([[10.0, 0, -0.8, 4, 1.8, 1.5, 0]])

    def message(self, fn):
        with self.assertRaises(ValueError) as cm:
            fn()
        msg = str(cm.exception)
        self.assertNotIn("\n", msg)
        return msg

    def test_shapes_dtypes_nan_labels(self):
        t, box = self.t, self.box
        self.assertEqual(self.message(lambda: t.step(np.zeros((2, 6)), ["Car"] * 2, np.ones(2))),
                         "boxes: expected shape (N, 7), got (2, 6)")
        self.assertIn("2 rows, but boxes has 1", self.message(lambda: t.step(box, ["Car"], np.ones(2))))
        self.assertIn("1 labels", self.message(lambda: t.step(np.vstack([box, box]), ["Car"], np.ones(2))))
        self.assertIn("expected a numeric array", self.message(lambda: t.step(np.array([["a"] * 7]), ["Car"], [1.0])))
        nan = box.copy()
        nan[0, 0] = np.nan
        self.assertEqual(self.message(lambda: t.step(nan, ["Car"], np.ones(1))), "detection 0: box x is not finite")
        self.assertIn("label 'Zeppelin' is not a class", self.message(lambda: t.step(box, ["Zeppelin"], np.ones(1))))
        self.assertEqual(t.frames, 0)  # nothing refused was tracked
        out = t.step(box, ["Car"], np.array([3.0]))  # the interpreter and the tracker carry on
        self.assertEqual(list(out["id"]), [1])
        self.assertEqual(out["label"], ["car"])

    def test_bad_preset_and_scorer(self):
        self.assertIn("/no/such/preset.yaml", self.message(lambda: nova.Tracker("/no/such/preset.yaml")))
        self.assertIn("unknown scorer 'nope'", self.message(lambda: nova.Tracker(PRESET, scorer="nope")))
        self.assertIn("gt", self.message(lambda: nova.evaluate("kitti", "/no/such/gt", "/no/such/results",
                                                               config=PRESET)).lower())


if __name__ == "__main__":
    unittest.main()
