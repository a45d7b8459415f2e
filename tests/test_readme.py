"""The README's code blocks run as written, and what their comments say they give, they give.

Its command lines are run by ``test_cli_outputs.test_readme_command_lines_run_as_written``; the two
quickstart commands are the first steps of ``.ci/run``, in a fresh virtual environment."""

import contextlib
import io
import os
import re
from fractions import Fraction

import pytest

ROOT = os.path.join(os.path.dirname(__file__), "..")
with open(os.path.join(ROOT, "README.md"), encoding="utf-8") as _fh:
    README = _fh.read()
BLOCKS = re.findall(r"```python\n(.*?)```", README, flags=re.S)


def _claims(block):
    """``expr   # value`` lines whose comment is a Python value: (line number, expr, value text)."""
    out = []
    for i, line in enumerate(block.splitlines()):
        code, sep, comment = line.partition("  #")
        comment = comment.strip()
        if not sep or not code.strip() or "=" in code.replace("==", "") or code.startswith((" ", "for", "if")):
            continue
        out.append((i, code.strip(), comment))
    return out


def test_the_readme_has_python_blocks():
    """The README shows the library in at least three Python blocks."""
    assert len(BLOCKS) >= 3


@pytest.mark.parametrize("index", range(len(BLOCKS)))
def test_readme_python_block_runs_and_gives_what_it_says(index, tmp_path, monkeypatch):
    """Each block runs as written; every `expr  # value` line whose comment is a plain value gives it."""
    import thickflow_events as tfe
    from thickflow_events import EventKind
    monkeypatch.chdir(tmp_path)
    block = BLOCKS[index]
    namespace = {}
    with contextlib.redirect_stdout(io.StringIO()):
        exec(compile(block, f"README block {index}", "exec"), namespace)
    checked = 0
    for _, expr, comment in _claims(block):
        # the comment's value, before any prose: "(Fraction(37, 52), Fraction(1779, 520)), exact"
        candidates = [comment] + [comment[:i + 1] for i in range(len(comment) - 1, -1, -1) if comment[i] == ")"]
        candidates.append(comment.split(",")[0])
        for text in candidates:
            try:
                expected = eval(text, {"Fraction": Fraction, "EventKind": EventKind, "tfe": tfe})
                break
            except Exception:
                continue
        else:                       # prose, not a value: "integral of r + h over the pile: ..."
            continue
        assert eval(expr, namespace) == expected, (expr, comment)
        checked += 1
    if index == 0:
        assert checked >= 2         # sim.time, sim.front and r, h at x = -3
    if "OpenEdge" in block:
        assert checked >= 3         # the steady state, the mass balance, the cell's periodicity


def test_quickstart_commands_are_what_ci_runs():
    """The README's two quickstart commands are run, as written, by .ci/run in a fresh venv."""
    quick = README[README.index("## Quickstart"):]
    commands = re.findall(r"```\n(.*?)```", quick, flags=re.S)[0].strip().splitlines()
    with open(os.path.join(ROOT, ".ci", "run"), encoding="utf-8") as fh:
        ci = fh.read()
    assert commands == ["pip install . && thickflow run", "pip install '.[test]' && pytest"]
    ci = ci.replace(" --quiet", "").replace(" > /dev/null", "")
    assert "python3 -m venv" in ci and all(c in ci for c in commands)


def test_the_transitions_table_names_every_event_kind():
    """The README's table of supported transitions names each EventKind exactly once."""
    import re
    from thickflow_events import EventKind
    table = README.split("## Supported transitions", 1)[1].split("\n## ", 1)[0]
    named = [k for row in table.splitlines() if row.startswith("| ") and "`" in row
             for k in re.findall(r"`([A-Za-z_]+)`", row.split("|")[2])]
    assert sorted(named) == sorted(k.value for k in EventKind)
