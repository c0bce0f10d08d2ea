"""adaseg.segment and adaseg.analyse: what the result holds and that it is the core's."""

import numpy as np
import pytest

import adaseg
from adaseg import _core


def test_result_arrays_and_scalars(scene, scene_result):
    points, parts = scene
    r = scene_result
    n = len(points)
    assert isinstance(r, adaseg.Segmentation)
    assert r.labels.dtype == np.int32 and r.labels.shape == (n,)
    assert r.seeds.dtype == np.int64 and r.seeds.shape == (r.n_segments,)
    for name in ("density", "diversity", "score", "curvature"):
        a = getattr(r, name)
        assert a.dtype == np.float64 and a.shape == (n,), name
        assert np.all(np.isfinite(a)), name
    assert r.normals.shape == (n, 3)
    np.testing.assert_allclose(np.linalg.norm(r.normals, axis=1), 1.0, atol=1e-9)
    # Noise relocation (Eq. 9) is on by default: the moved points come back too.
    assert r.relocated is not None and r.relocated.shape == (n, 3)
    assert r.n_points == r.n_finite == n
    assert 0 < r.initial_alpha and 0 < r.alpha
    assert r.sigma == pytest.approx(adaseg.DEFAULT_SIGMA) and not r.sigma_automatic
    assert set(np.unique(r.labels)) <= set(range(-1, r.n_segments))
    assert r.segment_sizes().sum() + r.n_unassigned == n
    # every segment starts at its seed
    assert np.array_equal(r.labels[r.seeds], np.arange(r.n_segments))
    np.testing.assert_allclose(r.score, np.log(r.density) + np.log(r.diversity))
    assert np.all(r.density >= 1)
    assert list(r.timings)[0] == "spatial order" and list(r.timings)[-1] == "growing"
    assert all(isinstance(s, float) and s >= 0 for s in r.timings.values())
    assert r.seconds == pytest.approx(sum(r.timings.values()))
    assert len(r) == n


def test_finds_the_parts(scene, scene_result):
    assert adaseg.adjusted_rand_index(scene[1], scene_result.labels) > 0.8


def test_repr_is_readable(scene_result):
    text = repr(scene_result)
    assert text.startswith("Segmentation(n_points=20000, n_segments=")
    assert f"sigma={adaseg.DEFAULT_SIGMA:g}" in text and "alpha=" in text


def test_defaults_are_the_cores():
    core = _core.Params()
    assert adaseg.DEFAULT_SIGMA == core.sigma
    import inspect
    assert inspect.signature(adaseg.segment).parameters["sigma"].default == core.sigma
    estimator = adaseg.SelfAdaptiveSegmentation()
    for name, value in estimator.get_params().items():
        if name == "sigma":
            assert value == core.sigma
        else:
            # None: the core's own default, which the estimator does not repeat.
            assert value is None, name


def test_automatic_sigma(small_scene):
    for sigma in (None, "auto", "AUTO"):
        r = adaseg.segment(small_scene[0], sigma)
        assert r.sigma_automatic
        assert r.sigma == pytest.approx(min(max(2.0 * r.normal_spread, 1e-6), 1.0))
        assert "(automatic)" in repr(r)


def test_smaller_sigma_more_segments(small_scene):
    # As grown (small segments kept): merging small ones need not keep the order.
    a = adaseg.analyse(small_scene[0], small_segments="keep")
    counts = [a.grow(s).n_segments for s in (0.0005, 0.003, 0.05, 1.0)]
    assert counts == sorted(counts, reverse=True)


def test_analyse_then_grow_equals_segment(small_scene):
    points = small_scene[0]
    a = adaseg.analyse(points, 0.01, small_segments="keep")
    direct = adaseg.segment(points, 0.01, small_segments="keep")
    grown = a.grow()
    np.testing.assert_array_equal(grown.labels, direct.labels)
    np.testing.assert_array_equal(a.density, direct.density)
    assert a.alpha == direct.alpha and grown.sigma == 0.01
    np.testing.assert_array_equal(a.grow(0.003, small_segments="merge").labels,
                                  adaseg.segment(points, 0.003).labels)
    assert not a.density.flags.writeable
    assert "Analysis(n_points=5000" in repr(a)
    with pytest.raises(TypeError, match="fixed by the analysis"):
        a.grow(0.01, normal_method="pca")
    with pytest.raises(TypeError, match="unknown option"):
        a.grow(0.01, sigmaa=3)
    with pytest.raises(ValueError, match="sigma must be in"):
        a.grow(5.0)


