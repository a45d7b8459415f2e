"""The public functions and classes have numpydoc docstrings; every other one has a docstring.

For the modules below (those that define the names of ``thickflow_events.__all__`` and the
modules users import), every public function, class and public method carries an ``Examples``
section (whose doctests ``tests/test_doctests.py`` runs), a ``Parameters`` section when it takes
arguments, a ``Returns`` section when it is a function that is not a property, and a ``Raises``
section when its own body raises an exception. Everything else in the package (private helpers,
the engine's internal modules) has at least a docstring.
"""

import ast
import enum
import importlib
import importlib.util
import inspect
import pkgutil
import textwrap

import pytest

import thickflow_events

MODULES = ["piecewise", "analytic", "stratigraphy", "static", "scenario", "model", "far", "numbers",
           "errors", "plot", "engine", "events", "checks", "sweep", "observe", "io", "testing", "surd",
           "profile"]
OPERATORS = ("__call__", "__add__", "__sub__", "__mul__")
#: Modules that need an optional dependency to import.
NEEDS = {"testing": "hypothesis", "plot": "matplotlib"}


def _import(module_name):
    if module_name in NEEDS:
        pytest.importorskip(NEEDS[module_name])
    return importlib.import_module(f"thickflow_events.{module_name}")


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


def raises_itself(func):
    """True when the body of ``func`` (not of the functions nested in it) has a ``raise X``."""
    try:
        source = textwrap.dedent(inspect.getsource(func))
    except (OSError, TypeError):
        return False
    stack = list(ast.parse(source).body[0].body)
    while stack:
        node = stack.pop()
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef, ast.Lambda)):
            continue
        if isinstance(node, ast.Raise) and node.exc is not None:
            return True
        stack.extend(ast.iter_child_nodes(node))
    return False


def _init_params(cls):
    """The parameters of a class's constructor (an enum has none to document)."""
    if issubclass(cls, enum.Enum):
        return []
    try:
        return list(inspect.signature(cls).parameters)
    except (TypeError, ValueError):
        return []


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
    body = obj.__dict__.get("__init__") if inspect.isclass(obj) else obj
    if inspect.isfunction(body) and raises_itself(body) and "Raises\n------" not in doc:
        lacks.append("Raises")
    return lacks


@pytest.mark.parametrize("module_name", MODULES)
def test_public_members_have_numpydoc_docstrings(module_name):
    """Each public function, class and method of the module has the numpydoc sections it needs."""
    module = _import(module_name)
    members = list(_members(module))
    assert members, f"{module_name} has no public member"
    bad = {name: lacks for name, obj, prop in members if (lacks := problems(name, obj, prop))}
    assert not bad, f"docstrings lacking sections in {module_name}: {bad}"


@pytest.mark.parametrize("name", thickflow_events.__all__)
def test_every_exported_name_has_a_full_docstring(name):
    """Each name of ``thickflow_events.__all__``, wherever it is defined, has the sections it needs;
    a class also documents the parameters of its constructor; and its module is checked above."""
    obj = getattr(thickflow_events, name)
    assert problems(name, obj, False) == [], f"{name}: {problems(name, obj, False)}"
    if inspect.isclass(obj) and _init_params(obj):
        assert "Parameters\n----------" in (inspect.getdoc(obj) or ""), f"{name} lacks Parameters"
    assert obj.__module__.rsplit(".", 1)[-1] in MODULES, f"{obj.__module__} is not in MODULES"


def _everything():
    """(where, object) for every function, class and method defined in the package."""
    for info in pkgutil.iter_modules(thickflow_events.__path__):
        if info.name in NEEDS and importlib.util.find_spec(NEEDS[info.name]) is None:
            continue
        module = importlib.import_module(f"thickflow_events.{info.name}")
        yield info.name, module
        for name, obj in vars(module).items():
            if getattr(obj, "__module__", None) != module.__name__:
                continue
            if inspect.isfunction(obj):
                yield f"{info.name}.{name}", obj
            elif inspect.isclass(obj):
                yield f"{info.name}.{name}", obj
                for attr, value in vars(obj).items():
                    if isinstance(value, property):
                        value = value.fget
                    elif isinstance(value, (classmethod, staticmethod)):
                        value = value.__func__
                    if inspect.isfunction(value) and not (attr.startswith("__") and attr.endswith("__")):
                        yield f"{info.name}.{name}.{attr}", value


def test_every_module_function_and_class_has_a_docstring():
    """Private helpers and the engine's internal modules need no sections, but a docstring each."""
    missing = [where for where, obj in _everything() if not (inspect.getdoc(obj) or "").strip()]
    assert not missing, f"no docstring: {missing}"


def test_a_bare_docstring_is_detected():
    """Negative control: a one-line docstring lacks every section."""
    def scale(x, factor=2):
        """Scale x."""
        if factor == 0:
            raise ValueError("factor must not be 0")
        return x * factor

    assert problems("scale", scale, False) == ["Examples", "Parameters", "Returns", "Raises"]


def test_a_raise_in_a_nested_function_is_not_the_functions_own():
    """Negative control: only the function's own body counts for ``Raises``."""
    def outer():
        """Outer."""
        def inner():
            raise ValueError
        return inner

    assert raises_itself(outer) is False
