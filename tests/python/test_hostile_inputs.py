"""Every hostile input of tests/hostile/hostile_inputs.py through every entry point: the C++
command line from the build, the Python module (in a subprocess, so that a crash is seen) and
the MeshLab filter in meshlabserver. No entry point may crash or hang; a refused input gives a
non-zero exit or the documented exception, naming the file (and the line or point) and leaving
no file behind; a valid one is segmented. scripts/hostile-inputs prints the same runs as the
table of docs/hostile-inputs.md.

The command line is build/core/adaseg (or ADASEG_CLI), the plugin
build/plugin_meshlab/libfilter_adaseg.so (or ADASEG_MESHLAB_PLUGIN); without them (or without
meshlabserver / xvfb-run) their tests are skipped, each saying why."""

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "hostile"))
import hostile_inputs as hostile  # noqa: E402


def cases(entry):
    return [pytest.param(c, id=c.name) for c in hostile.CASES if entry in c.entry_points]


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    return tmp_path_factory.mktemp("hostile")


@pytest.fixture(scope="module")
def inputs(work):
    return hostile.write_inputs(work / "inputs")


# Without the command line or MeshLab the fixtures give the reason instead of results, and
# each test skips naming its case (pytest -ra lists every one).
@pytest.fixture(scope="module")
def cli_results(work, inputs):
    cli = hostile.find_cli()
    if cli is None:
        return "the C++ command line is not built (scripts/build, or set ADASEG_CLI)"
    return hostile.run_cli(hostile.CASES, work, inputs, cli)


@pytest.fixture(scope="module")
def python_results(work, inputs):
    return hostile.run_python(hostile.CASES, work, inputs)


@pytest.fixture(scope="module")
def meshlab_results(work, inputs):
    plugin, why = hostile.find_meshlab()
    if plugin is None:
        return why
    return hostile.run_meshlab(hostile.CASES, work, inputs, plugin)


def result_of(results, case, entry):
    if isinstance(results, str):
        pytest.skip(f"{entry} case {case.name}: {results}")
    return results[case.name]


def expect_no_crash(r):
    assert r["outcome"] != "timeout", f"no answer in {hostile.TIMEOUT} s"
    assert r["outcome"] != "crashed", f"died from {r.get('signal') or r.get('exit')}:\n{r.get('stderr', '')}"


def expect_message(case, message, names):
    """The refusal names what it should: the file (or output) and the case's details."""
    for part in names + case.message:
        assert part in message, f"{part!r} not in {message!r}"


def expect_segmented(case, r):
    assert r["segments"] >= case.min_segments, r
    if case.nonfinite_rows:
        assert r["nonfinite"] > 0 and r["nonfinite_unassigned"], "every non-finite row must get -1"
        assert r["finite_unassigned"] < r["points"] // 10, r


def named_path(case, r):
    """What a refusal's message must name: the input, or for the output rules the output."""
    return r["output"] if case.by == "output" and "output" in r else r["input"]


@pytest.mark.parametrize("case", cases("cli"))
def test_command_line(case, cli_results):
    r = result_of(cli_results, case, "command line")
    expect_no_crash(r)
    if case.expect == "segments":
        assert r["exit"] == 0, r["stderr"]
        assert r["new_files"] == ["out.ply"], "only the output, no temporary file"
        expect_segmented(case, r)
        return
    assert r["exit"] == 1, r["stderr"]
    assert r["message"].startswith("adaseg: error: "), r["stderr"]
    expect_message(case, r["message"], (named_path(case, r),))
    assert r["changed_files"] == [], "a refused run must leave no file and change none"


@pytest.mark.parametrize("case", cases("python"))
def test_python(case, python_results):
    r = python_results[case.name]
    expect_no_crash(r)
    if r.get("python_cli"):  # the output rules: python -m adaseg segment, as the C++ command
        assert r["exit"] == 1 and r["message"].startswith("adaseg: error: "), r["stderr"]
        expect_message(case, r["message"], (named_path(case, r),))
        assert r["changed_files"] == []
        return
    if case.expect == "segments":
        assert r["outcome"] == "segmented", r
        expect_segmented(case, r)
        return
    assert r["outcome"] == "refused", r
    assert r["type"] == case.python_error, r
    if case.python_error == "InputError":
        assert {"OSError", "ValueError"} <= set(r["classes"])
    # segment() is given an array and cannot know the file; the readers name it.
    expect_message(case, r["message"], (r["input"],) if case.by == "reader" else ())


@pytest.mark.parametrize("case", cases("meshlab"))
def test_meshlab(case, meshlab_results):
    r = result_of(meshlab_results, case, "MeshLab")
    assert r["outcome"] not in ("timeout", "crashed", "unknown"), \
        f"meshlabserver {r['outcome']} after loading the file (our filter's run):\n{r['log']}"
    expected, parts = case.meshlab_expect or (case.expect, case.message)
    if r["outcome"] in ("importer_refused", "importer_crashed"):
        # MeshLab's own importer, before our filter ran: recorded in the table, not ours to
        # fix; but a valid file it should load.
        assert expected != "segments", f"MeshLab did not load a valid file: {r['message']}"
        assert not r["output_exists"]
        return
    if r["outcome"] == "segmented":
        assert r["output_exists"] and r["leftovers"] == [], r
    else:
        assert not r["output_exists"], "meshlabserver saved after the filter failed"
    if case.by == "reader" and not case.meshlab_expect:
        return  # our reader refuses it, MeshLab's loaded something: any answer but a crash
    if expected == "segments":
        assert r["outcome"] == "segmented", r["log"]
    elif expected == "refused":
        assert r["outcome"] == "filter_refused", r["log"]
        for part in parts:
            assert part in r["message"], f"{part!r} not in the filter's message {r['message']!r}"
    else:
        pytest.fail(f"expected MeshLab's importer to refuse it ({case.meshlab_why}); got {r['outcome']}")
