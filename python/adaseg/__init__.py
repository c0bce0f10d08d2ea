"""adaseg: self-adaptive point-cloud segmentation (Fan, Wang, Geng, He, Chang & Zhang, The
Visual Computer, 2017), with the same C++ core as the adaseg command line.

>>> import adaseg
>>> points, parts = adaseg.primitives_scene(20000)      # a test scene with its true parts
>>> result = adaseg.segment(points)                     # sigma 0.005 on the 1 - |cos| scale
>>> result.n_segments, result.labels[:5]                # doctest: +SKIP
>>> adaseg.adjusted_rand_index(parts, result.labels)    # doctest: +SKIP

Main entry points: :func:`segment` (-> :class:`Segmentation`), :func:`analyse` then
:meth:`Analysis.grow` for many sigmas, the scikit-learn-shaped
:class:`SelfAdaptiveSegmentation`, :func:`read` / :func:`write` / :func:`read_las` for files,
:mod:`adaseg.plot` for pictures, and ``python -m adaseg`` for the command line.
"""

from __future__ import annotations

from typing import Any, Tuple

import numpy as np

from . import _core
from ._core import Cancelled, InputError, __version__
from ._estimator import SelfAdaptiveSegmentation
from ._evaluation import (consistency_error, cut_discrepancy, density_peaks, evaluate, hamming_distance,
                          match_parts, rand_index, region_growing_rabbani)
from ._params import DEFAULT_SIGMA
from ._segment import Analysis, Segmentation, analyse, segment
from .io import read, read_las, read_mesh, read_seg, write

__all__ = [
    "segment", "analyse", "Segmentation", "Analysis", "SelfAdaptiveSegmentation",
    "read", "write", "read_las", "adjusted_rand_index", "segment_colour", "segment_colours",
    "primitives_scene", "crease", "have_ceres", "Cancelled", "InputError", "DEFAULT_SIGMA",
    "MIN_POINTS", "__version__", "rand_index", "hamming_distance", "consistency_error",
    "match_parts", "cut_discrepancy", "evaluate", "region_growing_rabbani", "density_peaks", "read_mesh",
    "read_seg",
]

#: The fewest finite points segment() accepts.
MIN_POINTS: int = _core.min_point_count


def _labels(values: Any, what: str) -> np.ndarray:
    array = np.asarray(values)
    if array.ndim != 1:
        raise ValueError(f"{what} must be one-dimensional; got shape {array.shape}")
    if array.dtype.kind == "f":
        if not np.all(np.isfinite(array)) or not np.all(array == np.round(array)):
            raise ValueError(f"{what} must hold whole numbers")
    elif array.dtype.kind not in "iub":
        raise TypeError(f"{what} must be an integer array; got dtype {array.dtype}")
    if array.size and (array.min() < -2**31 or array.max() >= 2**31):
        raise ValueError(f"{what} must fit in 32 bits")
    return array.astype(np.int32)


def adjusted_rand_index(truth: Any, labels: Any) -> float:
    """Hubert and Arabie's adjusted Rand index of two labellings of the same points: 1 for
    identical partitions (up to renaming), about 0 for a random one. Every value is a part,
    -1 included. ValueError when the lengths differ."""
    return _core.adjusted_rand_index(_labels(truth, "truth"), _labels(labels, "labels"))


def segment_colour(label: int) -> Tuple[int, int, int]:
    """The (red, green, blue) colour, 0-255, of segment ``label`` (-1: grey), the same in the
    command line, the MeshLab filter and here."""
    return _core.segment_colour(int(label))


def segment_colours(labels: Any) -> np.ndarray:
    """(N, 3) uint8 colours of an (N,) array of labels."""
    return _core.segment_colours(_labels(labels, "labels"))


def _count(value: Any, what: str) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{what} must be a whole number; got {value!r}")
    if value < 0:
        raise ValueError(f"{what} must be >= 0; got {value}")
    return int(value)


def primitives_scene(point_count: int = 20000, noise: float = 0.0,
                     seed: int = 1) -> Tuple[np.ndarray, np.ndarray]:
    """A synthetic scene with known parts: a ground plane and a wall at a right angle, a box
    (five visible faces), a cylinder (side and top) and a floating sphere, ten parts, points
    spread uniformly by area, plus Gaussian noise of ``noise`` times the bounding-box
    diagonal. Deterministic for a seed on any platform. Returns (points (N, 3) float64,
    parts (N,) int32)."""
    noise = float(noise)
    if not 0 <= noise < 1:
        raise ValueError(f"noise is a fraction of the diagonal in [0, 1); got {noise}")
    return _core.primitives_scene(_count(point_count, "point_count"), noise, _count(seed, "seed"))


def crease(point_count: int = 20000, angle_degrees: float = 30.0, noise: float = 0.0,
           seed: int = 1) -> Tuple[np.ndarray, np.ndarray]:
    """Two planes meeting at a crease of ``angle_degrees`` along the y axis; parts 0 and 1.
    ``noise`` is the Gaussian noise's standard deviation in the scene's units."""
    return _core.crease(_count(point_count, "point_count"), float(angle_degrees), float(noise),
                        _count(seed, "seed"))


def have_ceres() -> bool:
    """Whether this build has the Ceres solver (``normal_method='ceres'``)."""
    return _core.have_ceres()


from . import plot  # noqa: E402  (matplotlib itself is imported only when drawing)
