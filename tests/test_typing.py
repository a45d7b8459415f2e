"""The public API is typed: every public function and method of the public modules has complete
hints, and those modules are in the files mypy checks (``[tool.mypy]`` of pyproject.toml; the run
of mypy itself is ``test_cli_outputs.test_mypy_passes_on_the_typed_modules``)."""

import inspect
import os
import re

import pytest

from test_docstrings import NEEDS, _import, _members

#: The modules of the public API.
TYPED = ["engine", "model", "scenario", "piecewise", "analytic", "checks", "events", "io", "numbers",
         "errors", "surd", "testing", "profile", "stratigraphy", "static", "far", "plot", "sweep",
         "observe"]
ROOT = os.path.join(os.path.dirname(__file__), "..")


def _functions(module):
    """(name, function) for each public function and method, constructors and operators included."""
    for name, obj, _ in _members(module):
        if inspect.isfunction(obj):
            yield name, obj
        elif inspect.isclass(obj) and inspect.isfunction(vars(obj).get("__init__")):
            yield f"{name}.__init__", vars(obj)["__init__"]


def unannotated(func):
    """The parameters (and ``return``) of ``func`` that have no annotation."""
    sig = inspect.signature(func)
    missing = [p.name for p in sig.parameters.values()
               if p.name not in ("self", "cls") and p.annotation is inspect.Parameter.empty]
    if sig.return_annotation is inspect.Signature.empty:
        missing.append("return")
    return missing


@pytest.mark.parametrize("module_name", TYPED)
def test_public_signatures_are_annotated(module_name):
    """Every public function and method of the module annotates each parameter and its return."""
    module = _import(module_name)
    bad = {name: lacks for name, func in _functions(module) if (lacks := unannotated(func))}
    assert not bad, f"unannotated in {module_name}: {bad}"


def test_the_public_modules_are_checked_by_mypy():
    """pyproject.toml's ``[tool.mypy] files`` lists every public module."""
    with open(os.path.join(ROOT, "pyproject.toml"), encoding="utf-8") as fh:
        text = fh.read()
    block = re.search(r"\[tool\.mypy\]\n(.*?)\n\[", text, re.S).group(1)
    files = re.search(r"files = \[(.*?)\]", block, re.S).group(1)
    listed = set(re.findall(r'"thickflow_events/(\w+)\.py"', files))
    assert set(TYPED) <= listed, f"not checked by mypy: {sorted(set(TYPED) - listed)}"


def test_an_unannotated_function_is_detected():
    """Negative control: a function without hints lacks every one."""
    def scale(x, factor: int = 2):
        return x * factor

    assert unannotated(scale) == ["x", "return"]
    assert NEEDS                                   # the optional modules are known
