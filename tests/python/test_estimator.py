"""SelfAdaptiveSegmentation follows scikit-learn's estimator conventions."""

import inspect

import numpy as np
import pytest

import adaseg
from adaseg import SelfAdaptiveSegmentation


def test_fit_and_fit_predict(small_scene):
    points = small_scene[0]
    model = SelfAdaptiveSegmentation(sigma=0.01)
    assert model.fit(points) is model
    expected = adaseg.segment(points, 0.01)
    np.testing.assert_array_equal(model.labels_, expected.labels)
    assert isinstance(model.result_, adaseg.Segmentation)
    assert model.n_segments_ == expected.n_segments and model.n_features_in_ == 3
    np.testing.assert_array_equal(SelfAdaptiveSegmentation(0.01).fit_predict(points, y=np.zeros(5)),
                                  expected.labels)


def test_init_stores_arguments_verbatim():
    odd = object()
    model = SelfAdaptiveSegmentation(sigma="AUTO", threads=odd, normal_method="nonsense")
    assert model.sigma == "AUTO" and model.threads is odd and model.normal_method == "nonsense"
    with pytest.raises(ValueError, match="normal_method"):
        model.set_params(threads=None).fit(np.random.default_rng(0).random((100, 3)))
    assert not hasattr(model, "labels_")


def test_get_params_names_every_init_argument():
    model = SelfAdaptiveSegmentation()
    names = [p for p in inspect.signature(SelfAdaptiveSegmentation.__init__).parameters if p != "self"]
    assert sorted(model.get_params()) == sorted(names)
    assert model.get_params(deep=False) == model.get_params(deep=True)
    for name in names:
        if name not in ("sigma", "threads", "progress"):
            assert name in adaseg._params.ADVANCED, name


def test_set_params_and_clone_by_hand(small_scene):
    model = SelfAdaptiveSegmentation()
    assert model.set_params(sigma=0.02, small_segments="keep") is model
    assert model.sigma == 0.02 and model.small_segments == "keep"
    with pytest.raises(ValueError, match="Invalid parameter 'sigmaa'"):
        model.set_params(sigmaa=1)
    clone = type(model)(**model.get_params())
    np.testing.assert_array_equal(clone.fit_predict(small_scene[0]), model.fit_predict(small_scene[0]))


def test_repr_shows_changed_arguments():
    assert repr(SelfAdaptiveSegmentation()) == "SelfAdaptiveSegmentation()"
    assert repr(SelfAdaptiveSegmentation(0.01, threads=2)) == \
        "SelfAdaptiveSegmentation(sigma=0.01, threads=2)"


def test_with_scikit_learn_when_installed(small_scene):
    base = pytest.importorskip("sklearn.base")
    model = SelfAdaptiveSegmentation(sigma=0.02)
    clone = base.clone(model)
    assert clone is not model and clone.get_params() == model.get_params()
    np.testing.assert_array_equal(clone.fit_predict(small_scene[0]),
                                  adaseg.segment(small_scene[0], 0.02).labels)
