"""The thickflow command line."""

import json
import os
import shutil
import subprocess
import sys
from fractions import Fraction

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
    assert "events 1 to 20 (20 in this run): uphill_at_wall 10, downhill_at_front 9, front_A_to_B 1" in out
    assert "the layer width x_{m-1} - x_m, the spacing of consecutive stalls, against lambda" in out
    assert ": 10 of 10 equal; the first and the last 3:" in out
    assert "m = 1: -13/5   formula: -13/5   equal" in out and "m = 10: -26   formula: -26   equal" in out
    assert "against eq. (12) for m + 1: 10 of 10 equal" in out and "differs" not in out
    # v r0 t_20 = 3/10 * 55 * 169/15 (eq. 7: t_2m = m (m + 1) / 2 * tau)
    assert "mass balance, mass + outflow 1859/10 against initial mass + inflow 1859/10: equal" in out


def test_run_json_is_exact(capsys):
    """--format json writes exact values as p/q strings."""
    code, out, _ = run(capsys, "run", "--format", "json", "--periods", "2")
    data = json.loads(out)
    assert code == 0 and [e["time"] for e in data["events"]] == ["26/3", "169/15", "143/5", "169/5"]
    assert data["summary"]["lambda_formula"] == "13/5"
    widths = data["summary"]["paper"]["layer_width"]
    assert widths["count"] == widths["equal"] == 2 and widths["rows"][1] == {"m": 2, "measured": "13/5",
                                                                              "formula": "13/5"}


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


