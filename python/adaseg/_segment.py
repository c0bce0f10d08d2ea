"""adaseg.segment, adaseg.analyse and their results."""

from __future__ import annotations

from typing import Any, Dict, Optional

import numpy as np

from . import _core, _params, _progress
from ._params import DEFAULT_SIGMA

__all__ = ["segment", "analyse", "Segmentation", "Analysis", "as_points"]


def as_points(points: Any) -> np.ndarray:
    """``points`` as an ndarray for the core: an (N, 3) array-like, or any object with a
    ``.points`` attribute (an Open3D ``PointCloud``: ``np.asarray(pc.points)``, no copy).
    Shape and dtype are checked by the core (TypeError for the dtype, ValueError for the shape).
    """
    if not isinstance(points, np.ndarray) and hasattr(points, "points"):
        points = points.points
    if isinstance(points, np.ndarray):
        return points
    try:
        return np.asarray(points)
    except (ValueError, TypeError) as error:
        raise ValueError(f"points must be an (N, 3) array of numbers; got {type(points).__name__} "
                         f"that NumPy cannot make an array of ({error})") from error


def _timings(pairs) -> Dict[str, float]:
    out: Dict[str, float] = {}
    for stage, seconds in pairs:
        out[stage] = out.get(stage, 0.0) + seconds
    return out


class Segmentation:
    """The result of :func:`adaseg.segment`: arrays per input point, in the input's order.

    Attributes
    ----------
    labels : ndarray of int32, shape (N,)
        Segment of each point, 0 .. n_segments - 1; -1 for points with a non-finite
        coordinate (left out of every stage) and for isolated noise too small to be a part.
    seeds : ndarray of int64, shape (n_segments,)
        ``seeds[k]``: index of the point that started segment k (segments are numbered in
        the order they started, by decreasing seed score).
    density : ndarray of float64, shape (N,)
        Representativeness rho (Eq. 4): 1 + the sum of Gaussian weights of the neighbours
        within alpha; dimensionless, >= 1. NaN for non-finite points.
    diversity : ndarray of float64, shape (N,)
        delta (Eqs. 5-6): distance to the nearest denser point, in the cloud's units.
    score : ndarray of float64, shape (N,)
        Seed score sp = log rho + log delta (Eq. 7); seeds are taken in decreasing score.
    normals : ndarray of float64, shape (N, 3)
        Unit normals (Eq. 8), pointing away from the cloud's centroid where defined.
    curvature : ndarray of float64, shape (N,)
        Moment-based curvature (Eq. 12), scale-free with the default gain.
    relocated : ndarray of float64, shape (N, 3), or None
        Positions after noise relocation (Eq. 9) when ``relocation='on'``.
    alpha : float
        Neighbourhood radius (Eq. 3), in the cloud's units.
    initial_alpha : float
        alpha0 (Eq. 1): the PCA-aligned bounding-box diagonal / cbrt(N).
    sigma : float
        The normal threshold used, on the 1 - |cos| scale (given, or automatic).
    sigma_automatic : bool
        Whether sigma came from the cloud's normal spread.
    n_segments : int
        Number of segments (labels 0 .. n_segments - 1).
    n_points, n_finite : int
        Points given, and those with finite coordinates.
    mean_neighbours : float
        Mean number of points within alpha of a point.
    normal_spread : float
        Median over points of the mean 1 - |n_p . n_q| in their neighbourhood.
    timings : dict of str to float
        Seconds per stage, in the order they ran.
    """

    __slots__ = ("labels", "seeds", "density", "diversity", "score", "normals", "curvature",
                 "relocated", "alpha", "initial_alpha", "sigma", "sigma_automatic", "n_segments",
                 "n_points", "n_finite", "mean_neighbours", "normal_spread", "timings")

    def __init__(self, data: Dict[str, Any], sigma_automatic: bool = False) -> None:
        self.labels: np.ndarray = data["labels"]
        self.seeds: np.ndarray = data["seeds"]
        self.density: np.ndarray = data["density"]
        self.diversity: np.ndarray = data["diversity"]
        self.score: np.ndarray = data["score"]
        self.normals: np.ndarray = data["normals"]
        self.curvature: np.ndarray = data["curvature"]
        self.relocated: Optional[np.ndarray] = data["relocated"]
        self.alpha: float = data["alpha"]
        self.initial_alpha: float = data["initial_alpha"]
        self.sigma: float = data["sigma"]
        self.sigma_automatic: bool = sigma_automatic
        self.n_segments: int = data["n_segments"]
        self.n_points: int = data["n_points"]
        self.n_finite: int = data["n_finite"]
        self.mean_neighbours: float = data["mean_neighbours"]
        self.normal_spread: float = data["normal_spread"]
        self.timings: Dict[str, float] = _timings(data["timings"])

    @property
    def n_unassigned(self) -> int:
        """Points with label -1."""
        return int(np.count_nonzero(self.labels < 0))

    @property
    def seconds(self) -> float:
        """Total seconds over the stages."""
        return float(sum(self.timings.values()))

    def segment_sizes(self) -> np.ndarray:
        """Points per segment, shape (n_segments,)."""
        return np.bincount(self.labels[self.labels >= 0], minlength=self.n_segments)

    def colours(self) -> np.ndarray:
        """(N, 3) uint8 colours, one per segment (the command line's; -1 is grey).
        For Open3D: ``pc.colors = o3d.utility.Vector3dVector(result.colours() / 255)``."""
        return _core.segment_colours(self.labels)

    def __len__(self) -> int:
        return self.n_points

    def __repr__(self) -> str:
        automatic = " (automatic)" if self.sigma_automatic else ""
        return (f"Segmentation(n_points={self.n_points}, n_segments={self.n_segments}, "
                f"unassigned={self.n_unassigned}, sigma={self.sigma:.6g}{automatic}, "
                f"alpha={self.alpha:.6g}, seconds={self.seconds:.3g})")


