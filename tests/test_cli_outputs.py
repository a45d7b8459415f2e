"""The command line's outputs: complete exports, summaries that say what they measured, clean errors,
interrupts, the usual conventions, progress, figures of any scenario, and DataFrames."""

import csv
import fcntl
import json
import os
import pty
import re
import select
import signal
import stat
import struct
import subprocess
import sys
import termios
import time
from fractions import Fraction

import numpy as np
import pytest

import thickflow_events as tfe
from thickflow_events.analytic import PouringSolution
from thickflow_events.cli import _parser, main

PAPER = PouringSolution(Fraction(3, 10), 1, Fraction(1, 2), 1)


def run(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def fails(capsys, *argv):
    """Run a command line that must fail; return (exit code, stderr)."""
    with pytest.raises(SystemExit) as info:
        main(list(argv))
    return info.value.code, capsys.readouterr().err


def cli(*argv, **kw):
    return subprocess.run([sys.executable, "-m", "thickflow_events", *argv], capture_output=True, text=True, **kw)


# --- complete exports ---------------------------------------------------------------------------------

@pytest.mark.parametrize("to_file", [True, False])
def test_csv_holds_every_event(capsys, tmp_path, to_file):
    """--format csv writes all 1000 events, n = 1..1000 in order, to a file or to standard output."""
    path = tmp_path / "events.csv"
    argv = ["run", "--float", "--events", "1000", "--format", "csv"] + (["-o", str(path)] if to_file else [])
    code, out, _ = run(capsys, *argv)
    text = path.read_text() if to_file else out
    rows = list(csv.DictReader(text.splitlines()))
    assert code == 0 and [int(r["n"]) for r in rows] == list(range(1, 1001))
    assert float(rows[998]["x"]) == pytest.approx(float(PAPER.stall_position(500)), rel=1e-12)
    assert rows[1]["x"] == "0.0" and rows[0]["kind"] == "front_A_to_B"


def test_json_holds_every_event_and_the_summary(capsys, tmp_path):
    """--format json holds all events (exact values as p/q) and the summary."""
    path = tmp_path / "events.json"
    code, _, _ = run(capsys, "run", "--events", "300", "--format", "json", "-o", str(path))
    data = json.loads(path.read_text())
    assert code == 0 and [e["n"] for e in data["events"]] == list(range(1, 301))
    assert [Fraction(e["time"]) for e in data["events"][-2:]] == [PAPER.event_time(299), PAPER.event_time(300)]
    assert data["summary"]["events"] == 300 and data["summary"]["paper"]["stall_positions"]["equal"] == 150


@pytest.mark.parametrize("fmt", ["csv", "json"])
@pytest.mark.parametrize("argv", [
    ["--events", "2000"],
    ["--events", "400", "--pile=-3:0,0:1.2", "--inflow", "0:1,7.5:0,9:0.5", "--far", "wall:-4"],
])
def test_orjson_export_equals_the_repr_export(capsys, tmp_path, monkeypatch, fmt, argv):
    """With orjson (the extra 'fast') a float run's csv and json rows read back to exactly the
    floats, Nones and kinds that the repr writer gives: same rows, same values, bit for bit."""
    orjson = pytest.importorskip("orjson")
    import thickflow_events.cli as cli_module

    def export(module):
        monkeypatch.setattr(cli_module, "_orjson", module)
        path = tmp_path / f"events-{module is None}.{fmt}"
        code, _, _ = run(capsys, "run", "--float", "--format", fmt, "-o", str(path), *argv)
        assert code == 0
        if fmt == "json":
            return [tuple(e.values()) for e in json.loads(path.read_text())["events"]]
        return [tuple(None if v == "" else v if k == "kind" else float(v) for k, v in r.items())
                for r in csv.DictReader(path.read_text().splitlines())]

    fast, slow = export(orjson), export(None)
    assert len(fast) == len(slow) > 100 and fast == slow
    if len(argv) > 2:                                 # empty cells: no slope emitted, nothing rolling
        assert any(None in r for r in slow)
    reprs = [repr(r[2]) for r in slow]                   # the negative control: a perturbed float differs
    assert [repr(r[2] + r[2] * 2.0 ** -52) for r in fast] != reprs


def test_table_says_how_many_rows_it_leaves_out(capsys):
    """The human table shows the two ends and the number of events between them."""
    code, out, _ = run(capsys, "run", "--float", "--events", "1000")
    rows = [line.split()[0] for line in out.splitlines() if re.match(r"\s*\d+\s+[A-Za-z_]+\s", line)]
    assert code == 0 and rows == [str(n) for n in [*range(1, 21), *range(981, 1001)]]
    assert "... 960 events left out of this table" in out


# --- the README's command lines, as written -----------------------------------------------------------

def _readme_commands():
    with open(os.path.join(os.path.dirname(__file__), "..", "README.md"), encoding="utf-8") as fh:
        readme = fh.read()
    section = readme[readme.index("## Command line"):]
    section = section[:section.index("\n## ", 3)]
    lines = []
    for block in re.findall(r"```\n(.*?)```", section, flags=re.S):
        for line in block.splitlines():
            line = line.split("  #")[0].strip()
            if line.startswith("thickflow "):
                lines.append(line)
    return lines


def test_readme_command_lines_run_as_written(tmp_path):
    """Every `thickflow` line of the README's command-line section runs as written, in order, and
    exits 0; the resume after the 10^6-period float run goes on from event 2000001."""
    import shlex
    commands = _readme_commands()
    assert any("--resume run.json --events 1000" in c for c in commands) and len(commands) >= 10
    env = {**os.environ, "MPLBACKEND": "Agg"}
    for line in commands:
        argv = shlex.split(line)
        proc = subprocess.run([sys.executable, "-m", "thickflow_events", *argv[1:]], capture_output=True,
                              text=True, cwd=tmp_path, env=env)
        assert proc.returncode == 0, (line, proc.stderr)
        assert proc.stderr == "", (line, proc.stderr)
        if "--resume" in argv:
            assert "events 2000001 to 2001000 (1000 in this run)" in proc.stdout
            assert "DISAGREE" not in proc.stdout and proc.stdout.count(": agree") == 4
    assert (tmp_path / "events.csv").read_text().count("\n") == 1001
    assert (tmp_path / "fig2.png").stat().st_size > 10_000
    assert (tmp_path / "sweep.csv").read_text().count("\n") == 7


# --- summaries that say what they measured -------------------------------------------------------------

def test_summary_labels_every_row_with_its_own_m(capsys):
    """With --periods 50 the rows shown are m = 1..3 and 48..50, each with its own x_m and eq. (12)."""
    code, out, _ = run(capsys, "run", "--periods", "50")
    assert code == 0 and out.count(": 50 of 50 equal; the first and the last 3:") == 3
    for m in (1, 2, 3, 48, 49, 50):
        assert f"m = {m}: {PAPER.stall_position(m)}   formula: {PAPER.stall_position(m)}   equal" in out
        assert f"m = {m}: {PAPER.slope(m + 1)}   formula: {PAPER.slope(m + 1)}   equal" in out
    assert "m = 32:" not in out and "... 44 more ..." in out


def test_after_resume_lambda_is_measured_between_stalls_of_the_run(capsys, tmp_path):
    """A resumed run measures lambda between its own consecutive stalls, never from x = 0."""
    ck = tmp_path / "ck.json"
    run(capsys, "run", "--events", "2000", "--checkpoint", str(ck), "--format", "csv")
    code, out, _ = run(capsys, "run", "--resume", str(ck), "--events", "20", "--format", "json")
    paper = json.loads(out)["summary"]["paper"]
    widths = paper["layer_width"]
    assert code == 0 and widths["count"] == widths["equal"] == 9          # m = 1002..1010
    assert [r["m"] for r in widths["rows"]] == [1002, 1003, 1004, 1008, 1009, 1010]
    assert {r["measured"] for r in widths["rows"]} == {"13/5"}
    assert paper["stall_positions"]["rows"][0] == {"m": 1001, "measured": str(PAPER.stall_position(1001)),
                                                   "formula": str(PAPER.stall_position(1001))}


def test_on_a_pile_the_summary_makes_no_claim_of_the_paper(capsys):
    """On a pile the summary shows no layer width or stalls (which would be meaningless there), says
    why, and checks the mass balance exactly."""
    code, out, _ = run(capsys, "run", "--pile=-4:0,0:2", "--inflow", "0:1,20:1,20:0,40:0,40:2", "--events", "40")
    summary = out[out.index("\nsummary"):]
    assert code == 0 and "layer width x_" not in summary and "the stall position x_m" not in summary
    assert "this run has a pile and an inflow schedule" in summary
    assert re.search(r"mass balance, mass \+ outflow (\S+) against initial mass \+ inflow \1: equal", summary)
    assert "events 1 to 40 (40 in this run): zone_frozen 1, pouring_stopped 1, pouring_started 1" in summary


# --- float verdicts -------------------------------------------------------------------------------

def test_float_summary_gives_the_worst_relative_difference_and_a_verdict(capsys):
    """A float run states the worst relative difference against each closed form and a verdict
    against the stated tolerance, never a count of exact equalities."""
    code, out, _ = run(capsys, "run", "--float", "--events", "2000")
    summary = out[out.index("\nsummary"):]
    found = re.findall(r"worst relative difference (\S+) at m = (\d+) over 1000 stalls, tolerance 1e-09: agree", summary)
    assert code == 0 and len(found) == 3 and all(float(d) < 1e-12 for d, _ in found)
    assert " equal" not in summary.replace("mass balance", "")
    assert re.search(r"mass balance, .*relative difference \S+, tolerance 1e-09: agree", summary)


def test_a_tolerance_below_the_rounding_disagrees(capsys):
    """--rtol 0 is a stricter tolerance than float rounding allows: the verdict says DISAGREE."""
    code, out, _ = run(capsys, "run", "--float", "--events", "2000", "--rtol", "0")
    assert code == 0 and "tolerance 0: DISAGREE" in out


# --- Ctrl-C ---------------------------------------------------------------------------------------------

def test_ctrl_c_writes_a_last_checkpoint_and_exits_130(tmp_path):
    """SIGINT mid-run: one line on stderr, exit 130, a checkpoint holding exactly the events written so
    far, from which the run goes on."""
    ck, out = tmp_path / "ck.json", tmp_path / "events.csv"
    proc = subprocess.Popen([sys.executable, "-m", "thickflow_events", "run", "--float", "--events", "100000000",
                             "--checkpoint", str(ck), "--every", "10000000", "--format", "csv", "-o", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while (not out.exists() or out.stat().st_size < 200_000) and time.monotonic() < deadline:
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130
    assert len(stderr.splitlines()) == 1 and "Traceback" not in stderr
    assert stderr.startswith("thickflow run: interrupted after event ") and f"--resume {ck}" in stderr
    rows = out.read_text().splitlines()
    sim = tfe.Simulation.from_json(ck.read_text())
    assert int(rows[-1].split(",")[0]) == sim.event_count == len(rows) - 1 > 1000
    nxt = sim.step()
    assert nxt.index == sim.event_count and nxt.kind.value in ("uphill_at_wall", "downhill_at_front")


@pytest.mark.parametrize("fmt", ["csv", "json", "table"])
def test_a_refusal_mid_run_keeps_the_events_so_far(capsys, tmp_path, fmt):
    """A run the engine refuses after 2 events (a second ramp up from 0 would need a second square
    root in exact mode) exits 3 with one line; the output holds those 2 events (json stays valid
    and says why it stopped)."""
    path = tmp_path / f"out.{fmt}"
    code, err = fails(capsys, "run", "--inflow", "0:0,1:1,2:1,3:0,4:1", "--events", "50",
                      "--format", fmt, "-o", str(path))
    assert code == 3 and len(err.splitlines()) == 1 and err.startswith("thickflow run: unsupported: birth")
    assert "float mode" in err
    text = path.read_text()
    if fmt == "csv":
        assert [row.split(",")[0] for row in text.splitlines()] == ["n", "1", "2"]
    elif fmt == "json":
        data = json.loads(text)
        assert [e["n"] for e in data["events"]] == [1, 2] and data["summary"]["stopped"].startswith("unsupported")
    else:
        assert "stopped after 2 events: unsupported: birth" in text and "inflow_change" in text


# --- file errors ------------------------------------------------------------------------------------

@pytest.mark.parametrize("argv,path", [
    (["run", "--resume", "{d}/missing.json"], "missing.json"),
    (["run", "--format", "csv", "-o", "{d}/no/such/folder/events.csv"], "no/such/folder"),
    (["run", "--checkpoint", "{d}/no/run.json"], "no"),
    (["figure", "2", "-o", "{d}/no/fig.png"], "no"),
    (["sweep", "-o", "{d}/no/sweep.csv"], "no"),
    (["run", "-o", "{d}"], "is a folder"),
])
def test_file_errors_are_one_line_naming_the_path(capsys, tmp_path, argv, path):
    """A missing input or an output into a missing folder exits 2 with one line naming the path."""
    code, err = fails(capsys, *[a.format(d=tmp_path) for a in argv])
    assert code == 2 and len(err.splitlines()) == 1 and path in err and "Traceback" not in err
    assert err.startswith(f"thickflow {argv[0]}: error: argument ")


def test_output_paths_are_checked_before_the_run(capsys, tmp_path):
    """A bad -o is refused before any event: the checkpoint of a run that would have started is not written."""
    ck = tmp_path / "run.json"
    code, err = fails(capsys, "run", "--events", "50", "--checkpoint", str(ck), "-o", str(tmp_path / "no" / "x"))
    assert code == 2 and not ck.exists() and "-o/--output" in err


# --- consistency ----------------------------------------------------------------------------------

def test_a_decimal_point_makes_a_float_run_everywhere(capsys):
    """`run --v 0.3` is a float run (as in sweep and figure), with the other defaults in floats too."""
    code, out, _ = run(capsys, "run", "--v", "0.3", "--events", "2", "--format", "csv")
    assert code == 0 and out.splitlines()[1] == "1,front_A_to_B,8.666666666666668,-2.6,0.4423076923076923,-0.13043478260869565"


@pytest.mark.parametrize("argv,words", [
    (["run", "--until", "2.5", "--exact"], ["--until", "2.5", "write 5/2"]),
    (["run", "--v", "0.3", "--exact"], ["--v", "0.3", "write 3/10"]),
    (["run", "--v", "-3/10"], ["--v", "-3/10", "positive"]),
    (["run", "--pile", "-4:0,0:20"], ["segment", "--pile" if False else "theta_f"]),
    (["run", "--every", "10"], ["--every", "--checkpoint"]),
    (["sweep", "--v", "-1/10,3/10"], ["--v", "-1/10", "positive"]),
    (["figure", "3", "-o", "f.png", "--theta", "-1/2"], ["--theta", "-1/2"]),
])
def test_messages_speak_cli(capsys, tmp_path, monkeypatch, argv, words):
    """Errors exit 2 in one line, name the flag and the value in command-line words (3/10, not
    Fraction(3, 10)), and say what to write instead; negative values parse."""
    monkeypatch.chdir(tmp_path)
    code, err = fails(capsys, *argv)
    assert code == 2 and len(err.splitlines()) == 1
    assert "Fraction" not in err and "Traceback" not in err
    for word in words:
        assert word in err


def test_resume_with_a_float_time_in_an_exact_run_names_the_fix(capsys, tmp_path):
    """--until 2.5 after an exact checkpoint names the flag, the file's exactness and 5/2."""
    ck = tmp_path / "ck.json"
    run(capsys, "run", "--events", "2", "--checkpoint", str(ck), "--format", "csv")
    code, err = fails(capsys, "run", "--resume", str(ck), "--until", "2000.5")
    assert code == 2 and "argument --until: 2000.5" in err and "write 4001/2" in err and "Fraction" not in err


def test_negative_values_parse_after_a_space(capsys):
    """`--pile -4:0,0:2` and `--far wall:-2` work as well as the = form."""
    code, spaced, _ = run(capsys, "run", "--pile", "-4:0,0:2", "--events", "5", "--format", "csv")
    code2, joined, _ = run(capsys, "run", "--pile=-4:0,0:2", "--events", "5", "--format", "csv")
    assert code == code2 == 0 and spaced == joined and spaced.count("\n") == 6


def test_unknown_flag_shows_the_run_usage(capsys):
    """`run --bogus` shows the usage of `thickflow run`, not of `thickflow`."""
    code, err = fails(capsys, "run", "--bogus")
    assert code == 2 and err.startswith("usage: thickflow run ") and "unrecognized arguments: --bogus" in err


@pytest.mark.parametrize("value", [float("nan"), float("inf")])
def test_the_api_never_suggests_fraction_of_nan(value):
    """A NaN or infinite time in an exact run is refused without suggesting Fraction('nan')."""
    sim = tfe.Simulation(tfe.ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), r0=1)
    with pytest.raises(TypeError) as info:
        sim.run_until(value)
    assert "Fraction('" not in str(info.value) and "finite" in str(info.value)


# --- conventions ------------------------------------------------------------------------------------

def test_version_and_python_dash_m():
    """`thickflow --version` and `python -m thickflow_events` work."""
    proc = cli("--version")
    assert proc.returncode == 0 and proc.stdout == f"thickflow {tfe.__version__}\n"
    proc = cli("run", "--periods", "1", "--format", "csv")
    assert proc.returncode == 0 and proc.stdout.splitlines()[1] == "1,front_A_to_B,26/3,-13/5,23/52,-3/23"


def test_the_package_is_typed():
    """The package ships a py.typed marker."""
    import importlib.resources
    assert importlib.resources.files("thickflow_events").joinpath("py.typed").is_file()


def test_mypy_passes_on_the_typed_modules():
    """mypy (configured in pyproject.toml) finds no error in the files it checks: the command line
    and the modules of the public API (``tests/test_typing.py`` checks that the list holds them)."""
    pytest.importorskip("mypy")
    root = os.path.join(os.path.dirname(__file__), "..")
    with open(os.path.join(root, "pyproject.toml"), encoding="utf-8") as fh:
        block = fh.read().split("[tool.mypy]", 1)[1]
    files = block.split("files = [", 1)[1].split("]", 1)[0].count(".py")
    proc = subprocess.run([sys.executable, "-m", "mypy"], capture_output=True, text=True, cwd=root)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert f"Success: no issues found in {files} source files" in proc.stdout


def test_repr_shows_time_zones_front_and_events():
    """repr(sim) shows the time, the zones, the front with its regime and the events so far."""
    sim = tfe.Simulation(tfe.ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), r0=1)
    sim.run_events(3)
    assert repr(sim) == f"<Simulation t=143/5 zones=1 front={sim.front} (B) events=3 exact>"


def test_every_flag_has_help():
    """Every flag and argument of every command has a help text."""
    parser, subs = _parser()
    missing = [f"{name} {a.dest}" for name, sp in [("thickflow", parser), *subs.items()]
               for a in sp._actions if not a.help and a.dest != "command"]
    assert missing == []


@pytest.mark.parametrize("mask,mode", [(0o022, 0o644), (0o077, 0o600), (0o002, 0o664)])
def test_checkpoints_follow_the_umask(tmp_path, mask, mode):
    """A checkpoint gets the permissions of any new file: 0666 less the umask."""
    ck = tmp_path / "ck.json"
    old = os.umask(mask)
    try:
        assert main(["run", "--events", "3", "--checkpoint", str(ck), "-o", str(tmp_path / "t.txt")]) == 0
    finally:
        os.umask(old)
    assert stat.S_IMODE(ck.stat().st_mode) == mode


# --- speed ---------------------------------------------------------------------------------------------

def test_help_starts_without_numpy():
    """`thickflow --help` imports neither numpy nor the engine."""
    code = ("import sys, contextlib, io\n"
            "from thickflow_events.cli import main\n"
            "with contextlib.redirect_stdout(io.StringIO()):\n"
            "    try: main(['--help'])\n"
            "    except SystemExit: pass\n"
            "print(sorted(m for m in sys.modules if m == 'numpy' or m == 'thickflow_events.engine'))")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.returncode == 0 and proc.stdout.strip() == "[]"


# --- progress ---------------------------------------------------------------------------------------

def _stderr_on_a_terminal(argv, seconds=120):
    """Run the command line with stderr on a pseudo-terminal; return (exit code, what the terminal got)."""
    master, slave = pty.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 100, 0, 0))     # 24 rows, 100 columns
    proc = subprocess.Popen([sys.executable, "-m", "thickflow_events", *argv], stdout=subprocess.DEVNULL,
                            stderr=slave, stdin=subprocess.DEVNULL)
    os.close(slave)
    chunks, deadline = [], time.monotonic() + seconds
    while time.monotonic() < deadline:
        ready, _, _ = select.select([master], [], [], 0.2)
        if ready:
            try:
                data = os.read(master, 65536)
            except OSError:
                break
            if not data:
                break
            chunks.append(data)
        elif proc.poll() is not None:
            break
    os.close(master)
    return proc.wait(timeout=seconds), b"".join(chunks).decode(errors="replace")


