"""Every module's docstring examples run and pass."""

import doctest
import importlib
import pkgutil

import pytest

import thickflow_events

MODULES = sorted(m.name for m in pkgutil.iter_modules(thickflow_events.__path__))


@pytest.mark.parametrize("name", ["__init__"] + MODULES)
def test_module_doctests_pass(name):
    """The module has docstring examples and every one of them passes."""
    module = thickflow_events if name == "__init__" else importlib.import_module(f"thickflow_events.{name}")
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.attempted > 0, f"{module.__name__} has no doctest"
    assert result.failed == 0
