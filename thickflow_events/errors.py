"""Exceptions raised by thickflow_events.

`UnsupportedRegimeError` is raised when the state of a simulation reaches a configuration that the
laws of docs/model.md §3 do not cover (docs/model.md §3.6). It names the time, the place and the
law, so that a user can see exactly where the model stops.
"""

from __future__ import annotations

__all__ = ["UnsupportedRegimeError"]


class UnsupportedRegimeError(RuntimeError):
    """The laws do not cover this state; nothing is guessed.

    Attributes: ``time`` and ``x`` (where it happened; ``None`` if not yet known), ``law`` (the law
    or docs/model.md section that failed) and ``detail`` (what was found).

    >>> e = UnsupportedRegimeError(law="front, regime B (docs/model.md §3.2)", detail="R_x = 0", time=2, x=-1)
    >>> print(e)
    front, regime B (docs/model.md §3.2) does not cover this state at t = 2, x = -1: R_x = 0
    """

    def __init__(self, *, law: str, detail: str, time=None, x=None):
        self.law = law
        self.detail = detail
        self.time = time
        self.x = x
        super().__init__(self._message())

    def _message(self) -> str:
        where = []
        if self.time is not None:
            where.append(f"t = {self.time}")
        if self.x is not None:
            where.append(f"x = {self.x}")
        at = f" at {', '.join(where)}" if where else ""
        return f"{self.law} does not cover this state{at}: {self.detail}"

    def at(self, time, x) -> "UnsupportedRegimeError":
        """Return a copy that names the time and the place (fills only what is missing)."""
        return UnsupportedRegimeError(
            law=self.law,
            detail=self.detail,
            time=self.time if self.time is not None else time,
            x=self.x if self.x is not None else x,
        )
