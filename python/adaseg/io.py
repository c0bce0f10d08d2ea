"""Reading and writing point clouds: the core's readers and writers (PLY, PCD, XYZ/TXT/CSV,
OFF/OBJ/STL), and LAS/LAZ through laspy (optional: ``pip install adaseg[las]``)."""

from __future__ import annotations

import errno
import os
from typing import Any, Dict, Optional

import numpy as np

from . import _core

__all__ = ["read", "write", "read_las"]

PathLike = Any  # str, bytes or os.PathLike

_LABEL_FIELDS = ("label", "red", "green", "blue")


def _io_module() -> Any:
    try:
        from . import _io
    except ImportError as error:
        raise ImportError(f"adaseg's file readers and writers are not usable in this build: {error}") from error
    return _io


def _path(path: PathLike) -> bytes:
    if not isinstance(path, (str, bytes, os.PathLike)):
        raise TypeError(f"path must be a str, bytes or os.PathLike; got {type(path).__name__}")
    return os.fsencode(path)


def read(path: PathLike) -> Dict[str, np.ndarray]:
    """Reads a point cloud: ``{"positions": (N, 3) array, <property>: (N,) array, ...}``.

    By extension (case-insensitive): .ply (ASCII and binary), .pcd (ASCII and binary),
    .xyz/.txt/.csv (three or more numeric columns; the extra ones become properties),
    .off/.obj/.stl (a mesh's vertices), .las/.laz (through :func:`read_las`).
    Positions are float32 or float64 as the file stored them (so that :func:`write` keeps the
    precision); every extra per-point property keeps its stored type (uint8 colours, ...), in
    file order. A property named "positions" is returned as "input_positions".

    Raises FileNotFoundError for a missing file and adaseg.InputError (an OSError and a
    ValueError) for one that cannot be read, naming the file and the line or point.
    """
    raw = _path(path)
    if os.fsdecode(raw).lower().endswith((".las", ".laz")):
        return read_las(path)
    if not os.path.exists(raw):
        raise FileNotFoundError(errno.ENOENT, os.strerror(errno.ENOENT), os.fsdecode(raw))
    positions, properties = _io_module().read(raw)
    out: Dict[str, np.ndarray] = {"positions": positions}
    for name, values in properties:
        out["input_positions" if name == "positions" else name] = values
    return out


def read_mesh(path: PathLike) -> Dict[str, Any]:
    """Reads a mesh (.off, .obj, .stl) with its faces: ``{"positions": (N, 3) float64, "faces":
    (F, 3) int64 for a triangle mesh, else a list of index arrays}``, faces in file order.
    Errors as :func:`read`."""
    raw = _path(path)
    if not os.path.exists(raw):
        raise FileNotFoundError(errno.ENOENT, os.strerror(errno.ENOENT), os.fsdecode(raw))
    positions, offsets, indices = _io_module().read_mesh_faces(raw)
    offsets = np.asarray(offsets, dtype=np.int64)
    indices = np.asarray(indices, dtype=np.int64)
    sizes = np.diff(offsets)
    if sizes.size and np.all(sizes == 3):
        faces: Any = indices.reshape(-1, 3)
    else:
        faces = [indices[offsets[f]:offsets[f + 1]] for f in range(sizes.size)]
    return {"positions": positions, "faces": faces}


def read_seg(path: PathLike) -> np.ndarray:
    """Reads a Princeton Segmentation Benchmark .seg file: one int32 label per face, in face
    order (blank lines skipped). Errors as :func:`read`, naming the line."""
    raw = _path(path)
    if not os.path.exists(raw):
        raise FileNotFoundError(errno.ENOENT, os.strerror(errno.ENOENT), os.fsdecode(raw))
    return _io_module().read_seg(raw)