@pytest.mark.parametrize("span", [["--events", "400000"], ["--until", "2e11"]])
def test_a_long_run_shows_a_bar_with_rate_and_eta_on_a_terminal(span):
    """On a terminal a long run, by events or to a time, shows a bar with the rate and the ETA."""
    code, screen = _stderr_on_a_terminal(["run", "--float", *span, "--format", "csv", "-o", os.devnull])
    assert code == 0
    unit = "event/s" if span[0] == "--events" else "t/s"
    assert re.search(r"\d+%\|", screen) and unit in screen, screen[-500:]
    assert re.search(r"\[\d\d:\d\d<\d\d:\d\d", screen), screen[-500:]      # elapsed < remaining


# --- figures -----------------------------------------------------------------------------------------

def test_figure_of_a_scenario_as_pdf(capsys, tmp_path):
    """`figure scenario` draws a pile with a schedule and an open edge in floats, up to --until, as PDF."""
    out = tmp_path / "scenario.pdf"
    code, text, _ = run(capsys, "figure", "scenario", "--pile=-4:0,0:2", "--inflow", "0:1,20:1,20:0,40:0,40:2",
                        "--far=edge:-10", "--float", "--until", "80", "-o", str(out))
    data = out.read_bytes()
    assert code == 0 and data[:5] == b"%PDF-" and len(data) > 10_000 and str(out) in text