def _run(function, *args, progress: Any) -> Any:
    callback = _progress.reporter(progress)
    try:
        return function(*args, callback)
    finally:
        _progress.close(callback)


def segment(points: Any, sigma: Any = DEFAULT_SIGMA, *, threads: Optional[int] = None,
            progress: Any = None, **advanced: Any) -> Segmentation:
    """Segment a point cloud (the whole method: Algorithms 1 and 2 of Fan et al. 2017).

    Parameters
    ----------
    points : (N, 3) array-like, or an object with a ``.points`` attribute (Open3D)
        float64 or float32, any memory order (a C-ordered float64 array is read in place,
        anything else is converted once; integers are converted too). Rows with a NaN or
        infinite coordinate get label -1. At least 16 finite points.
    sigma : float in (0, 1], or None / "auto"
        Normal threshold on the 1 - |cos(angle)| scale: a point joins a segment when
        1 - |n_q . n_c| < sigma. Default 0.005 (about 5.7 degrees); 0.003 is about 4.4
        degrees, 0.02 about 11.5, 0.13 about 30. Smaller gives more segments. None or
        "auto": sigma_factor (default 2) times the cloud's own normal spread.
    threads : int, optional
        Worker threads; None: all cores (or OMP_NUM_THREADS). Labels do not depend on it.
    progress : None, True or callable(stage, fraction) -> bool | None
        True: a tqdm bar (when tqdm is installed; else a line per stage on stderr). A
        callable is called with the stage's name and the fraction of it done (0..1), at each
        stage's start and end and at most every 20 ms in between; returning False stops the
        run with adaseg.Cancelled. Ctrl-C (SIGINT) stops the run promptly in any case and
        raises KeyboardInterrupt.
    **advanced
        The paper's ambiguous readings, as adaseg::Params: normal_method ("pca", "robust",
        "ceres"), residual_scale, robust_max_iterations, robust_tolerance, reweighting
        ("welsch", "stationary"), relocation ("on", "off"), curvature_gain ("one", "printed"), connectivity ("mutual", "own"),
        normal_reference ("current", "segment"), small_segments ("merge", "unassign",
        "keep"), min_segment_neighbourhoods, min_isolated_neighbourhoods,
        max_neighbour_bytes, sigma_factor, normal_weight_width, radius_max_iterations,
        min_neighbours. Defaults are the core's (docs/algorithm.md).

    Input normals are not supported: the core estimates its own (Eq. 8).

    Returns
    -------
    Segmentation

    Raises
    ------
    TypeError
        points of a non-numeric dtype; an option of the wrong type or unknown.
    ValueError
        points not of shape (N, 3); fewer than 16 finite points, all identical or on one
        line; sigma or another option out of range (the core's message).
    KeyboardInterrupt
        Ctrl-C during the run, or adaseg.Cancelled (a KeyboardInterrupt) when the progress
        callback returned False. An exception raised by the callback stops the run and is
        raised again as it was.

    The GIL is released while the core runs, so other Python threads go on meanwhile.
    """
    params = _params.make_params(sigma, threads, advanced)
    array = as_points(points)
    data = _run(_core.segment, array, params, progress=progress)
    return Segmentation(data, sigma_automatic=params.sigma is None)


