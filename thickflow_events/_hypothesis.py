"""The package's ``hypothesis`` entry point: ``st.from_type(ThickFlow)`` draws ``testing.models()``.

Hypothesis runs ``_hypothesis_setup_hook`` when it is imported; the strategies themselves are
imported only when a test first asks for a ``ThickFlow``, so this costs nothing until then.

>>> from hypothesis import find, strategies as st
>>> from thickflow_events import ThickFlow
>>> _hypothesis_setup_hook()
>>> find(st.from_type(ThickFlow), lambda m: True)           # the simplest model
ThickFlow(v=Fraction(1, 1), v_u=Fraction(1, 1), theta_f=Fraction(1, 1))
"""

from __future__ import annotations

__all__ = []


def _from_type(thing):
    """The strategy ``st.from_type(ThickFlow)`` resolves to: ``testing.models()``."""
    from .testing import models
    return models()


def _hypothesis_setup_hook():
    """Register ``testing.models()`` for ``st.from_type(ThickFlow)``."""
    from hypothesis import strategies as st

    from .model import ThickFlow
    st.register_type_strategy(ThickFlow, _from_type)