def test_advanced_options_reach_the_core(small_scene):
    points = small_scene[0]
    base = adaseg.segment(points)
    assert base.relocated is not None and base.relocated.shape == points.shape
    assert np.nanmax(np.abs(base.relocated - points)) > 0
    off = adaseg.segment(points, relocation="off")
    assert off.relocated is None
    assert adaseg.segment(points, relocation=False).relocated is None
    robust = adaseg.segment(points, relocation="off", normal_method="robust")
    assert not np.array_equal(robust.normals, off.normals)
    stationary = adaseg.segment(points, relocation="off", normal_method="robust", reweighting="stationary")
    assert not np.array_equal(stationary.normals, robust.normals)
    isolated = adaseg.segment(points, min_isolated_neighbourhoods=100.0)
    assert isolated.n_unassigned >= base.n_unassigned
    keep = adaseg.segment(points, small_segments="keep")
    assert keep.n_segments >= base.n_segments
    unassign = adaseg.segment(points, small_segments="unassign")
    assert unassign.n_unassigned >= base.n_unassigned
    for name, words in _core.CHOICES.items():
        for word in words:
            if word == "ceres" and not adaseg.have_ceres():
                continue
            params = adaseg._params.make_params(0.003, None, {name: word})
            assert getattr(params, name) == word


def test_colours_match_segment_colour(scene_result):
    colours = scene_result.colours()
    assert colours.dtype == np.uint8 and colours.shape == (scene_result.n_points, 3)
    for label in (-1, 0, 1, 7):
        index = np.flatnonzero(scene_result.labels == label)
        if index.size:
            assert tuple(colours[index[0]]) == adaseg.segment_colour(label)
    assert adaseg.segment_colour(-1) == (128, 128, 128)
    assert adaseg.segment_colour(0) != adaseg.segment_colour(1)
    np.testing.assert_array_equal(adaseg.segment_colours([0, -1]),
                                  [adaseg.segment_colour(0), adaseg.segment_colour(-1)])


def test_adjusted_rand_index():
    assert adaseg.adjusted_rand_index([0, 0, 1, 1], [5, 5, 2, 2]) == 1.0
    assert adaseg.adjusted_rand_index(np.array([0, 0, 1, 1.0]), [1, 1, 0, 0]) == 1.0
    assert adaseg.adjusted_rand_index([0, 0, 1, 1], [0, 1, 0, 1]) < 0.1
    with pytest.raises(ValueError, match="true labels for"):
        adaseg.adjusted_rand_index([0, 1, 2], [0, 1])
    with pytest.raises(ValueError, match="whole numbers"):
        adaseg.adjusted_rand_index([0.5, 1], [0, 1])
    with pytest.raises(TypeError):
        adaseg.adjusted_rand_index(["a", "b"], [0, 1])
    with pytest.raises(ValueError, match="one-dimensional"):
        adaseg.adjusted_rand_index([[0, 1]], [[0, 1]])


def test_synthetic_scenes_are_deterministic():
    a, pa = adaseg.primitives_scene(1000, 0.001, 7)
    b, pb = adaseg.primitives_scene(1000, 0.001, 7)
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(pa, pb)
    assert a.shape == (1000, 3) and pa.dtype == np.int32 and set(np.unique(pa)) == set(range(10))
    c, pc = adaseg.crease(500, 40.0)
    assert c.shape == (500, 3) and set(np.unique(pc)) == {0, 1}
    with pytest.raises(ValueError):
        adaseg.primitives_scene(10, noise=1.5)
    with pytest.raises(ValueError):
        adaseg.primitives_scene(-1)
    with pytest.raises(TypeError):
        adaseg.primitives_scene(10.5)


def test_version():
    from importlib import metadata
    assert adaseg.__version__ == _core.__version__
    try:
        assert metadata.version("adaseg") == adaseg.__version__
    except metadata.PackageNotFoundError:  # run from a build tree
        pass