def test_paper_figures_write_pdf(capsys, tmp_path):
    """The paper's figures write PDF by the suffix."""
    out = tmp_path / "fig2.pdf"
    code, _, _ = run(capsys, "figure", "2", "-o", str(out), "--periods", "2")
    assert code == 0 and out.read_bytes()[:5] == b"%PDF-"


def test_scenario_flags_belong_to_figure_scenario(capsys, tmp_path):
    """`figure 2 --pile ...` is refused, naming figure scenario."""
    code, err = fails(capsys, "figure", "2", "--pile=-4:0,0:2", "-o", str(tmp_path / "f.png"))
    assert code == 2 and "figure scenario" in err and not (tmp_path / "f.png").exists()


# --- DataFrames ---------------------------------------------------------------------------------------

def test_record_index_is_an_integer_in_float_runs():
    """record's index column is int64 in a float run (it was float64)."""
    out = tfe.record(tfe.Simulation(tfe.ThickFlow(0.3, 1.0, 0.5), r0=1.0), events=10, every=5)
    assert out["index"].dtype == np.int64 and out["index"].tolist() == [5, 10]


def test_record_and_exports_become_dataframes(capsys, tmp_path):
    """to_frame and read_events give float64 columns, or exact Fractions on request; n and index are int64."""
    pd = pytest.importorskip("pandas")
    from thickflow_events.observe import read_events, to_frame
    sim = tfe.Simulation(tfe.ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), r0=1)
    df = to_frame(tfe.record(sim, events=6, every=2))
    assert df["index"].dtype == np.int64 and df["time"].dtype == np.float64
    exact = to_frame(tfe.record(tfe.Simulation(sim.model, r0=1), events=6, every=2), fractions="object")
    assert list(exact["time"]) == [PAPER.event_time(n) for n in (2, 4, 6)]
    for fmt in ("csv", "json"):
        path = tmp_path / f"e.{fmt}"
        run(capsys, "run", "--events", "6", "--format", fmt, "-o", str(path))
        floats, fractions = read_events(str(path)), read_events(str(path), fractions="object")
        assert isinstance(floats, pd.DataFrame) and floats["n"].dtype == np.int64
        assert floats["time"].dtype == np.float64 and floats["x"].iloc[0] == -2.6
        assert list(fractions["time"]) == [PAPER.event_time(n) for n in range(1, 7)]
        assert fractions["x"].iloc[0] == Fraction(-13, 5) and list(fractions["kind"])[:2] == ["front_A_to_B",
                                                                                              "uphill_at_wall"]


