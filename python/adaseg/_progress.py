"""Progress reporting: a tqdm bar, plain lines on stderr, or the caller's own callable."""

from __future__ import annotations

import sys
from typing import Any, Callable, Optional

ProgressCallable = Callable[[str, float], Optional[bool]]


class _Reporter:
    """A progress callback of adaseg's own, closed when the run ends."""

    def __call__(self, stage: str, fraction: float) -> None:  # pragma: no cover - interface
        raise NotImplementedError

    def close(self) -> None:
        pass


class _TqdmReporter(_Reporter):
    """One tqdm bar, restarted for every stage (the stage's name is its description)."""

    def __init__(self, tqdm: Any) -> None:
        self._tqdm = tqdm
        self._bar: Any = None
        self._stage: Optional[str] = None

    def __call__(self, stage: str, fraction: float) -> None:
        if self._bar is None:
            self._bar = self._tqdm(total=100, unit="%", leave=False, dynamic_ncols=True,
                                   bar_format="{desc:<22}{percentage:3.0f}%|{bar}| {elapsed}")
        if stage != self._stage:
            self._stage = stage
            self._bar.reset(total=100)
            self._bar.set_description_str(f"adaseg: {stage}", refresh=False)
        self._bar.n = int(round(100 * min(max(fraction, 0.0), 1.0)))
        self._bar.refresh()

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()
            self._bar = None


class _LineReporter(_Reporter):
    """One line per stage on stderr, as the command line prints when stderr is not a terminal."""

    def __init__(self, stream: Any = None) -> None:
        self._stream = stream
        self._stage: Optional[str] = None

    def __call__(self, stage: str, fraction: float) -> None:
        if stage != self._stage:
            self._stage = stage
            stream = self._stream or sys.stderr
            print(f"adaseg: {stage}", file=stream, flush=True)


def reporter(progress: Any) -> Optional[ProgressCallable]:
    """``progress`` as the callback handed to the core.

    None/False: none (Ctrl-C still stops the run); True: a tqdm bar when tqdm is installed,
    else one line per stage on stderr; a callable ``(stage, fraction) -> bool | None``:
    called with the stage's name and the fraction of it done (0..1), at each stage's start and
    end and at most every 20 ms in between; returning False stops the run (adaseg.Cancelled).
    """
    if progress is None or progress is False:
        return None
    if progress is True:
        try:
            from tqdm.auto import tqdm
        except ImportError:
            return _LineReporter()
        return _TqdmReporter(tqdm)
    if callable(progress):
        return progress
    raise TypeError(f"progress must be None, True, False or a callable(stage, fraction); "
                    f"got {type(progress).__name__}")


def close(callback: Optional[ProgressCallable]) -> None:
    if isinstance(callback, _Reporter):
        callback.close()
