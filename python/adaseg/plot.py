"""Pictures with matplotlib (optional: ``pip install adaseg[plot]``): the decision graph and
the segmented cloud, in the segment colours of the command line and the MeshLab filter."""

from __future__ import annotations

from typing import Any, Optional

import numpy as np

from . import _core

__all__ = ["decision_graph", "segmented_cloud"]


def _pyplot() -> Any:
    try:
        import matplotlib.pyplot as plt
    except ImportError as error:
        raise ImportError("adaseg.plot needs matplotlib, which is not installed: "
                          "pip install 'adaseg[plot]' (or pip install matplotlib)") from error
    return plt


def decision_graph(result: Any, ax: Any = None, *, title: Optional[str] = "Decision graph",
                   size: float = 2.0, seed_size: float = 40.0) -> Any:
    """The decision graph of the paper's Figs. 3 and 6d: every point's representativeness rho
    (x axis, dimensionless) against its diversity delta (y axis, in the cloud's units), the
    seeds that started a segment drawn larger in their segment's colour.

    ``result``: a :class:`adaseg.Segmentation`. ``ax``: matplotlib Axes to draw on (default: a
    new figure's). Returns the Axes.
    """
    plt = _pyplot()
    if ax is None:
        _, ax = plt.subplots(figsize=(6, 4.5))
    density = np.asarray(result.density)
    diversity = np.asarray(result.diversity)
    seeds = np.asarray(result.seeds, dtype=np.int64)
    finite = np.isfinite(density) & np.isfinite(diversity)
    ax.scatter(density[finite], diversity[finite], s=size, c="0.6", linewidths=0, label="points",
               rasterized=True)
    if seeds.size:
        colours = np.array([_core.segment_colour(k) for k in range(seeds.size)], dtype=float) / 255
        ax.scatter(density[seeds], diversity[seeds], s=seed_size, c=colours, edgecolors="black",
                   linewidths=0.5, label="seeds", zorder=3)
    ax.set_xlabel("representativeness ρ")
    ax.set_ylabel("diversity δ")
    if title:
        ax.set_title(title)
    return ax


def segmented_cloud(points: Any, labels: Any, ax: Any = None, *, size: float = 1.0,
                    max_points: Optional[int] = 100_000, seed: int = 0) -> Any:
    """A 3-D scatter of the points coloured by segment (label -1 grey).

    ``points``: (N, 3) array (or an object with ``.points``); ``labels``: (N,) integers.
    ``ax``: a 3-D matplotlib Axes (default: a new figure's). At most ``max_points`` points
    are drawn, picked at random with ``seed`` (None: all). Returns the Axes.
    """
    from ._segment import as_points

    plt = _pyplot()
    xyz = np.asarray(as_points(points), dtype=np.float64)
    labels = np.asarray(labels)
    if xyz.ndim != 2 or xyz.shape[1] != 3:
        raise ValueError(f"points must have shape (N, 3); got shape {xyz.shape}")
    if labels.shape != (xyz.shape[0],):
        raise ValueError(f"labels must have shape ({xyz.shape[0]},); got shape {labels.shape}")
    keep = np.all(np.isfinite(xyz), axis=1)
    index = np.flatnonzero(keep)
    if max_points is not None and index.size > max_points:
        index = np.sort(np.random.default_rng(seed).choice(index, size=max_points, replace=False))
    colours = _core.segment_colours(labels[index].astype(np.int32)) / 255.0
    if ax is None:
        fig = plt.figure(figsize=(6, 6))
        ax = fig.add_subplot(projection="3d")
    ax.scatter(xyz[index, 0], xyz[index, 1], xyz[index, 2], s=size, c=colours, linewidths=0,
               depthshade=False)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    try:
        extent = np.ptp(xyz[index], axis=0)
        ax.set_box_aspect(np.where(extent > 0, extent, 1.0))
    except (AttributeError, ValueError):
        pass
    return ax
