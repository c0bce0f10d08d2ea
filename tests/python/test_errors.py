"""Bad input gives a TypeError or ValueError naming what was expected, never a crash."""

import numpy as np
import pytest

import adaseg

POINTS = adaseg.primitives_scene(200, 0.0, 3)[0]


@pytest.mark.parametrize("points, error, match", [
    (np.zeros((10, 2)), ValueError, r"shape \(N, 3\); got shape \(10, 2\)"),
    (np.zeros((10, 4)), ValueError, r"shape \(N, 3\); got shape \(10, 4\)"),
    (np.zeros(30), ValueError, r"shape \(N, 3\); got shape \(30,\)"),
    (np.zeros((2, 10, 3)), ValueError, r"shape \(N, 3\)"),
    (np.float64(1.0), ValueError, r"got shape \(\)"),
    (np.array(5.0), ValueError, r"got shape \(\)"),
    (np.zeros((0, 3)), ValueError, "need at least 16 points with finite coordinates, got 0 of 0"),
    (np.empty((0,)), ValueError, "shape"),
    (np.zeros((5, 3)), ValueError, "need at least 16 points"),
    (np.full((100, 3), np.nan), ValueError, "got 0 of 100"),
    (np.ones((100, 3)), ValueError, "all points are identical"),
    (np.outer(np.arange(100.0), [1, 2, 3]), ValueError, "all points lie on one line"),
    (POINTS * 1e300, ValueError, "rescale the cloud"),  # used to hang in the radius stage
    (np.zeros((10, 3), dtype=object), TypeError, "float32 or float64 array .*got dtype object"),
    (np.array([[1, "a", 3]] * 20, dtype=object), TypeError, "dtype object"),
    (np.array([["1", "2", "3"]] * 20), TypeError, "dtype <U1"),
    (np.zeros((20, 3), dtype=bool), TypeError, "dtype bool"),
    (np.zeros((20, 3), dtype=complex), TypeError, "dtype complex128"),
    (np.zeros(20, dtype=[("x", "f8"), ("y", "f8"), ("z", "f8")]), TypeError, "got dtype"),
    (np.zeros((20, 3), dtype="datetime64[s]"), TypeError, "datetime64"),
    (None, TypeError, "dtype object"),
    ("points.ply", TypeError, "dtype <U10"),
    ({"x": 1}, TypeError, "dtype object"),
    ([[0, 0, 0], [1, 2]], ValueError, "NumPy cannot make an array"),
    ([], ValueError, r"got shape \(0,\)"),
])
def test_bad_points(points, error, match):
    with pytest.raises(error, match=match):
        adaseg.segment(points)


@pytest.mark.parametrize("sigma, error, match", [
    (0.0, ValueError, r"sigma must be in \(0, 1\]"),
    (-0.1, ValueError, r"sigma must be in \(0, 1\]"),
    (1.5, ValueError, r"sigma must be in \(0, 1\]"),
    (float("nan"), ValueError, r"sigma must be in \(0, 1\]"),
    ("fast", ValueError, "'auto'"),
    (True, TypeError, "sigma must be a number"),
    ([0.1], TypeError, "sigma must be a number"),
])
def test_bad_sigma(sigma, error, match):
    with pytest.raises(error, match=match):
        adaseg.segment(POINTS, sigma)


def test_sigma_one_is_allowed():
    assert adaseg.segment(POINTS, 1.0).sigma == 1.0
    assert adaseg.segment(POINTS, np.float32(0.5)).sigma == 0.5


@pytest.mark.parametrize("options, error, match", [
    ({"threads": -1}, ValueError, "threads"),
    ({"threads": 1.5}, TypeError, "threads must be a positive whole number"),
    ({"threads": "2"}, TypeError, "threads"),
    ({"threads": True}, TypeError, "threads"),
    ({"threads": 2**40}, ValueError, "threads"),
    ({"normal_method": "fast"}, ValueError, "normal_method: 'fast' is not one of pca, robust, ceres"),
    ({"normal_method": 1}, TypeError, "normal_method must be one of"),
    ({"relocation": "maybe"}, ValueError, "relocation: 'maybe' is not one of off, on"),
    ({"curvature_gain": "two"}, ValueError, "curvature_gain"),
    ({"connectivity": "any"}, ValueError, "connectivity"),
    ({"normal_reference": "first"}, ValueError, "normal_reference: 'first' is not one of current, segment"),
    ({"small_segments": "drop"}, ValueError, "small_segments"),
    ({"residual_scale": 0}, ValueError, "residual_scale must be positive"),
    ({"residual_scale": "big"}, TypeError, "residual_scale must be a number"),
    ({"robust_max_iterations": 0}, ValueError, "max_iterations must be >= 1"),
    ({"robust_max_iterations": 2.5}, TypeError, "whole number"),
    ({"min_segment_neighbourhoods": -1}, ValueError, "min_segment_neighbourhoods must be >= 0"),
    ({"sigma_factor": 0}, ValueError, "sigma_factor must be positive"),
    ({"normal_weight_width": -1}, ValueError, "normal_weight_width must be positive"),
    ({"min_neighbours": -3}, ValueError, "min_neighbours"),
    ({"normals": np.zeros((200, 3))}, TypeError, "unknown option 'normals'"),
    ({"sigam": 0.1}, TypeError, "unknown option 'sigam'"),
    ({"progress": 3}, TypeError, "progress must be"),
])
def test_bad_options(options, error, match):
    with pytest.raises(error, match=match):
        adaseg.segment(POINTS, **options)


def test_ceres_when_missing():
    if adaseg.have_ceres():
        assert adaseg.segment(POINTS, normal_method="ceres").n_points == 200
    else:
        with pytest.raises(ValueError, match="no Ceres"):
            adaseg.segment(POINTS, normal_method="ceres")


def test_core_functions_refuse_wrong_arguments_without_crashing():
    from adaseg import _core
    params = _core.Params()
    for bad in (None, 3, "x", [1, 2, 3], np.zeros((3,)), np.zeros((4, 3), dtype=object)):
        with pytest.raises((TypeError, ValueError)):
            _core.segment(bad, params)
    with pytest.raises(TypeError):
        _core.segment(POINTS, None)
    with pytest.raises(TypeError):
        _core.grow(None, params)
    with pytest.raises(TypeError):
        params.sigma = "x"
    with pytest.raises(ValueError):
        params.normal_method = "x"
    with pytest.raises(ValueError, match="one-dimensional"):
        _core.segment_colours(np.zeros((2, 2), dtype=np.int32))


def test_seeds_and_labels_survive_the_result_being_dropped():
    r = adaseg.segment(POINTS)
    labels = r.labels
    del r
    import gc
    gc.collect()
    assert labels.shape == (200,) and labels.min() >= -1
