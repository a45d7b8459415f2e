"""The public functions and classes of the documented modules have numpydoc docstrings.

For the modules below, every public function, class and public method carries an ``Examples``
section (whose doctests ``tests/test_doctests.py`` runs), a ``Parameters`` section when it takes
arguments, and a ``Returns`` section when it is a function that is not a property.
"""

import importlib
import inspect

import pytest

MODULES = ["piecewise", "analytic", "stratigraphy", "static", "scenario", "model", "far", "numbers",
           "errors", "plot"]
OPERATORS = ("__call__", "__add__", "__sub__", "__mul__")


def _members(module):
    for name, obj in vars(module).items():
        if name.startswith("_") or getattr(obj, "__module__", None) != module.__name__:
            continue
        if inspect.isfunction(obj):
            yield name, obj, False
        elif inspect.isclass(obj):
            yield name, obj, False
            for attr, value in vars(obj).items():
                if attr.startswith("_") and attr not in OPERATORS:
                    continue
                if isinstance(value, property):
                    yield f"{name}.{attr}", value.fget, True
                elif isinstance(value, (classmethod, staticmethod)):
                    yield f"{name}.{attr}", value.__func__, False
                elif inspect.isfunction(value):
                    yield f"{name}.{attr}", value, False


def problems(name, obj, is_property):
    """What the docstring of ``obj`` lacks, as a list of section names."""
    doc = inspect.getdoc(obj) or ""
    lacks = [] if "Examples\n--------" in doc else ["Examples"]
    if inspect.isfunction(obj) and not is_property:
        params = [p for p in inspect.signature(obj).parameters if p not in ("self", "cls")]
        if params and "Parameters\n----------" not in doc:
            lacks.append("Parameters")
        if "Returns\n-------" not in doc:
            lacks.append("Returns")
    return lacks


@pytest.mark.parametrize("module_name", MODULES)
def test_public_members_have_numpydoc_docstrings(module_name):
    """Each public function, class and method of the module has the numpydoc sections it needs."""
    module = importlib.import_module(f"thickflow_events.{module_name}")
    members = list(_members(module))
    assert members, f"{module_name} has no public member"
    bad = {name: lacks for name, obj, prop in members if (lacks := problems(name, obj, prop))}
    assert not bad, f"docstrings lacking sections in {module_name}: {bad}"


def test_a_bare_docstring_is_detected():
    """Negative control: a one-line docstring lacks every section."""
    def scale(x, factor=2):
        """Scale x."""
        return x * factor

    assert problems("scale", scale, False) == ["Examples", "Parameters", "Returns"]
