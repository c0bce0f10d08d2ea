"""Shared scenes for the Python tests. Clouds come from the core's primitives_scene (ten known
parts), small enough that the whole run stays well under a minute on two cores."""

import numpy as np
import pytest

import adaseg


@pytest.fixture(scope="session")
def scene():
    """20k points, 10 parts, no noise: (points float64 C-ordered, parts int32)."""
    return adaseg.primitives_scene(20000, 0.0, 1)


@pytest.fixture(scope="session")
def small_scene():
    """5k points with a little noise."""
    return adaseg.primitives_scene(5000, 0.002, 2)


@pytest.fixture(scope="session")
def scene_result(scene):
    return adaseg.segment(scene[0])


@pytest.fixture
def points(small_scene):
    return small_scene[0].copy()


def same_labels(a, b):
    np.testing.assert_array_equal(a, b)
