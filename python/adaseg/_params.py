"""Python keyword options -> the core's ``adaseg::Params``, with errors that name the option."""

from __future__ import annotations

import difflib
import numbers
from typing import Any, Dict, Mapping, Optional, Union

from . import _core

#: The core's default normal threshold (``Params.sigma``).
DEFAULT_SIGMA: float = _core.Params().sigma

SigmaLike = Union[float, str, None]

# Advanced options, the flat Python names of the fields of adaseg::Params (see segment.hpp):
# name -> (kind, what it is). Enumerations take the command line's words.
ADVANCED: Dict[str, tuple] = {
    "sigma_factor": ("real", "with sigma=None/'auto': sigma = sigma_factor x the normal spread"),
    "normal_method": ("choice", "Eq. 8 solver, used with relocation 'off': 'pca', 'robust' or 'ceres'"),
    "residual_scale": ("real", "lambda = 1 / (residual_scale * alpha)^2 in Eqs. 8-9"),
    "robust_max_iterations": ("int", "iterations of the reweighted fits (Eqs. 8-9)"),
    "robust_tolerance": ("real", "the reweighted fits stop once 1 - |n_new . n_old| < this"),
    "reweighting": ("choice", "weights of the reweighted fit: 'welsch' or 'stationary' (Eq. 8's gradient)"),
    "relocation": ("choice", "noise relocation, Eq. 9, whose plane fit gives the normals: 'on' or 'off' (True/False too)"),
    "curvature_gain": ("choice", "G in Eq. 12: 'one' or 'printed'"),
    "connectivity": ("choice", "reading of Sect. 4.2: 'mutual' or 'own'"),
    "normal_reference": ("choice", "normal compared with: 'current' seed or the 'segment' seed"),
    "small_segments": ("choice", "'merge', 'unassign' (label -1) or 'keep'"),
    "min_segment_neighbourhoods": ("real", "small = fewer points than this many mean neighbourhoods"),
    "min_isolated_neighbourhoods": ("real", "a small isolated segment stays with at least this many mean neighbourhoods"),
    "max_neighbour_bytes": ("int", "memory the neighbour lists may use (0: half the RAM)"),
    "normal_weight_width": ("real", "width of phi in Eq. 3 on the 1 - |cos| scale"),
    "radius_max_iterations": ("int", "iterations of Eq. 3"),
    "min_neighbours": ("int", "alpha is doubled until the median point has this many neighbours"),
}

#: Options that only Algorithm 2 (adaseg::grow) reads; the rest are fixed by the analysis.
GROWING = frozenset({"sigma_factor", "normal_reference", "small_segments", "min_segment_neighbourhoods",
                     "min_isolated_neighbourhoods"})

_INT32_MAX = 2**31 - 1


def sigma_value(sigma: Any) -> Optional[float]:
    """``None``/``'auto'`` -> None (automatic); a real number -> float (range checked by the core)."""
    if sigma is None:
        return None
    if isinstance(sigma, str):
        if sigma.strip().lower() == "auto":
            return None
        raise ValueError(f"sigma must be a number in (0, 1] or 'auto'; got {sigma!r}")
    if isinstance(sigma, bool) or not isinstance(sigma, numbers.Real):
        raise TypeError(f"sigma must be a number in (0, 1], None or 'auto'; got {type(sigma).__name__}")
    return float(sigma)


def threads_value(threads: Any) -> int:
    """``None`` -> 0 (OpenMP's default: all cores, or OMP_NUM_THREADS); else a whole number."""
    if threads is None:
        return 0
    if isinstance(threads, bool) or not isinstance(threads, numbers.Integral):
        raise TypeError(f"threads must be a positive whole number or None; got {threads!r}")
    threads = int(threads)
    if threads < 0 or threads > _INT32_MAX:
        raise ValueError(f"threads must be a positive whole number or None; got {threads}")
    return threads


def _option_value(name: str, value: Any) -> Any:
    kind = ADVANCED[name][0]
    if kind == "choice":
        if name == "relocation" and isinstance(value, bool):
            return "on" if value else "off"
        if not isinstance(value, str):
            raise TypeError(f"{name} must be one of {', '.join(_core.CHOICES[name])}; got {value!r}")
        return value.strip().lower()
    if kind == "int":
        if isinstance(value, bool) or not isinstance(value, numbers.Integral):
            raise TypeError(f"{name} must be a whole number; got {value!r}")
        value = int(value)
        lowest = 0 if name in ("min_neighbours", "max_neighbour_bytes") else -_INT32_MAX - 1
        highest = 2**63 - 1 if name == "max_neighbour_bytes" else _INT32_MAX
        if not lowest <= value <= highest:
            raise ValueError(f"{name} must be a whole number in [{lowest}, {highest}]; got {value}")
        return value
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a number; got {value!r}")
    return float(value)


def unknown_option(name: str, allowed) -> TypeError:
    close = difflib.get_close_matches(name, list(allowed), n=1)
    hint = f" (did you mean {close[0]!r}?)" if close else ""
    return TypeError(f"unknown option {name!r}{hint}; the options are: {', '.join(sorted(allowed))}")


def make_params(sigma: Any = DEFAULT_SIGMA, threads: Any = None,
                advanced: Optional[Mapping[str, Any]] = None) -> "_core.Params":
    """The core's Params from Python values. TypeError for a wrong type or an unknown option,
    ValueError (the core's message) for a value out of range."""
    params = _core.Params()
    params.sigma = sigma_value(sigma)
    params.threads = threads_value(threads)
    for name, value in (advanced or {}).items():
        if name not in ADVANCED:
            raise unknown_option(name, ADVANCED)
        setattr(params, name, _option_value(name, value))
    _core.validate(params)
    return params
