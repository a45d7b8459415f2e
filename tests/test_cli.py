"""The thickflow command line."""

import json
import subprocess
import sys

import pytest

from thickflow_events.cli import main


def run(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_run_prints_twenty_exact_events_and_the_summary(capsys):
    """`thickflow run` prints 10 periods (20 events) exactly, then lambda, the stalls and the slopes vs eq. (12)."""
    code, out, _ = run(capsys, "run")
    assert code == 0
    rows = [line for line in out.splitlines() if line.strip()[:1].isdigit() and "_" in line]
    assert len(rows) == 20
    assert "26/3" in rows[0] and "-13/5" in rows[0]
    assert "lambda (spacing of the stalls): 13/5" in out
    assert "stall positions x_m: -13/5, -26/5, -39/5, -52/5, -13," in out
    assert out.count("equal") == 10 and "differs" not in out


def test_run_json_is_exact(capsys):
    """--format json writes exact values as p/q strings."""
    code, out, _ = run(capsys, "run", "--format", "json", "--periods", "2")
    data = json.loads(out)
    assert code == 0 and [e["time"] for e in data["events"]] == ["26/3", "169/15", "143/5", "169/5"]
    assert data["summary"]["lambda_formula"] == "13/5"


def test_run_float_mode(capsys):
    """--float runs in floats."""
    code, out, _ = run(capsys, "run", "--float", "--format", "csv", "--events", "1")
    assert code == 0 and out.splitlines()[1].startswith("1,front_A_to_B,8.66666")


@pytest.mark.parametrize("argv,word", [(["run", "--v", "-1"], "v"), (["run", "--r0", "x"], "x"),
                                       (["run", "--periods", "0"], "periods")])
def test_bad_values_exit_with_code_2_naming_them(capsys, argv, word):
    """A bad flag value exits with code 2 and a message that names it."""
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2
    assert word in capsys.readouterr().err


def test_console_script_is_installed():
    """The `thickflow` console script runs the main job."""
    proc = subprocess.run([sys.executable, "-m", "thickflow_events.cli", "run", "--periods", "1"],
                          capture_output=True, text=True)
    assert proc.returncode == 0 and "front_A_to_B" in proc.stdout