def _field_array(name: str, values: Any, n: int) -> np.ndarray:
    if not name or any(c.isspace() for c in name) or not name.isprintable():
        raise ValueError(f"field name {name!r}: PLY property names are printable, without spaces")
    array = np.asarray(values)
    if array.shape != (n,):
        raise ValueError(f"field {name!r} must have shape ({n},), one value per point; got shape "
                         f"{array.shape}")
    kind = array.dtype.kind
    if kind == "b":
        return array.astype(np.uint8)
    if kind in "iu" and array.dtype.itemsize == 8:
        # PLY has no 64-bit integers: the smallest 32-bit type that holds the values.
        for target in (np.int32, np.uint32):
            info = np.iinfo(target)
            if n == 0 or (array.min() >= info.min and array.max() <= info.max):
                return array.astype(target)
        raise ValueError(f"field {name!r}: values beyond 32 bits; PLY has no 64-bit integers")
    if kind == "f" and array.dtype.itemsize < 4:
        return array.astype(np.float32)
    if kind == "f" and array.dtype.itemsize > 8:
        return array.astype(np.float64)
    if kind not in "iuf":
        raise TypeError(f"field {name!r}: dtype {array.dtype} has no PLY type; use an integer, "
                        "float or bool array")
    return array.astype(array.dtype.newbyteorder("="), copy=False)


def write(path: PathLike, points: Any, labels: Any = None, *, ascii: bool = False,
          **fields: Any) -> None:
    """Writes a PLY file (binary little endian; ``ascii=True`` for text), atomically: a
    temporary file in the same folder renamed over ``path`` once complete. An existing file
    is replaced.

    ``points``: (N, 3) array (or an object with ``.points``); float32 positions are written
    as float, others as double. ``labels``: optional (N,) segment per point, written as an int
    ``label`` with a colour per segment (uint8 ``red``, ``green``, ``blue``), as the command
    line writes; fields named label/red/green/blue are then kept as input_label, ... .
    ``**fields``: more per-point (N,) arrays, each written with its own type (bool as uint8,
    64-bit integers as 32-bit when the values fit). To copy a file with its properties:
    ``cloud = adaseg.read(src); adaseg.write(dst, cloud.pop("positions"), **cloud)``.
    """
    from ._segment import as_points

    raw = _path(path)
    array = as_points(points)
    _core.check_points(array)  # TypeError / ValueError naming what is expected
    io = _io_module()
    n = array.shape[0]
    items = list(fields.items())
    if labels is not None:
        labels = np.asarray(labels)
        if labels.shape != (n,) or labels.dtype.kind not in "iu":
            raise ValueError(f"labels must be an integer array of shape ({n},); got "
                             f"{labels.dtype} of shape {labels.shape}")
        if labels.size and (labels.min() < -2**31 or labels.max() >= 2**31):
            raise ValueError("labels must fit in 32 bits")
        labels = labels.astype(np.int32)
        renamed = [(f"input_{k}" if k in _LABEL_FIELDS else k, v) for k, v in items]
        rgb = _core.segment_colours(labels)
        items = renamed + [("label", labels), ("red", rgb[:, 0]), ("green", rgb[:, 1]),
                           ("blue", rgb[:, 2])]
    prepared = [(name, _field_array(name, values, n)) for name, values in items]
    io.write(raw, array, prepared, bool(ascii))


def read_las(path: PathLike) -> Dict[str, np.ndarray]:
    """Reads a LAS/LAZ file through laspy (``pip install adaseg[las]``; LAZ also needs
    ``lazrs`` or ``laszip``): ``{"positions": (N, 3) float64 (scaled x, y, z), <dimension>:
    (N,) array, ...}`` with every other point dimension (intensity, classification,
    return_number, gps_time, red, green, blue, ...) under laspy's lower-case name.
    """
    try:
        import laspy
    except ImportError as error:
        raise ImportError("adaseg.read_las needs laspy, which is not installed: "
                          "pip install 'adaseg[las]' (or pip install laspy)") from error
    raw = _path(path)
    if not os.path.exists(raw):
        raise FileNotFoundError(errno.ENOENT, os.strerror(errno.ENOENT), os.fsdecode(raw))
    las = laspy.read(os.fsdecode(raw))
    out: Dict[str, np.ndarray] = {
        "positions": np.column_stack([np.asarray(las.x, dtype=np.float64),
                                      np.asarray(las.y, dtype=np.float64),
                                      np.asarray(las.z, dtype=np.float64)])}
    for name in las.point_format.dimension_names:
        if name in ("X", "Y", "Z"):
            continue
        key = "input_positions" if name == "positions" else name
        out[key] = np.array(las[name])
    return out
