"""Type stubs of adaseg._core, the C++ core's bindings (python/src/bindings.cpp).

Units: sigma is a normal threshold on the 1 - |cos(angle)| scale, in (0, 1]; alpha and
distances (diversity) are in the cloud's units; density (rho) is dimensionless (>= 1).
"""

from typing import Any, Callable, Dict, List, Optional, Tuple

import numpy as np
import numpy.typing as npt

__version__: str
min_point_count: int
#: The words each enumeration option takes (the command line's).
CHOICES: Dict[str, List[str]]

class Cancelled(KeyboardInterrupt):
    """The run was stopped: the progress callback returned False."""

class InputError(OSError, ValueError):
    """A file that cannot be read: the message names it and what is wrong."""

ProgressCallback = Optional[Callable[[str, float], Optional[bool]]]

class Params:
    """adaseg::Params. Enumerations are words: normal_method 'pca'|'robust'|'ceres',
    relocation 'off'|'on', curvature_gain 'one'|'printed', connectivity 'mutual'|'own',
    normal_reference 'current'|'segment', small_segments 'merge'|'unassign'|'keep'."""

    sigma: Optional[float]  # None: automatic (sigma_factor x normal spread)
    sigma_factor: float
    threads: int  # 0: OpenMP's default
    normal_method: str
    residual_scale: float  # robust_normals.residual_scale
    robust_max_iterations: int  # robust_normals.max_iterations
    robust_tolerance: float  # robust_normals.tolerance
    reweighting: str  # robust_normals.reweighting: 'welsch' or 'stationary'
    relocation: str
    curvature_gain: str
    connectivity: str
    normal_reference: str
    small_segments: str
    min_segment_neighbourhoods: float
    min_isolated_neighbourhoods: float
    max_neighbour_bytes: int
    normal_weight_width: float  # radius.normal_weight_width, on the 1 - |cos| scale
    radius_max_iterations: int  # radius.max_iterations
    min_neighbours: int  # radius.min_neighbours
    def __init__(self) -> None: ...
    def copy(self) -> Params: ...
    def __copy__(self) -> Params: ...

class Analysis:
    """adaseg::Analysis: the sigma-independent stages, kept for grow(). Arrays are read-only
    views into it, per input point (NaN for non-finite points)."""

    @property
    def n_points(self) -> int: ...
    @property
    def n_finite(self) -> int: ...
    @property
    def initial_alpha(self) -> float: ...
    @property
    def alpha(self) -> float: ...
    @property
    def mean_neighbours(self) -> float: ...
    @property
    def normal_spread(self) -> float: ...
    @property
    def density(self) -> npt.NDArray[np.float64]: ...
    @property
    def diversity(self) -> npt.NDArray[np.float64]: ...
    @property
    def score(self) -> npt.NDArray[np.float64]: ...
    @property
    def curvature(self) -> npt.NDArray[np.float64]: ...
    @property
    def normals(self) -> npt.NDArray[np.float64]: ...
    @property
    def relocated(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def timings(self) -> List[Tuple[str, float]]: ...

def validate(params: Params) -> None:
    """ValueError naming the option when a value is out of range."""

def have_ceres() -> bool: ...
def check_points(points: Any) -> bool:
    """TypeError/ValueError as segment() would raise; True when the array is read in place."""

def segment(points: npt.NDArray[Any], params: Params, progress: ProgressCallback = None) -> Dict[str, Any]:
    """adaseg::segment without the GIL. Keys: labels (int32), seeds (int64), n_segments, sigma,
    timings [(stage, seconds)], n_points, n_finite, initial_alpha, alpha, mean_neighbours,
    normal_spread, density, diversity, score, curvature (float64 (N,)), normals (N, 3),
    relocated ((N, 3) or None)."""

def analyse(points: npt.NDArray[Any], params: Params, progress: ProgressCallback = None) -> Analysis: ...
def grow(analysis: Analysis, params: Params, progress: ProgressCallback = None) -> Dict[str, Any]: ...
def adjusted_rand_index(truth: npt.ArrayLike, labels: npt.ArrayLike) -> float: ...
def rand_index(truth: npt.ArrayLike, labels: npt.ArrayLike) -> float: ...
def hamming_distance(truth: npt.ArrayLike, labels: npt.ArrayLike, weights: npt.ArrayLike) -> Tuple[float, float, float]: ...
def consistency_error(truth: npt.ArrayLike, labels: npt.ArrayLike) -> Tuple[float, float]: ...
def match_parts(truth: npt.ArrayLike, labels: npt.ArrayLike, share: float) -> Dict[str, Any]: ...
def cut_discrepancy(vertices: npt.NDArray[np.float64], faces: npt.ArrayLike, truth: npt.ArrayLike, labels: npt.ArrayLike) -> float: ...
def region_growing_rabbani(points: npt.NDArray[np.float64], normal_neighbours: int, growing_neighbours: int, angle_degrees: float, curvature_threshold: float, min_cluster_size: int, threads: int) -> Dict[str, Any]: ...
def density_peaks(points: npt.NDArray[np.float64], cutoff: float, centres: int, kernel: str, threads: int) -> Dict[str, Any]: ...
def segment_colour(label: int) -> Tuple[int, int, int]: ...
def segment_colours(labels: npt.ArrayLike) -> npt.NDArray[np.uint8]: ...
def primitives_scene(point_count: int, noise_fraction: float, seed: int) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.int32]]: ...
def crease(point_count: int, angle_degrees: float, noise: float, seed: int) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.int32]]: ...
