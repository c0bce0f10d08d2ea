"""adaseg.read_las through laspy (skipped when laspy is missing) and its message when missing."""

import sys

import numpy as np
import pytest

import adaseg


def test_clear_message_without_laspy(monkeypatch, tmp_path):
    monkeypatch.setitem(sys.modules, "laspy", None)
    with pytest.raises(ImportError, match=r"pip install 'adaseg\[las\]'"):
        adaseg.read_las(tmp_path / "scan.las")
    with pytest.raises(ImportError, match="laspy"):
        adaseg.read(tmp_path / "scan.LAS")


def test_read_las(tmp_path, small_scene):
    laspy = pytest.importorskip("laspy")
    points, parts = small_scene
    header = laspy.LasHeader(point_format=3, version="1.2")
    header.scales = np.array([1e-4, 1e-4, 1e-4])
    header.offsets = np.array([1000.0, 2000.0, 0.0])
    las = laspy.LasData(header)
    las.x = points[:, 0] + 1000
    las.y = points[:, 1] + 2000
    las.z = points[:, 2]
    las.classification = (parts % 32).astype(np.uint8)
    las.intensity = np.arange(len(points), dtype=np.uint16)
    path = tmp_path / "scan.las"
    las.write(str(path))

    for cloud in (adaseg.read_las(path), adaseg.read(str(path))):
        assert cloud["positions"].dtype == np.float64 and cloud["positions"].shape == points.shape
        np.testing.assert_allclose(cloud["positions"], points + [1000, 2000, 0], atol=1e-4)
        np.testing.assert_array_equal(cloud["classification"], parts % 32)
        np.testing.assert_array_equal(cloud["intensity"], np.arange(len(points)))
        assert "X" not in cloud and "red" in cloud
    r = adaseg.segment(adaseg.read_las(path)["positions"])
    assert adaseg.adjusted_rand_index(parts, r.labels) > 0.5
    with pytest.raises(FileNotFoundError):
        adaseg.read_las(tmp_path / "missing.las")
