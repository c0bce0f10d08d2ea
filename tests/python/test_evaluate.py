"""scripts/evaluate on a small data folder (one maize plant subsampled to 2000 points and the
flame set), and the bound metrics and baselines."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import adaseg

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT.parent / "shared" / "data"


def test_metrics_bound():
    truth = [0, 0, 0, 1, 1, 1]
    labels = [0, 0, 1, 1, 2, 2]
    # Worked out in tests/test_benchmark_metrics.cpp.
    assert adaseg.consistency_error(truth, labels) == pytest.approx({"gce": 1 / 6, "lce": 1 / 6})
    assert adaseg.rand_index([0, 0, 1, 1], [0, 0, 0, 1]) == pytest.approx(0.5)
    h = adaseg.hamming_distance([0, 0, 0, 1], [0, 0, 1, 1], weights=[1, 1, 6, 2])
    assert h["missing"] == pytest.approx(0.2) and h["false_alarm"] == pytest.approx(0.2)
    m = adaseg.match_parts([0, 0, 1, 1], [5, 5, 7, 7])
    assert m["accuracy"] == 1.0 and m["over_segmented"] == 0 and m["under_segmented"] == 0
    row = adaseg.evaluate(truth, labels)
    assert row["n_segments"] == 3 and row["ari"] < 1
    with pytest.raises(ValueError):
        adaseg.rand_index([0, 1], [0])
    with pytest.raises(ValueError):
        adaseg.hamming_distance([0, 1], [0, 1], weights=[1])


def test_mesh_faces_and_seg(tmp_path):
    off = tmp_path / "two.off"
    off.write_text("OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n")
    mesh = adaseg.read_mesh(off)
    np.testing.assert_array_equal(mesh["faces"], [[0, 1, 2], [0, 2, 3]])
    assert mesh["positions"].shape == (4, 3)
    seg = tmp_path / "two.seg"
    seg.write_text("3\n5\n")
    np.testing.assert_array_equal(adaseg.read_seg(seg), [3, 5])
    seg.write_text("3\nx\n")
    with pytest.raises(ValueError, match="line 2"):
        adaseg.read_seg(seg)


def test_cut_discrepancy_bound():
    # The strip of tests/test_mesh_metrics.cpp: cuts one unit apart, so CD * radius = 2.
    vertices = np.array([[x, y, 0] for x in range(5) for y in range(2)], dtype=float)
    faces = [f for x in range(4) for f in ([2 * x, 2 * x + 2, 2 * x + 3], [2 * x, 2 * x + 3, 2 * x + 1])]
    split = lambda cut: np.repeat([0 if x < cut else 1 for x in range(4)], 2)
    # Equal areas: the radius is the mean distance of the triangles' centres to (2, 0.5).
    centres = vertices[np.asarray(faces)].mean(axis=1)
    radius = np.linalg.norm(centres - [2, 0.5, 0], axis=1).mean()
    cd = adaseg.cut_discrepancy(vertices, faces, split(2), split(3))
    assert cd == pytest.approx(2 / radius)
    assert adaseg.cut_discrepancy(vertices, faces, split(2), 5 - split(2)) == 0
    assert np.isnan(adaseg.cut_discrepancy(vertices, faces, split(0), split(2)))
    with pytest.raises(ValueError):
        adaseg.cut_discrepancy(vertices, [[0, 1, 99]], [0], [0])


def test_baselines_bound():
    points, parts = adaseg.crease(3000, 60.0, 0.0, 2)
    r = adaseg.region_growing_rabbani(points)
    assert r["n_segments"] == 2 and r["labels"].shape == (3000,)
    assert adaseg.adjusted_rand_index(parts, r["labels"]) > 0.9
    rng = np.random.default_rng(1)
    blobs = np.vstack([rng.normal(0, 1, (200, 3)), rng.normal(0, 1, (200, 3)) + [20, 0, 0]])
    d = adaseg.density_peaks(blobs, cutoff=1.0, centres=2)
    assert adaseg.adjusted_rand_index(np.repeat([0, 1], 200), d["labels"]) == 1.0
    with pytest.raises(ValueError):
        adaseg.density_peaks(blobs, cutoff=1.0, centres=2, kernel="box")
    with pytest.raises(ValueError):
        adaseg.density_peaks(blobs, cutoff=0.0, centres=2)


def test_evaluate_script_on_a_small_folder(tmp_path):
    plant = DATA / "maize" / "maize_28.2.23_1.ply"
    flame = DATA / "clustering2d" / "flame.txt"
    if not plant.exists() or not flame.exists():
        pytest.fail(f"the shared data is missing: needs {plant} and {flame}")
    pytest.importorskip("matplotlib")
    cloud = adaseg.read(str(plant))
    keep = np.sort(np.random.default_rng(0).choice(len(cloud["positions"]), 2000, replace=False))
    data = tmp_path / "data"
    (data / "maize").mkdir(parents=True)
    (data / "clustering2d").mkdir()
    with open(data / "maize" / "small.ply", "w") as f:
        f.write("ply\nformat ascii 1.0\nelement vertex 2000\nproperty double x\nproperty double y\n"
                "property double z\nproperty int label\nend_header\n")
        for p, l in zip(cloud["positions"][keep], np.asarray(cloud["label"])[keep].astype(int)):
            f.write(f"{float(p[0])!r} {float(p[1])!r} {float(p[2])!r} {int(l)}\n")
    (data / "clustering2d" / "flame.txt").write_text(flame.read_text())
    # One Princeton model (the human, 1) with its human segmentations.
    (data / "psb" / "off").mkdir(parents=True)
    (data / "psb" / "seg" / "1").mkdir(parents=True)
    (data / "psb" / "off" / "1.off").write_bytes((DATA / "psb" / "off" / "1.off").read_bytes())
    for seg in (DATA / "psb" / "seg" / "1").glob("*.seg"):
        (data / "psb" / "seg" / "1" / seg.name).write_bytes(seg.read_bytes())
    out = tmp_path / "out"
    subprocess.run([sys.executable, str(ROOT / "scripts" / "evaluate"), str(data), "--output",
                    str(out), "--quick"], check=True, timeout=600)
    text = (out / "results.md").read_text(encoding="utf-8")
    assert "## small: 2000 points" in text
    for method in ("ours (σ", "Rabbani (PCL tutorial)", "Rabbani (grid best", "density peaks"):
        assert method in text
    assert "noise of 0.3%" in text and "noise of 0.6%" in text
    assert "## Overall" in text and "Princeton" in text
    assert "| Human (1) |" in text and "| **Overall** |" in text
    for name in ("small.png", "sigma_sweep.png", "decision_graph_flame.png"):
        assert (out / "figures" / name).stat().st_size > 1000, name
    assert not (out / "figures" / "decision_graph_aggregation.png").exists()