@pytest.mark.parametrize("skip", [0, 7])
def test_the_batched_float_checks_of_the_paper_report_what_checking_each_event_reports(skip):
    """The summary's float checks, fed a batch at a time on arrays, give the same worst difference,
    the same place and the same rows as checking each stall on its own, also after a resume (the
    first stall's predecessor unknown); and a stall moved by 1e-6 is the worst, where it was moved."""
    from thickflow_events.cli import _STALLS, _Paper
    sim = tfe.Simulation(tfe.ThickFlow(0.3, 1.0, 0.5), r0=1.0)
    for _ in range(skip):
        sim.step()
    one, batched = _Paper(sim, 1e-9), _Paper(sim, 1e-9)
    events = [sim.step() for _ in range(2500)]
    at = next(i for i in range(1200, 1210) if events[i].kind in _STALLS and events[i].index % 2)
    moved = events[at]
    events[at] = type(moved)(index=moved.index, time=moved.time, x=moved.x * (1 + 1e-6), kind=moved.kind,
                               emitted=moved.emitted, front_speed=moved.front_speed)
    for ev in events:
        if ev.kind in _STALLS:
            one.add(ev)
    for start in range(0, len(events), 333):
        batched.add_batch(events[start:start + 333])
    for a, b in zip(one.checks(), batched.checks()):
        assert a.report() == b.report()
    assert batched.positions.worst_m == (moved.index + 1) // 2
    assert batched.positions.worst == pytest.approx(1e-6, rel=1e-6)
    assert not batched.positions.agrees and batched.slopes.agrees
    assert batched.out_of_step == one.out_of_step
