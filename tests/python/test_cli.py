"""The Python command line's arguments, usage errors and exit codes (the runs that read and
write files are in test_io.py)."""

import os
import signal
import subprocess
import sys
import sysconfig
import time

import pytest

import adaseg
from adaseg.cli import main


def test_help_and_version(capsys):
    assert main(["--help"]) == 0
    out = capsys.readouterr().out
    assert "segment" in out and "synthetic" in out
    assert main(["segment", "--help"]) == 0
    out = capsys.readouterr().out
    for flag in ("--sigma", "--threads", "--stats", "--quiet", "--normals", "--small-segments"):
        assert flag in out
    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"adaseg {adaseg.__version__}"


@pytest.mark.parametrize("argv, message", [
    ([], "required: COMMAND"),
    (["explode"], "invalid choice: 'explode'"),
    (["segment"], "required: IN"),
    (["segment", "in.ply"], "-o/--output"),
    (["segment", "in.ply", "-o", "out.ply", "--sigma", "x"], "'x' is not a number"),
    (["segment", "in.ply", "-o", "out.ply", "--sigma", "2"], "sigma must be in (0, 1]"),
    (["segment", "in.ply", "-o", "out.ply", "--threads", "0"], "--threads must be a positive whole number"),
    (["segment", "in.ply", "-o", "out.ply", "--threads", "1.5"], "--threads must be a positive whole number"),
    (["segment", "in.ply", "-o", "out.ply", "--normals", "fast"], "invalid choice: 'fast'"),
    (["segment", "in.ply", "-o", "out.ply", "--residual-scale", "0"], "residual_scale must be positive"),
    (["segment", "in.ply", "-o", "out.ply", "--bogus"], "unrecognized arguments: --bogus"),
    (["evaluate", "in.ply"], "--truth"),
    (["synthetic", "out.ply", "--noise", "2"], "--noise is a fraction"),
])
def test_usage_errors_exit_2(argv, message, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and "usage:" in err


def test_errors_exit_1(tmp_path, capsys):
    missing = tmp_path / "missing.ply"
    assert main(["segment", str(missing), "-o", str(tmp_path / "out.ply"), "-q"]) == 1
    assert "No such file or directory" in capsys.readouterr().err
    existing = tmp_path / "out.ply"
    existing.write_text("keep me")
    assert main(["segment", str(missing), "-o", str(existing)]) == 1
    assert "exists (use --force to overwrite)" in capsys.readouterr().err
    assert existing.read_text() == "keep me"
    assert main(["segment", str(existing), "-o", str(existing), "-f"]) == 1
    assert "is the input file" in capsys.readouterr().err
    assert main(["segment", str(missing), "-o", str(tmp_path / "no" / "out.ply")]) == 1
    assert "does not exist" in capsys.readouterr().err


def test_python_dash_m_and_console_script():
    run = subprocess.run([sys.executable, "-m", "adaseg", "--version"], capture_output=True, text=True)
    assert run.returncode == 0 and run.stdout.strip() == f"adaseg {adaseg.__version__}"
    run = subprocess.run([sys.executable, "-m", "adaseg", "segment"], capture_output=True, text=True)
    assert run.returncode == 2 and "usage:" in run.stderr
    script = os.path.join(sysconfig.get_path("scripts"), "adaseg")
    if not os.path.exists(script):
        pytest.skip("the console script is installed only by pip install")
    run = subprocess.run([script, "--version"], capture_output=True, text=True)
    assert run.returncode == 0 and adaseg.__version__ in run.stdout


def test_ctrl_c_leaves_no_output_file(tmp_path):
    """SIGINT mid-run (as Ctrl-C sends it): exit 130, and not one of the outputs, nor a
    temporary, is left beside the input."""
    cloud = tmp_path / "big.ply"
    adaseg.write(cloud, adaseg.primitives_scene(200_000, 0.001, 5)[0])
    process = subprocess.Popen(
        [sys.executable, "-m", "adaseg", "segment", str(cloud), "-o", str(tmp_path / "out.ply"),
         "--stats", str(tmp_path / "stats.json"), "--decision-graph", str(tmp_path / "graph.svg")],
        stderr=subprocess.PIPE, text=True)
    # Wait for the first stage line, so that the signal lands in the core, not in start-up.
    first = process.stderr.readline()
    assert first.startswith("adaseg"), first
    time.sleep(0.5)
    process.send_signal(signal.SIGINT)
    rest = process.communicate(timeout=60)[1]
    assert process.returncode == 130, first + rest
    assert "interrupted; nothing was written" in rest
    assert sorted(p.name for p in tmp_path.iterdir()) == ["big.ply"]
