"""adaseg.plot with matplotlib (skipped when it is missing) and its message when missing."""

import sys

import numpy as np
import pytest

import adaseg


def test_clear_message_without_matplotlib(monkeypatch, scene_result):
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    monkeypatch.setitem(sys.modules, "matplotlib.pyplot", None)
    with pytest.raises(ImportError, match=r"pip install 'adaseg\[plot\]'"):
        adaseg.plot.decision_graph(scene_result)


def test_decision_graph_and_cloud(scene, scene_result, tmp_path):
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ax = adaseg.plot.decision_graph(scene_result)
    assert "ρ" in ax.get_xlabel() and "δ" in ax.get_ylabel()
    seeds = ax.collections[1]
    assert len(seeds.get_offsets()) == scene_result.n_segments
    first = tuple(np.round(seeds.get_facecolors()[0][:3] * 255).astype(int))
    assert first == adaseg.segment_colour(0)
    np.testing.assert_allclose(seeds.get_offsets()[0], [scene_result.density[scene_result.seeds[0]],
                                                        scene_result.diversity[scene_result.seeds[0]]])
    ax.figure.savefig(tmp_path / "graph.png")
    ax3 = adaseg.plot.segmented_cloud(scene[0], scene_result.labels, max_points=5000)
    assert ax3.name == "3d"
    ax3.figure.savefig(tmp_path / "cloud.png")
    fig, mine = plt.subplots()
    assert adaseg.plot.decision_graph(scene_result, ax=mine) is mine
    with pytest.raises(ValueError, match="labels must have shape"):
        adaseg.plot.segmented_cloud(scene[0], scene_result.labels[:10])
    plt.close("all")
    assert (tmp_path / "graph.png").stat().st_size > 1000
