"""adaseg.read / adaseg.write and the command line's runs over the core's readers and writers
(core/src/io), and the same labels as the C++ command line."""

import json
import os
import subprocess

import numpy as np
import pytest

import adaseg
from adaseg.cli import main


@pytest.fixture
def scene_file(tmp_path, small_scene):
    points, parts = small_scene
    path = tmp_path / "scene.ply"
    adaseg.write(path, points.astype(np.float32), part=parts)
    return path


@pytest.mark.parametrize("ascii", [False, True])
def test_round_trip_keeps_types_and_values(tmp_path, small_scene, ascii):
    points, parts = small_scene
    n = len(points)
    fields = {
        "part": parts,                                     # int32
        "intensity": np.arange(n, dtype=np.uint16),
        "flag": np.arange(n) % 2 == 0,                     # bool -> uint8
        "weight": np.linspace(0, 1, n, dtype=np.float32),
        "time": np.linspace(0, 1e9, n),                    # float64
        "index": np.arange(n, dtype=np.int64),             # int64 -> int32
        "tiny": (np.arange(n) % 100 - 50).astype(np.int8),
    }
    for dtype in (np.float32, np.float64):
        path = tmp_path / f"cloud_{np.dtype(dtype).name}_{ascii}.ply"
        adaseg.write(path, points.astype(dtype), ascii=ascii, **fields)
        cloud = adaseg.read(path)
        assert list(cloud)[0] == "positions"
        assert cloud["positions"].dtype == dtype
        np.testing.assert_array_equal(cloud["positions"], points.astype(dtype))
        expected_types = {"part": np.int32, "intensity": np.uint16, "flag": np.uint8,
                          "weight": np.float32, "time": np.float64, "index": np.int32,
                          "tiny": np.int8}
        for name, values in fields.items():
            assert cloud[name].dtype == expected_types[name], name
            np.testing.assert_array_equal(cloud[name], np.asarray(values).astype(expected_types[name]))
        again = tmp_path / "again.ply"
        copy = dict(cloud)
        adaseg.write(again, copy.pop("positions"), ascii=ascii, **copy)
        again_cloud = adaseg.read(again)
        assert list(again_cloud) == list(cloud)
        for name in cloud:
            np.testing.assert_array_equal(again_cloud[name], cloud[name])


def test_labels_are_written_with_colours(tmp_path, small_scene):
    points, parts = small_scene
    r = adaseg.segment(points)
    path = tmp_path / "segmented.ply"
    adaseg.write(path, points, r.labels, label=parts, red=np.zeros(len(points), np.uint8))
    cloud = adaseg.read(path)
    np.testing.assert_array_equal(cloud["label"], r.labels)
    np.testing.assert_array_equal(cloud["input_label"], parts)
    assert "input_red" in cloud
    rgb = np.column_stack([cloud["red"], cloud["green"], cloud["blue"]])
    np.testing.assert_array_equal(rgb, r.colours())
    assert cloud["red"].dtype == np.uint8 and cloud["label"].dtype == np.int32


def test_non_finite_points_are_kept(tmp_path, small_scene):
    points = small_scene[0].copy()
    points[3] = np.nan
    path = tmp_path / "nan.ply"
    adaseg.write(path, points)
    back = adaseg.read(path)["positions"]
    assert np.all(np.isnan(back[3]))
    np.testing.assert_array_equal(back[4:], points[4:])


def test_read_errors(tmp_path):
    with pytest.raises(FileNotFoundError):
        adaseg.read(tmp_path / "missing.ply")
    garbage = tmp_path / "garbage.ply"
    garbage.write_bytes(b"not a ply file\n")
    with pytest.raises(adaseg.InputError, match="garbage.ply"):
        adaseg.read(garbage)
    with pytest.raises(OSError):
        adaseg.read(garbage)
    with pytest.raises(ValueError):
        adaseg.read(garbage)
    unknown = tmp_path / "cloud.unknown"
    unknown.write_text("1 2 3\n")
    with pytest.raises(adaseg.InputError):
        adaseg.read(unknown)


def test_errors_name_a_non_utf8_path_as_os_fsdecode_does(tmp_path, small_scene):
    """A file name that is not UTF-8 used to turn every error into a UnicodeDecodeError."""
    folder = os.fsencode(tmp_path)
    garbage = os.path.join(folder, b"bad_\xff.ply")
    with open(garbage, "wb") as f:
        f.write(b"not a ply file\n")
    for path in (garbage, os.fsdecode(garbage)):
        with pytest.raises(adaseg.InputError) as info:
            adaseg.read(path)
        assert os.fsdecode(garbage) + ": not a PLY file" in str(info.value)
    with pytest.raises(OSError, match="cannot create a temporary file") as info:
        adaseg.write(os.path.join(folder, b"no_\xfe", b"out.ply"), small_scene[0])
    assert os.fsdecode(os.path.join(folder, b"no_\xfe")) in str(info.value)