def test_console_script_is_installed(capsys):
    """The installed `thickflow` console script (next to this Python) runs the main job and prints
    what `main` prints."""
    here = os.path.dirname(sys.executable)
    script = shutil.which("thickflow", path=here + os.pathsep + os.environ.get("PATH", ""))
    assert script is not None, "the thickflow console script is not installed"
    proc = subprocess.run([script, "run", "--periods", "1"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    code, out, _ = run(capsys, "run", "--periods", "1")
    assert code == 0 and proc.stdout == out and "front_A_to_B" in out


# --- thickflow figure -------------------------------------------------------------------------------

@pytest.mark.parametrize("which", ["1", "2", "3", "layers"])
def test_figure_writes_a_png(capsys, tmp_path, which):
    """`thickflow figure {1,2,3,layers} -o FILE.png` writes a real PNG of some size."""
    out = tmp_path / f"fig{which}.png"
    code, text, _ = run(capsys, "figure", which, "-o", str(out), "--periods" if which != "1" else "--period", "2")
    assert code == 0 and str(out) in text
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000


def test_figure_writes_svg_by_suffix(capsys, tmp_path):
    """An .svg suffix writes SVG, with the parameters given as flags (floats allowed)."""
    out = tmp_path / "fig2.svg"
    code, _, _ = run(capsys, "figure", "2", "-o", str(out), "--v", "0.3", "--vu", "1.0", "--theta", "0.5",
                     "--r0", "2.0", "--periods", "3")
    assert code == 0 and "<svg" in out.read_text()


@pytest.mark.parametrize("argv,word", [
    (["figure", "2", "-o", "fig.jpg"], "-o"),
    (["figure", "2"], "-o"),
    (["figure", "4", "-o", "fig.png"], "which"),
    (["figure", "2", "-o", "fig.png", "--v", "-1"], "v"),
    (["figure", "2", "-o", "fig.png", "--periods", "0"], "--periods"),
    (["figure", "1", "-o", "fig.png", "--periods", "3"], "--periods"),
    (["figure", "3", "-o", "fig.png", "--theta", "abc"], "--theta"),
])
def test_figure_bad_values_exit_2_naming_them(capsys, tmp_path, monkeypatch, argv, word):
    """A bad suffix, figure, value or flag exits with code 2 and a message naming it; nothing is written."""
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2
    assert word in capsys.readouterr().err
    assert not list(tmp_path.iterdir())


def test_figure_without_matplotlib_says_how_to_install_it(capsys, tmp_path, monkeypatch):
    """Without matplotlib, `thickflow figure` exits 2 with `pip install 'thickflow_events[plot]'`."""
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    monkeypatch.setitem(sys.modules, "matplotlib.figure", None)
    with pytest.raises(SystemExit) as info:
        main(["figure", "2", "-o", str(tmp_path / "fig.png")])
    assert info.value.code == 2
    assert "pip install 'thickflow_events[plot]'" in capsys.readouterr().err
    assert not (tmp_path / "fig.png").exists()


# --- thickflow sweep --------------------------------------------------------------------------------

SWEEP = ["sweep", "--v", "1/10,3/10,1/2", "--vu", "1", "--theta", "1/2", "--r0", "1,2", "--stall", "100"]


def test_sweep_writes_exact_csv(capsys, tmp_path):
    """`thickflow sweep` writes one CSV row per grid point, the engine's measures as exact p/q strings."""
    import csv

    from thickflow_events.analytic import PouringSolution
    out = tmp_path / "out.csv"
    code, _, _ = run(capsys, *SWEEP, "-o", str(out))
    assert code == 0
    rows = list(csv.DictReader(out.read_text().splitlines()))
    assert [(r["v"], r["r0"]) for r in rows] == [("1/10", "1"), ("1/10", "2"), ("3/10", "1"), ("3/10", "2"),
                                                 ("1/2", "1"), ("1/2", "2")]
    for r in rows:
        sol = PouringSolution(Fraction(r["v"]), Fraction(r["v_u"]), Fraction(r["theta_f"]), Fraction(r["r0"]))
        assert Fraction(r["layer_width"]) == sol.layer_width
        assert Fraction(r["front"]) == sol.stall_position(100)
        assert Fraction(r["wall_slope"]) == sol.slope(100)
        assert r["stall"] == "100" and "." not in r["wall_slope"]
    assert rows[2]["layer_width"] == "13/5" and rows[2]["front"] == "-260"


def test_sweep_with_workers_gives_the_same_csv(capsys):
    """--workers N runs the points in a process pool and prints the same CSV as a serial run."""
    code, serial, _ = run(capsys, *SWEEP)
    code2, parallel, _ = run(capsys, *SWEEP, "--workers", "2")
    assert code == code2 == 0 and serial == parallel and serial.count("\n") == 7


def test_sweep_observables_and_float_mode(capsys):
    """--observables picks the columns; a float value makes a float sweep."""
    code, out, _ = run(capsys, "sweep", "--v", "0.3", "--stall", "2,3", "--observables", "mass,events")
    lines = out.splitlines()
    assert code == 0 and lines[0] == "v,v_u,theta_f,r0,stall,mass,events"
    assert lines[1].startswith("0.3,1.0,0.5,1.0,2,") and lines[1].endswith(",3")


@pytest.mark.parametrize("argv,word", [
    (["sweep", "--v", "1/10,x"], "--v"),
    (["sweep", "--r0", "1,,2"], "--r0"),
    (["sweep", "--stall", "0"], "--stall"),
    (["sweep", "--workers", "0"], "--workers"),
    (["sweep", "--observables", "lambda"], "--observables"),
    (["sweep", "--theta=-1/2"], "theta_f"),
    (["sweep", "--bogus", "1"], "--bogus"),
])
def test_sweep_bad_values_exit_2_naming_them(capsys, argv, word):
    """A bad flag or value exits with code 2 and a message naming it."""
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2
    assert word in capsys.readouterr().err


def test_run_with_a_schedule_and_a_pile(capsys):
    """--inflow and --pile run those scenarios; the summary says the closed forms do not apply."""
    code, out, _ = run(capsys, "run", "--inflow", "0:1,20:1,20:0", "--pile=-4:0,0:1", "--events", "6")
    assert code == 0 and "pouring_stopped" in out and "paper's problem" in out


def test_bad_pile_exits_2_naming_the_segment(capsys):
    """A pile steeper than theta_f exits with code 2 and names the segment."""
    with pytest.raises(SystemExit) as info:
        main(["run", "--pile=-1:0,0:1"])
    assert info.value.code == 2 and "segment 0" in capsys.readouterr().err


def test_checkpoint_and_resume_lose_nothing(tmp_path, capsys):
    """A run checkpointed every N events resumes from the file into exactly the same events."""
    ck = tmp_path / "run.json"
    code, full, _ = run(capsys, "run", "--events", "30", "--format", "csv")
    code, first, _ = run(capsys, "run", "--events", "12", "--checkpoint", str(ck), "--every", "5", "--format", "csv")
    assert code == 0 and ck.exists()
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]      # written atomically
    code, rest, _ = run(capsys, "run", "--resume", str(ck), "--events", "18", "--format", "csv")
    assert code == 0
    assert full.splitlines()[1:] == first.splitlines()[1:] + rest.splitlines()[1:]


def test_resume_refuses_model_flags(tmp_path, capsys):
    """--resume with --v (or any scenario flag) exits 2: the checkpoint holds the model."""
    ck = tmp_path / "run.json"
    run(capsys, "run", "--events", "2", "--checkpoint", str(ck))
    with pytest.raises(SystemExit) as info:
        main(["run", "--resume", str(ck), "--v", "1/2"])
    assert info.value.code == 2 and "--v" in capsys.readouterr().err


def test_long_run_table_shows_both_ends_and_stays_quiet_off_a_terminal(capsys):
    """A long run prints its first and last events, says how many it left out, and, with stderr not a
    terminal, no progress bar."""
    code, out, err = run(capsys, "run", "--float", "--events", "5000")
    assert code == 0 and "... 4960 events left out of this table (--format csv or json writes them all) ..." in out
    assert "events 1 to 5000 (5000 in this run)" in out
    assert err == ""


def test_run_on_a_table_with_an_open_edge(capsys):
    """--far=edge:-10 runs to the steady state and reports the outflow."""
    code, out, _ = run(capsys, "run", "--far=edge:-10", "--events", "11")
    assert code == 0 and "steady_state" in out and "spilled over the edge: 168/25" in out


def test_bad_far_flag_exits_2(capsys):
    """A far boundary that is neither edge:... nor wall:... exits with code 2 naming it."""
    with pytest.raises(SystemExit) as info:
        main(["run", "--far=door:-3"])
    assert info.value.code == 2 and "far" in capsys.readouterr().err
