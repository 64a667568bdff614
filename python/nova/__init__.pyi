# Type stubs for the nova Python module (python/nova_module.cpp, python/nova/__init__.py).
from typing import Any, Dict, List, Mapping, Optional, Sequence as Seq, Tuple

import numpy as np
import numpy.typing as npt

__version__: str

FloatArray = npt.NDArray[np.float64]
TrackDict = Dict[str, Any]  # id (M,) int64, box (M,7), label list[str], score (M,), state list[str]
FrameDict = Dict[str, Any]  # index int, box (N,7), label list[str], score (N,), box2d (N,4), alpha (N,)

class SequenceResult:
    name: str
    num_frames: int
    def frame(self, index: int) -> TrackDict: ...

class Sequence:
    name: str
    num_frames: int
    def frame(self, index: int) -> FrameDict: ...

class Tracker:
    frames: int
    scorer_description: str
    def __init__(self, preset: str, scorer: str = "kinematic", model: Optional[str] = None,
                 adapter: Optional[str] = None, options: Mapping[str, str] = ...,
                 allow_unlisted_labels: bool = False) -> None: ...
    def reset(self, sequence: str = "") -> None: ...
    def step(self, boxes: npt.ArrayLike, labels: Seq[str], scores: npt.ArrayLike, timestamp: float = 0.0,
             ego_pose: Optional[Tuple[float, float, float, float]] = None, box2d: Optional[npt.ArrayLike] = None,
             alpha: Optional[npt.ArrayLike] = None) -> TrackDict: ...
    def finish(self) -> SequenceResult: ...

def read_dataset(data: str, preset: str, format: Optional[str] = None, detector: str = "pointrcnn",
                 labels: bool = False, sequences: Optional[List[str]] = None) -> List[Sequence]: ...
def read_kitti(data: str, preset: str = "configs/kitti.yaml", detector: str = "pointrcnn", labels: bool = False,
               sequences: Optional[List[str]] = None) -> List[Sequence]: ...
def write_results(out: str, data: str, results: List[SequenceResult], preset: str,
                  format: Optional[str] = None) -> None: ...
def evaluate(protocol: str, gt: str, results: str, config: Optional[str] = None,
             extra_args: List[str] = ..., verbose: bool = False) -> Dict[str, Any]: ...
def simulate(preset: str, out: str, seed: int = 0, scenes: int = 10, format: str = "kitti",
             overwrite: bool = False, verbose: bool = False) -> None: ...
def track_sequence(tracker: Tracker, sequence: Sequence) -> SequenceResult: ...
