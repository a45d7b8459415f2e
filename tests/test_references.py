"""Every reference to the physics reference points to a section that exists.

The package, the tests, the notebooks, the docs and the README cite ``docs/model.md`` by section,
as ``docs/model.md §3.2`` (or ``§3.4, §3.5``, ``§1-§2``). This test collects every such reference
and fails on one whose section is not a numbered heading of docs/model.md, on a citation of a
document the project does not ship, and on a ``tests/<file>.py::<test>`` named in the docs that
does not exist.
"""

import json
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
MODEL = ROOT / "docs" / "model.md"

NUM = r"\d+(?:\.\d+)?"
SIGN = "\u00a7"
#: ``docs/model.md`` optionally followed by a list of sections: ``§3.2``, ``§3.4, §3.5``, ``§1-§2``.
REFERENCE = re.compile(r"docs/model\.md((?:\s+" + SIGN + NUM + r")(?:(?:, ?|-)" + SIGN + "?" + NUM + r")*)?")
#: A bare ``§3.2`` inside docs/model.md itself.
INTERNAL = re.compile(SIGN + "(" + NUM + ")")
#: The name of the physics document before it was shipped with the project (written in two parts
#: so that this file does not cite it).
OLD_NAME = re.compile(r"\bMODEL" + r"\.md\b")
TEST_NAME = re.compile(r"tests/(\w+)\.py::(\w+)")


def sections(text):
    """The section numbers of docs/model.md: its headings ``## 3. ...`` and ``### 3.2 ...``."""
    return {m.group(1) for m in re.finditer(r"^#{2,3} (" + NUM + r")\.? ", text, re.M)}


def cited(text):
    """Every section cited as ``docs/model.md §...`` in ``text``, in order (``None`` for a bare citation)."""
    out = []
    for m in REFERENCE.finditer(text):
        out.extend(re.findall(NUM, m.group(1)) if m.group(1) else [None])
    return out


def text_of(path):
    """The text a reader sees: for a notebook, the sources and outputs of its cells."""
    raw = path.read_text(encoding="utf-8")
    if path.suffix != ".ipynb":
        return raw
    nb = json.loads(raw)
    parts = []
    for cell in nb["cells"]:
        parts.append("".join(cell.get("source", "")))
        for out in cell.get("outputs", []):
            parts.append("".join(out.get("text", "")))
            parts.extend("".join(v) for k, v in out.get("data", {}).items() if k.startswith("text/"))
    return "\n".join(parts)


def scanned_files():
    files = [ROOT / "README.md", ROOT / "CHANGELOG.md"]
    for folder, patterns in (("thickflow_events", ["*.py"]), ("tests", ["*.py"]), ("notebooks", ["*.ipynb", "*.md"]),
                             ("docs", ["**/*.md"]), ("benchmarks", ["*.py", "*.md"])):
        for pattern in patterns:
            files.extend(sorted((ROOT / folder).glob(pattern)))
    return [f for f in files if f.is_file()]


def dangling(text, known):
    """The cited sections of ``text`` that are not in ``known``."""
    return [s for s in cited(text) if s is not None and s not in known]


@pytest.fixture(scope="module")
def known():
    found = sections(MODEL.read_text(encoding="utf-8"))
    assert {"1", "2", "3", "3.1", "3.2", "3.3", "3.4", "3.5", "3.6", "4", "5", "6", "7"} <= found
    return found


def test_every_reference_points_to_an_existing_section(known):
    """Each ``docs/model.md §N`` in the package, tests, notebooks, docs and README names a heading of docs/model.md."""
    bad, count = [], 0
    for path in scanned_files():
        text = text_of(path)
        count += len(cited(text))
        bad += [f"{path.relative_to(ROOT)}: {SIGN}{s}" for s in dangling(text, known)]
    assert count > 100, f"only {count} references found: the scan is broken"
    assert not bad, "dangling references:\n" + "\n".join(bad)


def test_the_physics_reference_cites_only_its_own_sections(known):
    """Inside docs/model.md a bare ``§N`` names one of its own sections."""
    text = MODEL.read_text(encoding="utf-8")
    bad = [s for s in INTERNAL.findall(text) if s not in known]
    assert not bad, f"docs/model.md cites missing sections: {bad}"


