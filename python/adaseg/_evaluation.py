"""The benchmark measures (Chen, Golovinskiy & Funkhouser 2009) and the paper's comparators
(Rabbani et al. 2006 region growing, Rodriguez & Laio 2014 density peaks), over the core."""

from __future__ import annotations

from typing import Any, Dict, Optional, Tuple

import numpy as np

from . import _core


def _labels(values: Any, what: str) -> np.ndarray:
    from . import _labels as check
    return check(values, what)


def _pair(truth: Any, labels: Any) -> Tuple[np.ndarray, np.ndarray]:
    t, l = _labels(truth, "truth"), _labels(labels, "labels")
    if t.shape != l.shape:
        raise ValueError(f"{t.size} true labels for {l.size} labels")
    return t, l


def rand_index(truth: Any, labels: Any) -> float:
    """Rand index: the fraction of element pairs on which both labellings agree (together in
    both or apart in both). The Princeton benchmark reports ``1 - rand_index``."""
    return _core.rand_index(*_pair(truth, labels))


def hamming_distance(truth: Any, labels: Any, weights: Optional[Any] = None) -> Dict[str, float]:
    """Hamming distance: ``missing`` (Rm: of each true part, the weight outside its
    best-overlapping segment), ``false_alarm`` (Rf: of each segment, the weight outside its
    best part), both over the total weight, and ``distance`` = their mean. ``weights``: one
    per element (face areas on a mesh); 1 each by default."""
    t, l = _pair(truth, labels)
    w = np.zeros(0) if weights is None else np.asarray(weights, dtype=np.float64)
    if w.size and w.shape != t.shape:
        raise ValueError(f"{w.size} weights for {t.size} labels")
    missing, false_alarm, distance = _core.hamming_distance(t, l, w)
    return {"missing": missing, "false_alarm": false_alarm, "distance": distance}


def consistency_error(truth: Any, labels: Any) -> Dict[str, float]:
    """Global and local consistency error (``gce``, ``lce``), counting elements; both 0 when
    either labelling has one region or one element per region (the benchmark's convention)."""
    gce, lce = _core.consistency_error(*_pair(truth, labels))
    return {"gce": gce, "lce": lce}


def cut_discrepancy(vertices: Any, faces: Any, truth: Any, labels: Any) -> float:
    """Cut discrepancy of two labellings of a triangle mesh's faces: the mean geodesic distance
    (along the mesh's edges) from each one's cut vertices to the other's cuts, both ways
    summed, over the mesh's area-weighted average radius. 0 when neither has a cut, NaN when
    only one has."""
    t, l = _pair(truth, labels)
    return _core.cut_discrepancy(_points(vertices), np.asarray(faces, dtype=np.int64), t, l)


def match_parts(truth: Any, labels: Any, share: float = 0.1) -> Dict[str, Any]:
    """One-to-one (Hungarian) matching of segments to true parts: ``accuracy`` (matched
    elements over all; label -1 is never matched), ``over_segmented`` (parts split among >= 2
    segments each holding >= ``share`` of the part), ``under_segmented`` (segments holding >=
    ``share`` of each of >= 2 parts), ``part_value`` and ``part_segment`` (the matching)."""
    return _core.match_parts(*_pair(truth, labels), float(share))


def evaluate(truth: Any, labels: Any, weights: Optional[Any] = None) -> Dict[str, float]:
    """Every measure at once: ari, one_minus_rand_index, hamming (and hamming_rm, hamming_rf),
    gce, lce, accuracy, over_segmented, under_segmented, n_segments."""
    from . import adjusted_rand_index
    t, l = _pair(truth, labels)
    h = hamming_distance(t, l, weights)
    c = consistency_error(t, l)
    m = match_parts(t, l)
    return {
        "ari": adjusted_rand_index(t, l),
        "one_minus_rand_index": 1.0 - rand_index(t, l),
        "hamming": h["distance"], "hamming_rm": h["missing"], "hamming_rf": h["false_alarm"],
        "gce": c["gce"], "lce": c["lce"],
        "accuracy": m["accuracy"], "over_segmented": m["over_segmented"],
        "under_segmented": m["under_segmented"],
        "n_segments": int(len(set(l.tolist()) - {-1})),
    }


def _points(points: Any) -> np.ndarray:
    array = np.asarray(points)
    if array.dtype.kind not in "fiu":
        raise TypeError(f"points must be a real array; got dtype {array.dtype}")
    if array.ndim != 2 or array.shape[1] != 3:
        raise ValueError(f"points must have shape (N, 3); got shape {array.shape}")
    return np.ascontiguousarray(array, dtype=np.float64)


def region_growing_rabbani(points: Any, normal_neighbours: int = 50, growing_neighbours: int = 30,
                           angle_degrees: float = 3.0, curvature_threshold: float = 1.0,
                           min_cluster_size: int = 50, threads: int = 0) -> Dict[str, Any]:
    """Rabbani et al.'s smoothness-constrained region growing as pcl::RegionGrowing does it
    (defaults: PCL's tutorial). Returns labels (-1: in a region below min_cluster_size),
    n_segments, normals, curvature."""
    return _core.region_growing_rabbani(_points(points), int(normal_neighbours),
                                        int(growing_neighbours), float(angle_degrees),
                                        float(curvature_threshold), int(min_cluster_size),
                                        int(threads))


def density_peaks(points: Any, cutoff: float, centres: int, kernel: str = "gaussian",
                  threads: int = 0) -> Dict[str, Any]:
    """Rodriguez & Laio's density peaks: density over neighbours within ``cutoff`` (d_c;
    ``kernel`` "gaussian" or "cutoff"), delta = distance to the nearest denser point, the
    ``centres`` points of largest density * delta as centres, every other point labelled as
    its nearest denser point. Returns labels, centres, density, delta, nearest_denser."""
    return _core.density_peaks(_points(points), float(cutoff), int(centres), str(kernel),
                               int(threads))
