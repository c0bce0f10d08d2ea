"""Progress, cancellation, Ctrl-C, the GIL and threads."""

import signal
import threading
import time

import numpy as np
import pytest

import adaseg


@pytest.fixture(scope="module")
def big_points():
    """200k points: several seconds of work, so that an interrupt lands mid-run."""
    return adaseg.primitives_scene(200_000, 0.001, 5)[0]


@pytest.fixture(scope="module")
def medium_points():
    """50k points: about a second of work."""
    return adaseg.primitives_scene(50_000, 0.001, 6)[0]


def test_progress_callable_sees_every_stage(points):
    calls = []
    r = adaseg.segment(points, progress=lambda stage, fraction: calls.append((stage, fraction)))
    stages = list(dict.fromkeys(stage for stage, _ in calls))
    assert stages == list(r.timings)
    assert all(0.0 <= f <= 1.0 for _, f in calls)
    for stage in stages:
        fractions = [f for s, f in calls if s == stage]
        assert fractions[0] == 0.0 and fractions[-1] == 1.0


def test_progress_returning_true_or_none_goes_on(points):
    assert adaseg.segment(points, progress=lambda s, f: True).n_points == len(points)
    assert adaseg.segment(points, progress=lambda s, f: None).n_points == len(points)


def test_progress_returning_false_cancels(points):
    seen = []

    def stop_at_density(stage, fraction):
        seen.append(stage)
        return stage != "density"

    with pytest.raises(adaseg.Cancelled, match="cancelled by the progress callback"):
        adaseg.segment(points, progress=stop_at_density)
    assert seen[-1] == "density"
    assert issubclass(adaseg.Cancelled, KeyboardInterrupt)
    with pytest.raises(KeyboardInterrupt):
        adaseg.analyse(points, progress=lambda s, f: False)


def test_exception_in_progress_is_raised_as_it_was(points):
    class Oops(Exception):
        pass

    def fail(stage, fraction):
        if stage == "relocation":
            raise Oops("from the callback")

    with pytest.raises(Oops, match="from the callback"):
        adaseg.segment(points, progress=fail)
    def ctrl_c(stage, fraction):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt) as info:
        adaseg.segment(points, progress=ctrl_c)
    assert type(info.value) is KeyboardInterrupt
    bad_truth = type("Bad", (), {"__bool__": lambda self: 1 / 0})()
    with pytest.raises(ZeroDivisionError):
        adaseg.segment(points, progress=lambda s, f: bad_truth)
    # Afterwards everything works as before.
    assert adaseg.segment(points).n_points == len(points)


def test_tqdm_and_plain_progress(points, capsys):
    adaseg.segment(points, progress=True)
    err = capsys.readouterr().err
    assert "adaseg: " in err
    adaseg.segment(points, progress=False)
    assert capsys.readouterr().err == ""


class _DefaultSigint:
    """Python's own SIGINT handler (KeyboardInterrupt) while the test runs."""

    def __enter__(self):
        self.previous = signal.signal(signal.SIGINT, signal.default_int_handler)

    def __exit__(self, *exc):
        signal.signal(signal.SIGINT, self.previous)


@pytest.fixture(scope="module")
def big_run_seconds(big_points):
    start = time.monotonic()
    adaseg.segment(big_points)
    return time.monotonic() - start


def test_sigint_from_a_timer_thread_stops_a_long_run(big_points, big_run_seconds):
    """No progress callback: the core's own progress reports check for signals."""
    sent = []

    def interrupt():
        sent.append(time.monotonic())
        signal.raise_signal(signal.SIGINT)

    with _DefaultSigint():
        timer = threading.Timer(0.3, interrupt)
        start = time.monotonic()
        timer.start()
        with pytest.raises(KeyboardInterrupt) as info:
            adaseg.segment(big_points)
        stopped = time.monotonic()
        timer.join()
    assert type(info.value) is KeyboardInterrupt
    assert sent, "the run ended before the signal was sent"
    # Stopped at the running stage's next check, not after the whole run (some stages, the
    # neighbour search above all, check seldom; see the report in the README).
    assert stopped - sent[0] < max(1.0, 0.5 * big_run_seconds), \
        f"took {stopped - sent[0]:.2f} s to stop; a whole run takes {big_run_seconds:.2f} s"
    assert stopped - start < big_run_seconds
    # The core is usable again at once.
    assert adaseg.segment(big_points[:5000]).n_points == 5000


def test_sigint_in_a_frequently_reporting_stage_stops_within_a_fraction_of_a_second(big_points):
    """The signal comes from another thread once the relocation stage (Eq. 9) is under way."""
    stage = []
    sent = []

    def watch(name, fraction):
        stage.append((name, fraction))

    def interrupt_in_relocation():
        while not any(name == "relocation" and f > 0.05 for name, f in stage[-3:]):
            time.sleep(0.001)
        sent.append(time.monotonic())
        signal.raise_signal(signal.SIGINT)

    with _DefaultSigint():
        thread = threading.Thread(target=interrupt_in_relocation, daemon=True)
        thread.start()
        with pytest.raises(KeyboardInterrupt):
            adaseg.segment(big_points, progress=watch)
        stopped = time.monotonic()
        thread.join(5)
    assert sent and stopped - sent[0] < 0.5, f"took {stopped - sent[0]:.2f} s to stop"
    assert stage[-1][0] == "relocation" and stage[-1][1] < 1.0


def test_gil_is_released_while_the_core_runs(medium_points):
    counter = [0]
    stop = threading.Event()

    def count():
        while not stop.is_set():
            counter[0] += 1

    thread = threading.Thread(target=count)
    thread.start()
    try:
        time.sleep(0.05)
        before = counter[0]
        start = time.monotonic()
        adaseg.segment(medium_points)
        seconds = time.monotonic() - start
        during = counter[0] - before
    finally:
        stop.set()
        thread.join()
    assert seconds > 0.2
    # Held, the GIL would let the counter move only between progress reports.
    assert during > 10_000 * seconds, f"{during} increments in {seconds:.2f} s"


def test_two_python_threads_segment_at_once(small_scene):
    points = small_scene[0]
    expected = adaseg.segment(points).labels
    results = [None, None]

    def run(i):
        results[i] = adaseg.segment(points, threads=1).labels

    threads = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for labels in results:
        np.testing.assert_array_equal(labels, expected)


def test_thread_count_does_not_change_the_result(scene):
    points = scene[0]
    one = adaseg.segment(points, threads=1)
    two = adaseg.segment(points, threads=2)
    np.testing.assert_array_equal(one.labels, two.labels)
    np.testing.assert_array_equal(one.seeds, two.seeds)
    np.testing.assert_array_equal(one.normals, two.normals)
    np.testing.assert_array_equal(one.density, two.density)
    again = adaseg.segment(points, threads=2)
    np.testing.assert_array_equal(again.labels, two.labels)
