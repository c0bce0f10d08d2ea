"""Type stubs of adaseg._io, the core's readers and writers (python/src/bindings_io.cpp)."""

from typing import Any, List, Tuple, Union

import numpy as np
import numpy.typing as npt

_Path = Union[str, bytes]

def read(path: _Path) -> Tuple[npt.NDArray[Any], List[Tuple[str, npt.NDArray[Any]]]]:
    """(positions (N, 3) float32 or float64 as stored, [(property name, (N,) values)])."""

def read_mesh_faces(path: _Path) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.uint64], npt.NDArray[np.uint32]]: ...
def write(path: _Path, points: npt.NDArray[Any], fields: List[Tuple[str, npt.NDArray[Any]]],
          ascii: bool = False) -> None:
    """PLY: positions (float32 arrays as float, others as double) and 1-D fields of int8,
    uint8, int16, uint16, int32, uint32, float32 or float64."""

def write_decision_graph(svg: _Path, csv: _Path, density: npt.ArrayLike, diversity: npt.ArrayLike,
                         score: npt.ArrayLike, labels: npt.ArrayLike, seeds: npt.ArrayLike,
                         title: str = "Decision graph") -> None:
    """SVG and CSV of the decision graph; an empty path skips that file."""