def test_no_reference_to_a_document_that_is_not_shipped():
    """Nothing cites the physics document under a name the project does not ship."""
    bad = [str(p.relative_to(ROOT)) for p in scanned_files() if OLD_NAME.search(text_of(p))]
    assert not bad, f"references to a document that is not in the repository: {bad}"


def test_the_tests_named_in_the_docs_exist():
    """Every ``tests/<file>.py::<test>`` named in docs/ is a test function of that file."""
    missing, count = [], 0
    for page in sorted((ROOT / "docs").glob("**/*.md")):
        for module, name in TEST_NAME.findall(page.read_text(encoding="utf-8")):
            count += 1
            source = ROOT / "tests" / f"{module}.py"
            if not source.is_file() or not re.search(rf"^def {name}\b", source.read_text(encoding="utf-8"), re.M):
                missing.append(f"{page.name}: tests/{module}.py::{name}")
    assert count > 50, f"only {count} tests named in the docs: the scan is broken"
    assert not missing, "tests named in the docs that do not exist:\n" + "\n".join(missing)


def _refusals():
    from fractions import Fraction as F

    import thickflow_events as tfe
    from thickflow_events import laws

    m = tfe.ThickFlow(F(3, 10), 1, F(1, 2))
    return {
        "second square root": lambda: tfe.Simulation(
            m, inflow=[(0, 0), (2, F(1, 5)), (2, 0), (100, 0), (110, 1)]).run_until(120),
        "regime-B front": lambda: laws.front_regime_B_speed(m, m.k * m.theta_f, 0),
        "retreating front": lambda: laws.front_retreat_speed(m, 1, -1),
        "regime-B tail": lambda: laws.tail_regime_B_speed(m, 1, 1),
    }


@pytest.mark.parametrize("case", sorted(_refusals()))
def test_the_error_messages_name_a_section(known, case):
    """An UnsupportedRegimeError names a section of docs/model.md that exists."""
    import thickflow_events as tfe

    with pytest.raises(tfe.UnsupportedRegimeError) as info:
        _refusals()[case]()
    named = cited(info.value.law)
    assert named and all(s in known for s in named), info.value.law
    assert cited(str(info.value)) == named


# -- negative controls: the scan detects what it must -------------------------------------------

def test_a_made_up_reference_is_detected(known):
    """A reference to a section that does not exist, in any of the written forms, is reported."""
    fake = "docs/model.md " + SIGN + "9.4"
    assert dangling(f"see ({fake}).", known) == ["9.4"]
    assert dangling("docs/model.md " + SIGN + "3.2, " + SIGN + "3.9)", known) == ["3.9"]
    assert dangling("docs/model.md " + SIGN + "1-" + SIGN + "8", known) == ["8"]
    assert dangling("law=\"front (docs/model.md " + SIGN + "3.2)\"", known) == []
    assert dangling("docs/model.md\n" + SIGN + "7.1", known) == ["7.1"]     # across a line break
    assert cited("docs/model.md") == [None]


def test_a_missing_heading_is_detected():
    """With a section's heading removed, its references become dangling."""
    text = MODEL.read_text(encoding="utf-8")
    known = sections(re.sub(r"^### 3\.4 .*$", "", text, flags=re.M))
    assert "3.4" not in known
    assert dangling("(docs/model.md " + SIGN + "3.4, " + SIGN + "3.5)", known) == ["3.4"]


def test_the_old_name_is_detected():
    """A citation of the document under its former name is found, in a notebook's JSON too."""
    old = "MODEL" + ".md 3.2"
    assert OLD_NAME.search(f"front ({old})")
    assert not OLD_NAME.search("docs/model.md " + SIGN + "3.2")


def test_notebook_text_is_read_from_its_cells(tmp_path):
    """References in a notebook's cells and outputs are seen by the scan."""
    nb = {"cells": [{"cell_type": "markdown", "source": ["see docs/model.md " + SIGN + "9.1"], "metadata": {}},
                    {"cell_type": "code", "source": [], "metadata": {}, "execution_count": None,
                     "outputs": [{"output_type": "stream", "name": "stdout", "text": ["docs/model.md " + SIGN + "9.2"]}]}],
          "metadata": {}, "nbformat": 4, "nbformat_minor": 5}
    path = tmp_path / "x.ipynb"
    path.write_text(json.dumps(nb), encoding="utf-8")
    assert cited(text_of(path)) == ["9.1", "9.2"]
