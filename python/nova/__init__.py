"""nova: open-vocabulary 3D multi-object tracking (NOVA) from Python.

A box is one row ``[x, y, z, l, w, h, yaw]`` in the association frame of the preset's data
(LiDAR-like: x forward, y left, z up, box centre; metres, radians). Errors in input (array shapes,
dtypes, NaN boxes, unknown labels) and in presets raise ``ValueError`` with nova's one-line message.

    import nova
    seqs = nova.read_dataset("kitti-tracking-train", "configs/kitti.yaml", sequences=["0000"])
    tracker = nova.Tracker("configs/kitti.yaml")
    for seq in seqs:
        tracker.reset(seq.name)
        for i in range(seq.num_frames):
            f = seq.frame(i)
            tracks = tracker.step(f["box"], f["label"], f["score"], box2d=f["box2d"], alpha=f["alpha"])
        result = tracker.finish()
"""
from ._nova import (  # noqa: F401  (the compiled core)
    Sequence,
    SequenceResult,
    Tracker,
    __version__,
    evaluate,
    read_dataset,
    simulate,
    write_results,
)


def read_kitti(data, preset="configs/kitti.yaml", detector="pointrcnn", labels=False, sequences=None):
    """Read a KITTI tracking folder (seqmap.txt, calib/, detections/<detector>/) as Sequences."""
    return read_dataset(data, preset, format="kitti", detector=detector, labels=labels, sequences=sequences)


def track_sequence(tracker, sequence):
    """Track every frame of a Sequence with `tracker` (reset first); returns its SequenceResult."""
    tracker.reset(sequence.name)
    for i in range(sequence.num_frames):
        f = sequence.frame(i)
        tracker.step(f["box"], f["label"], f["score"], box2d=f["box2d"], alpha=f["alpha"])
    return tracker.finish()


__all__ = [
    "Sequence", "SequenceResult", "Tracker", "__version__", "evaluate", "read_dataset", "read_kitti",
    "simulate", "track_sequence", "write_results",
]
