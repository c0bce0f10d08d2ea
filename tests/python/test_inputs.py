"""Every accepted form of the points gives the same segmentation as a C-ordered float64 array."""

import numpy as np
import pytest

import adaseg
from adaseg import _core


@pytest.fixture(scope="module")
def reference(small_scene):
    points = small_scene[0].astype(np.float32).astype(np.float64)  # exactly representable in float32
    return points, adaseg.segment(points).labels


def layouts(points):
    wide = np.zeros((len(points), 5))
    wide[:, 1:4] = points
    strided = np.zeros((2 * len(points), 3))
    strided[::2] = points
    big_endian = points.astype(">f8")
    read_only = points.copy()
    read_only.setflags(write=False)
    return {
        "float64 C": (points, True),
        "float64 F": (np.asfortranarray(points), False),
        "float32 C": (points.astype(np.float32), False),
        "float32 F": (np.asfortranarray(points.astype(np.float32)), False),
        "columns of a wider array": (wide[:, 1:4], True),
        "every other row": (strided[::2], True),
        "reversed twice": (points[::-1][::-1], True),
        "transposed (3, N).T": (np.ascontiguousarray(points.T).T, False),
        "big endian": (big_endian, False),
        "read-only": (read_only, True),
    }


@pytest.mark.parametrize("name", list(layouts(np.zeros((1, 3)))))
def test_layouts_give_identical_labels(reference, name):
    points, labels = reference
    array, in_place = layouts(points)[name]
    assert _core.check_points(array) is in_place
    np.testing.assert_array_equal(adaseg.segment(array).labels, labels)


def test_negative_strides(reference):
    points = reference[0]
    flipped = points[::-1]
    assert not _core.check_points(flipped)
    np.testing.assert_array_equal(adaseg.segment(flipped).labels,
                                  adaseg.segment(np.ascontiguousarray(flipped)).labels)


def test_float32_equals_float64_of_the_same_values(small_scene):
    p32 = small_scene[0].astype(np.float32)
    np.testing.assert_array_equal(adaseg.segment(p32).labels,
                                  adaseg.segment(p32.astype(np.float64)).labels)


def test_lists_and_integers(reference):
    points, labels = reference
    np.testing.assert_array_equal(adaseg.segment(points.tolist()).labels, labels)
    grid = np.round(points * 1000).astype(np.int64)
    np.testing.assert_array_equal(adaseg.segment(grid, 0.01).labels,
                                  adaseg.segment(grid.astype(np.float64), 0.01).labels)
    assert adaseg.segment(grid.astype(np.int16), 0.01).n_points == len(points)


def test_object_with_points_attribute(reference):
    points, labels = reference

    class Vector3dVector:  # as Open3D's: np.asarray gives the (N, 3) float64 array
        def __init__(self, a):
            self._a = a

        def __array__(self, dtype=None, copy=None):
            return self._a if dtype is None else self._a.astype(dtype)

    class PointCloud:
        def __init__(self, a):
            self.points = Vector3dVector(a)

    np.testing.assert_array_equal(adaseg.segment(PointCloud(points)).labels, labels)
    np.testing.assert_array_equal(adaseg.SelfAdaptiveSegmentation().fit_predict(PointCloud(points)),
                                  labels)


def test_non_finite_rows_get_label_minus_one(small_scene):
    points = small_scene[0].copy()
    bad = [0, 17, 400, 4999]
    points[0, 0] = np.nan
    points[17, 2] = np.inf
    points[400] = np.nan
    points[4999, 1] = -np.inf
    r = adaseg.segment(points)
    assert r.n_points == 5000 and r.n_finite == 4996
    assert np.all(r.labels[bad] == -1)
    assert np.all(np.isnan(r.density[bad])) and np.all(np.isnan(r.normals[bad]))
    good = np.setdiff1d(np.arange(5000), bad)
    assert np.all(np.isfinite(r.density[good]))


def test_input_is_not_modified(points):
    before = points.copy()
    adaseg.segment(points)
    np.testing.assert_array_equal(points, before)
