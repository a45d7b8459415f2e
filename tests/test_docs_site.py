"""The documentation site: its API reference covers the public names, its CLI reference is the
parser's, and ``mkdocs build --strict`` passes (when the extra ``docs`` is installed)."""

import argparse
import importlib
import importlib.util
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

import thickflow_events

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
API_PAGES = [DOCS / "api.md"]
DIRECTIVE = re.compile(r"^::: ([\w.]+)\s*$", re.M)


def _hooks():
    spec = importlib.util.spec_from_file_location("docs_hooks", DOCS / "hooks.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _resolve(path):
    """The object a mkdocstrings identifier names (a module, or an attribute of one)."""
    parts = path.split(".")
    for i in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:i]))
        except ImportError:
            continue
        for name in parts[i:]:
            obj = getattr(obj, name)
        return obj
    raise ImportError(path)


def documented_objects(pages=API_PAGES):
    """Every object the API reference renders with a ``::: identifier`` directive."""
    return [_resolve(name) for page in pages for name in DIRECTIVE.findall(page.read_text(encoding="utf-8"))]


def missing_from(names, objects):
    """The names of ``thickflow_events`` whose object no directive renders."""
    ids = {id(o) for o in objects}
    return [n for n in names if id(getattr(thickflow_events, n)) not in ids]


def test_every_public_name_is_in_the_api_reference():
    """Each name of ``thickflow_events.__all__`` is rendered by a directive of the API reference."""
    objects = documented_objects()
    assert objects, "the API reference has no ::: directive"
    assert missing_from(thickflow_events.__all__, objects) == []


def test_a_name_left_out_of_the_api_reference_is_detected():
    """Negative control: without the directive of one name, that name is reported missing."""
    objects = [o for o in documented_objects() if o is not thickflow_events.sweep]
    assert missing_from(thickflow_events.__all__, objects) == ["sweep"]


def _options(parser):
    return {s for a in parser._actions for s in a.option_strings if s not in ("-h", "--help")}


def test_the_cli_reference_is_the_parsers_help():
    """The generated CLI reference names every subcommand and every option of each."""
    from thickflow_events.cli import _parser

    hooks = _hooks()
    text = hooks.cli_reference()
    parser, _ = _parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    assert sorted(sub.choices) == sorted(hooks.subcommands()) and len(sub.choices) >= 3
    for name, child in sub.choices.items():
        assert f"## `thickflow {name}`" in text
        block = text.split(f"## `thickflow {name}`")[1].split("## `thickflow ")[0]
        assert _options(child) and all(opt in block for opt in _options(child)), name
    page = (DOCS / "cli.md").read_text(encoding="utf-8")
    assert hooks.MARKER in page
    assert hooks.MARKER not in hooks.on_page_markdown(page, None, None, None)


def test_every_page_of_the_docs_folder_is_in_the_navigation():
    """mkdocs.yml lists every Markdown page of docs/ and every notebook, so none is left unbuilt."""
    nav = (ROOT / "mkdocs.yml").read_text(encoding="utf-8")
    pages = [p.relative_to(DOCS).as_posix() for p in DOCS.glob("*.md")]
    pages += [f"notebooks/{p.name}" for p in (ROOT / "notebooks").glob("*.ipynb")]
    assert [p for p in pages if p not in nav] == []


def test_the_site_builds_with_warnings_as_errors(tmp_path):
    """``mkdocs build --strict`` passes, and the built API page has an anchor for every public name."""
    for module in ("mkdocs", "material", "mkdocstrings", "mkdocstrings_handlers.python", "mkdocs_jupyter"):
        pytest.importorskip(module)
    site = tmp_path / "site"
    env = dict(os.environ, NO_MKDOCS_2_WARNING="1")
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(ROOT), env.get("PYTHONPATH")]))
    done = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(site)],
                          cwd=ROOT, env=env, capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-5000:]
    api = (site / "api" / "index.html").read_text(encoding="utf-8")
    for name in thickflow_events.__all__:
        assert re.search(rf'id="thickflow_events(\.\w+)*\.{name}"', api), name
    assert "usage: thickflow run" in (site / "cli" / "index.html").read_text(encoding="utf-8")
    assert "<img" in (site / "notebooks" / "04-grid-convergence" / "index.html").read_text(encoding="utf-8")


# -- the README's table of public names ---------------------------------------------------------

def _readme_row(start):
    """The first cell of the README's API table that starts with ``start``."""
    for line in (ROOT / "README.md").read_text(encoding="utf-8").splitlines():
        cell = line.split(" | ")[0].lstrip("| ").strip()
        if cell.startswith(start):
            return line
    raise AssertionError(f"no README table row starts with {start}")


def _keywords_missing(row, func):
    import inspect

    names = [p for p in inspect.signature(func).parameters if p not in ("self", "sim", "grid", "model")]
    return [p for p in names if not re.search(rf"\b{p}\b", row.split(" | ")[0])]


@pytest.mark.parametrize("start, name", [("`tfe.sweep(", "sweep"), ("`tfe.record(", "record"),
                                         ("`ThickFlow(v", "ThickFlow"), ("`Simulation(", "Simulation")])
def test_the_readme_signatures_name_every_parameter(start, name):
    """The README's API table names every parameter of sweep, record, ThickFlow and Simulation."""
    assert _keywords_missing(_readme_row(start), getattr(thickflow_events, name)) == []


def test_the_readme_lists_the_members_of_piecewise_linear():
    """The README's row for PiecewiseLinear names every public member, and its operators."""
    row = _readme_row("`PiecewiseLinear`")
    members = [n for n in dir(thickflow_events.PiecewiseLinear) if not n.startswith("_")
               and n not in ("constant_left", "constant_right", "is_exact")]
    assert [m for m in members if f"`{m}`" not in row] == []
    assert all(f"`{op}`" in row for op in "+-*")


def test_a_parameter_missing_from_the_readme_is_detected():
    """Negative control: a row without ``on_error`` is reported for sweep."""
    row = _readme_row("`tfe.sweep(").replace("on_error", "")
    assert _keywords_missing(row, thickflow_events.sweep) == ["on_error"]


# -- the examples of the pages run ----------------------------------------------------------------

CODE = re.compile(r"^```python\n(.*?)^```", re.M | re.S)
PAGES_WITH_CODE = ["index.md", "getting-started.md", "concepts.md"]


def code_blocks(text):
    """The ```python blocks of a Markdown page."""
    return CODE.findall(text)


@pytest.mark.parametrize("page", PAGES_WITH_CODE)
def test_the_examples_of_the_pages_run(page, capsys):
    """Every Python example of the page runs without an error."""
    blocks = code_blocks((DOCS / page).read_text(encoding="utf-8"))
    assert blocks, f"{page} has no Python example"
    for block in blocks:
        exec(compile(block, f"docs/{page}", "exec"), {})


def test_a_broken_example_is_detected():
    """Negative control: the block parser finds a block, and a failing one raises."""
    blocks = code_blocks("text\n```python\nraise ValueError('broken')\n```\n")
    assert len(blocks) == 1
    with pytest.raises(ValueError):
        exec(compile(blocks[0], "page", "exec"), {})