def test_write_errors(tmp_path, small_scene):
    points = small_scene[0]
    with pytest.raises(OSError):
        adaseg.write(tmp_path / "no" / "such" / "folder.ply", points)
    with pytest.raises(ValueError, match=r"shape \(N, 3\)"):
        adaseg.write(tmp_path / "a.ply", points[:, :2])
    with pytest.raises(ValueError, match="one value per point"):
        adaseg.write(tmp_path / "a.ply", points, extra=np.zeros(3))
    with pytest.raises(TypeError, match="no PLY type"):
        adaseg.write(tmp_path / "a.ply", points, extra=np.zeros(len(points), dtype=complex))
    with pytest.raises(ValueError, match="without spaces"):
        adaseg.write(tmp_path / "a.ply", points, **{"two words": np.zeros(len(points))})
    with pytest.raises(ValueError, match="labels must be"):
        adaseg.write(tmp_path / "a.ply", points, labels=np.zeros(3, dtype=int))
    with pytest.raises(ValueError, match="64-bit"):
        adaseg.write(tmp_path / "a.ply", points, big=np.full(len(points), 2**40))
    assert not (tmp_path / "a.ply").exists()


def test_xyz_and_csv(tmp_path, small_scene):
    points = small_scene[0]
    path = tmp_path / "cloud.xyz"
    np.savetxt(path, np.column_stack([points, np.arange(len(points))]), fmt="%.9g")
    cloud = adaseg.read(path)
    np.testing.assert_allclose(cloud["positions"], points, rtol=1e-8)
    assert len(cloud) == 2


def test_cli_segment_like_the_cpp_command(tmp_path, scene_file, small_scene, capsys):
    out = tmp_path / "out.ply"
    stats = tmp_path / "stats.json"
    graph = tmp_path / "graph.svg"
    argv = ["segment", str(scene_file), "-o", str(out), "--stats", str(stats),
            "--decision-graph", str(graph), "--sigma", "0.003", "--threads", "2"]
    assert main(argv) == 0
    err = capsys.readouterr().err
    assert "adaseg: 5000 points, alpha" in err and "segments" in err
    cloud = adaseg.read(out)
    expected = adaseg.segment(small_scene[0].astype(np.float32), 0.003).labels
    np.testing.assert_array_equal(cloud["label"], expected)
    np.testing.assert_array_equal(cloud["part"], small_scene[1])
    assert cloud["positions"].dtype == np.float32
    s = json.loads(stats.read_text())
    assert s["points"] == 5000 and s["segments"] == len(s["segment_sizes"]) == len(s["seeds"])
    assert s["sigma"] == 0.003 and s["sigma_automatic"] is False and "growing" in s["seconds"]
    assert graph.exists() and (tmp_path / "graph.csv").exists()
    # existing outputs are refused without --force
    assert main(argv) == 1
    assert "exists" in capsys.readouterr().err
    assert main(argv + ["--force", "--quiet", "--sigma", "auto"]) == 0
    assert capsys.readouterr().err == ""
    assert json.loads(stats.read_text())["sigma_automatic"] is True


def test_cli_evaluate_and_synthetic(tmp_path, capsys):
    scene = tmp_path / "synthetic.ply"
    assert main(["synthetic", str(scene), "--points", "5000", "--noise", "0.001", "--seed", "3"]) == 0
    cloud = adaseg.read(scene)
    assert cloud["positions"].shape == (5000, 3) and cloud["positions"].dtype == np.float32
    points, parts = adaseg.primitives_scene(5000, 0.001, 3)
    np.testing.assert_array_equal(cloud["positions"], points.astype(np.float32))
    np.testing.assert_array_equal(cloud["part"], parts)
    capsys.readouterr()
    assert main(["evaluate", str(scene), "--truth", "part", "-q"]) == 0
    out = capsys.readouterr().out
    assert "adjusted Rand index" in out
    assert main(["evaluate", str(scene), "--truth", "nothing", "-q"]) == 1
    assert "has no property 'nothing'" in capsys.readouterr().err


def test_cli_bad_input_file(tmp_path, capsys):
    bad = tmp_path / "bad.ply"
    bad.write_text("ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nend_header\n1\n")
    assert main(["segment", str(bad), "-o", str(tmp_path / "o.ply")]) == 1
    assert "bad.ply" in capsys.readouterr().err
    assert not (tmp_path / "o.ply").exists()
    few = tmp_path / "few.xyz"
    few.write_text("0 0 0\n1 0 0\n0 1 0\n")
    assert main(["segment", str(few), "-o", str(tmp_path / "o.ply")]) == 1
    assert "need at least 16 points" in capsys.readouterr().err
    assert not os.path.exists(tmp_path / "o.ply")


def _cpp_command_line():
    """The C++ adaseg built by scripts/build (or ADASEG_CLI), or None."""
    here = os.path.dirname(os.path.abspath(__file__))
    path = os.environ.get("ADASEG_CLI") or os.path.join(here, "..", "..", "build", "core", "adaseg")
    return path if os.path.isfile(path) and os.access(path, os.X_OK) else None


@pytest.mark.skipif(_cpp_command_line() is None,
                    reason="the C++ command line is not built (scripts/build, or set ADASEG_CLI)")
def test_same_labels_as_the_cpp_command_line(tmp_path):
    """The module and the C++ command line run the same core: identical labels on one file."""
    sample = tmp_path / "scene.ply"
    points, parts = adaseg.primitives_scene(8000, 0.002, 5)
    adaseg.write(sample, points, part=parts)
    out = tmp_path / "cpp.ply"
    run = subprocess.run([_cpp_command_line(), "segment", str(sample), "-o", str(out), "-q"],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    cpp_labels = adaseg.read(out)["label"]
    ours = adaseg.segment(adaseg.read(sample)["positions"])
    np.testing.assert_array_equal(ours.labels, cpp_labels)
    assert ours.n_segments == len(set(cpp_labels.tolist()) - {-1})