class Analysis:
    """The sigma-independent stages of one cloud (:func:`adaseg.analyse`), kept so that
    :meth:`grow` can run Algorithm 2 for many sigmas in milliseconds each.

    Attributes as in :class:`Segmentation` (read-only arrays): density, diversity, score,
    normals, curvature, relocated, alpha, initial_alpha, mean_neighbours, normal_spread,
    n_points, n_finite, timings. It holds the neighbourhoods (about 4 bytes per neighbour
    pair): delete it when done.
    """

    def __init__(self, core: "_core.Analysis", params: "_core.Params") -> None:
        self._core = core
        self._params = params

    n_points = property(lambda self: self._core.n_points, doc="Points given.")
    n_finite = property(lambda self: self._core.n_finite, doc="Points with finite coordinates.")
    initial_alpha = property(lambda self: self._core.initial_alpha, doc="alpha0 (Eq. 1), cloud units.")
    alpha = property(lambda self: self._core.alpha, doc="Neighbourhood radius (Eq. 3), cloud units.")
    mean_neighbours = property(lambda self: self._core.mean_neighbours, doc="Mean points within alpha.")
    normal_spread = property(lambda self: self._core.normal_spread,
                             doc="Median mean 1 - |n_p . n_q| over a neighbourhood.")
    density = property(lambda self: self._core.density, doc="rho (Eq. 4), read-only (N,).")
    diversity = property(lambda self: self._core.diversity, doc="delta (Eqs. 5-6), read-only (N,).")
    score = property(lambda self: self._core.score, doc="log rho + log delta (Eq. 7), read-only (N,).")
    curvature = property(lambda self: self._core.curvature, doc="Eq. 12, read-only (N,).")
    normals = property(lambda self: self._core.normals, doc="Unit normals (Eq. 8), read-only (N, 3).")
    relocated = property(lambda self: self._core.relocated, doc="Eq. 9 positions or None.")
    timings = property(lambda self: _timings(self._core.timings), doc="Seconds per stage.")

    @property
    def params(self) -> "_core.Params":
        """A copy of the options it was analysed with."""
        return self._params.copy()

    def grow(self, sigma: Any = ..., *, threads: Optional[int] = None, progress: Any = None,
             **growing: Any) -> Segmentation:
        """Algorithm 2 for one sigma (default: the one given to analyse). Only the growing
        options may change here: sigma_factor, normal_reference, small_segments,
        min_segment_neighbourhoods; the others are fixed by the analysis."""
        params = self._params.copy()
        if sigma is not ...:
            params.sigma = _params.sigma_value(sigma)
        if threads is not None:
            params.threads = _params.threads_value(threads)
        for name, value in growing.items():
            if name in _params.ADVANCED and name not in _params.GROWING:
                raise TypeError(f"{name} is fixed by the analysis; call adaseg.analyse(points, "
                                f"{name}=...) again")
            if name not in _params.GROWING:
                raise _params.unknown_option(name, _params.GROWING)
            setattr(params, name, _params._option_value(name, value))
        _core.validate(params)
        data = _run(_core.grow, self._core, params, progress=progress)
        return Segmentation(data, sigma_automatic=params.sigma is None)

    def __repr__(self) -> str:
        return (f"Analysis(n_points={self.n_points}, alpha={self.alpha:.6g}, "
                f"mean_neighbours={self.mean_neighbours:.3g}, "
                f"normal_spread={self.normal_spread:.3g})")


def analyse(points: Any, sigma: Any = DEFAULT_SIGMA, *, threads: Optional[int] = None,
            progress: Any = None, **advanced: Any) -> Analysis:
    """Everything of :func:`segment` that does not depend on sigma (Eqs. 1-12), once.

    ``analyse(points, **options).grow(sigma)`` equals ``segment(points, sigma, **options)``;
    ``grow`` takes milliseconds, so this is the way to try many sigmas. Arguments as for
    :func:`segment` (sigma here is only grow's default).
    """
    params = _params.make_params(sigma, threads, advanced)
    array = as_points(points)
    core = _run(_core.analyse, array, params, progress=progress)
    return Analysis(core, params)
