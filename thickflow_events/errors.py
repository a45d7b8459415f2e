"""Exceptions raised by thickflow_events.

`UnsupportedRegimeError` is raised when the state of a simulation reaches a configuration that the
laws of docs/model.md §3 do not cover (docs/model.md §3.6). It names the time, the place and the
law, so that a user can see exactly where the model stops.
"""

from __future__ import annotations

from typing import Any

from .numbers import text

__all__ = ["UnsupportedRegimeError", "InvariantError"]


class UnsupportedRegimeError(RuntimeError):
    """The laws do not cover this state; nothing is guessed.

    Raised where a run leaves the laws of docs/model.md §3 (docs/model.md §3.6): a boundary speed
    outside its law's range, a cliff reached by a front, an inflow ramping up from 0, and the other
    cases listed there. The message reads ``<law> does not cover this state at t = ..., x = ...:
    <detail>``.

    Parameters
    ----------
    law : str
        The law that failed, with the section of docs/model.md that states it, e.g.
        ``"front, regime B (docs/model.md §3.2)"``.
    detail : str
        What was found.
    time, x : number or None, optional
        When and where it happened; ``None`` if not yet known (the engine fills them in).

    Attributes
    ----------
    law, detail, time, x
        As given.

    Examples
    --------
    >>> e = UnsupportedRegimeError(law="front, regime B (docs/model.md §3.2)", detail="R_x = 0", time=2, x=-1)
    >>> print(e)
    front, regime B (docs/model.md §3.2) does not cover this state at t = 2, x = -1: R_x = 0
    >>> isinstance(e, RuntimeError)
    True
    """

    def __init__(self, *, law: str, detail: str, time: Any = None, x: Any = None) -> None:
        self.law = law
        self.detail = detail
        self.time = time
        self.x = x
        super().__init__(self._message())

    def _message(self) -> str:
        """The message: the law, the time and the place when known, and the detail."""
        where = []
        if self.time is not None:
            where.append(f"t = {text(self.time)}")
        if self.x is not None:
            where.append(f"x = {text(self.x)}")
        at = f" at {', '.join(where)}" if where else ""
        return f"{self.law} does not cover this state{at}: {self.detail}"

    def at(self, time: Any, x: Any) -> UnsupportedRegimeError:
        """A copy that names the time and the place, filling only what is missing.

        Parameters
        ----------
        time, x : number
            When and where the state was met.

        Returns
        -------
        UnsupportedRegimeError
            The same law and detail, with ``time`` and ``x`` set where they were ``None``.

        Examples
        --------
        >>> e = UnsupportedRegimeError(law="tail, regime B (docs/model.md §3.3)", detail="r_x = 0", x=-3)
        >>> print(e.at(5, -1))
        tail, regime B (docs/model.md §3.3) does not cover this state at t = 5, x = -3: r_x = 0
        """
        return UnsupportedRegimeError(
            law=self.law,
            detail=self.detail,
            time=self.time if self.time is not None else time,
            x=self.x if self.x is not None else x,
        )


class InvariantError(AssertionError):
    """An invariant of a run does not hold (``thickflow_events.check_invariants``).

    Parameters
    ----------
    invariant : str
        Its name, one of ``thickflow_events.checks.INVARIANTS``.
    detail : str
        What was found.
    time, x : number, optional
        Where (``x`` is None for a property of the whole pile).

    Examples
    --------
    >>> e = InvariantError("r >= 0", "min r = -1/3", time=2, x=-1)
    >>> print(e)
    r >= 0 broken at t = 2, x = -1: min r = -1/3
    >>> isinstance(e, AssertionError)
    True
    """

    def __init__(self, invariant: str, detail: str, *, time: Any = None, x: Any = None) -> None:
        self.invariant = invariant
        self.detail = detail
        self.time = time
        self.x = x
        where = []
        if time is not None:
            where.append(f"t = {text(time)}")
        if x is not None:
            where.append(f"x = {text(x)}")
        at = f" at {', '.join(where)}" if where else ""
        super().__init__(f"{invariant} broken{at}: {detail}")
