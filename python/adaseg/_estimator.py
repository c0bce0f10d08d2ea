"""A scikit-learn-shaped clustering estimator over adaseg.segment (scikit-learn not needed)."""

from __future__ import annotations

import inspect
from typing import Any, Dict, List, Optional

import numpy as np

from ._params import DEFAULT_SIGMA
from ._segment import Segmentation, segment


class SelfAdaptiveSegmentation:
    """Self-adaptive segmentation (Fan et al. 2017) as a scikit-learn clusterer.

    Follows scikit-learn's conventions: ``__init__`` stores its arguments verbatim (they are
    checked by ``fit``), ``get_params``/``set_params`` work with ``sklearn.base.clone`` and
    grid searches, and ``fit`` sets attributes ending in ``_``.

    Parameters
    ----------
    sigma : float in (0, 1], None or "auto"
        Normal threshold on the 1 - |cos| scale (default 0.005, about 5.7 degrees);
        None/"auto": sigma_factor times the cloud's normal spread.
    threads : int or None
        Worker threads (None: all cores). Labels do not depend on it.
    progress : None, True or callable(stage, fraction)
        As for :func:`adaseg.segment`.
    sigma_factor, normal_method, residual_scale, robust_max_iterations, robust_tolerance,
    reweighting, relocation, curvature_gain, connectivity, normal_reference, small_segments,
    min_segment_neighbourhoods, min_isolated_neighbourhoods, normal_weight_width,
    radius_max_iterations, min_neighbours
        The advanced options of :func:`adaseg.segment`; None (the default) keeps the core's
        measured default (see ``adaseg.Params()``).

    Attributes
    ----------
    labels_ : ndarray of int32, shape (N,)
        Segment per point, -1 for unassigned and non-finite points.
    result_ : Segmentation
        Everything the run produced (seeds, density, diversity, normals, alpha, timings, ...).
    n_segments_ : int
    n_features_in_ : int
        Always 3.

    Examples
    --------
    >>> model = SelfAdaptiveSegmentation(sigma=0.005).fit(points)   # doctest: +SKIP
    >>> model.labels_                                                 # doctest: +SKIP
    """

    def __init__(self, sigma: Any = DEFAULT_SIGMA, *, threads: Optional[int] = None,
                 progress: Any = None, sigma_factor: Optional[float] = None,
                 normal_method: Optional[str] = None, residual_scale: Optional[float] = None,
                 robust_max_iterations: Optional[int] = None, robust_tolerance: Optional[float] = None,
                 reweighting: Optional[str] = None, relocation: Any = None,
                 curvature_gain: Optional[str] = None, connectivity: Optional[str] = None,
                 normal_reference: Optional[str] = None, small_segments: Optional[str] = None,
                 min_segment_neighbourhoods: Optional[float] = None,
                 min_isolated_neighbourhoods: Optional[float] = None,
                 normal_weight_width: Optional[float] = None,
                 radius_max_iterations: Optional[int] = None,
                 min_neighbours: Optional[int] = None) -> None:
        self.sigma = sigma
        self.threads = threads
        self.progress = progress
        self.sigma_factor = sigma_factor
        self.normal_method = normal_method
        self.residual_scale = residual_scale
        self.robust_max_iterations = robust_max_iterations
        self.robust_tolerance = robust_tolerance
        self.reweighting = reweighting
        self.relocation = relocation
        self.curvature_gain = curvature_gain
        self.connectivity = connectivity
        self.normal_reference = normal_reference
        self.small_segments = small_segments
        self.min_segment_neighbourhoods = min_segment_neighbourhoods
        self.min_isolated_neighbourhoods = min_isolated_neighbourhoods
        self.normal_weight_width = normal_weight_width
        self.radius_max_iterations = radius_max_iterations
        self.min_neighbours = min_neighbours

    @classmethod
    def _get_param_names(cls) -> List[str]:
        signature = inspect.signature(cls.__init__)
        return sorted(p.name for p in signature.parameters.values()
                      if p.name != "self" and p.kind != p.VAR_KEYWORD)

    def get_params(self, deep: bool = True) -> Dict[str, Any]:
        """The constructor's arguments, by name (``deep`` is accepted; nothing is nested)."""
        return {name: getattr(self, name) for name in self._get_param_names()}

    def set_params(self, **params: Any) -> "SelfAdaptiveSegmentation":
        """Sets constructor arguments; ValueError for a name the constructor does not take."""
        valid = self._get_param_names()
        for name, value in params.items():
            if name not in valid:
                raise ValueError(f"Invalid parameter {name!r} for estimator {type(self).__name__}. "
                                 f"Valid parameters are: {valid!r}.")
            setattr(self, name, value)
        return self

    def fit(self, X: Any, y: Any = None) -> "SelfAdaptiveSegmentation":
        """Segments X, an (N, 3) array of points (or an object with ``.points``); y is ignored."""
        options = self.get_params()
        sigma = options.pop("sigma")
        threads = options.pop("threads")
        progress = options.pop("progress")
        advanced = {name: value for name, value in options.items() if value is not None}
        result = segment(X, sigma, threads=threads, progress=progress, **advanced)
        self.result_: Segmentation = result
        self.labels_: np.ndarray = result.labels
        self.n_segments_: int = result.n_segments
        self.n_features_in_: int = 3
        return self

    def fit_predict(self, X: Any, y: Any = None) -> np.ndarray:
        """``fit(X).labels_``."""
        return self.fit(X).labels_

    def __repr__(self) -> str:
        defaults = {p.name: p.default for p in inspect.signature(type(self).__init__).parameters.values()
                    if p.name != "self"}
        changed = []
        for name in self._get_param_names():
            value = getattr(self, name)
            default = defaults.get(name, inspect.Parameter.empty)
            try:
                same = value is default or bool(value == default)
            except Exception:  # arrays and other values without a plain ==
                same = False
            if not same:
                changed.append(f"{name}={value!r}")
        return f"{type(self).__name__}({', '.join(changed)})"

    def __sklearn_is_fitted__(self) -> bool:
        return hasattr(self, "labels_")
