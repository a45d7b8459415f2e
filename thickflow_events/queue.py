"""The event queue: a binary heap of scheduled events, keyed by (time, rank, sequence).

Each scheduled event belongs to an *owner* (a boundary of a rolling zone) that carries a
``version`` number. When the owner's state changes it bumps its version and schedules afresh;
entries with an old version are stale and are dropped when they surface, so nothing is ever
rescanned. Stale entries are compacted away once they outnumber the live ones, so the queue's
size stays proportional to the number of live owners.

Ties: equal times are resolved by ``rank`` (the fixed order of ``EventKind``), then by the
sequence number, i.e. the order in which the events were scheduled. The sequence number is
unique, so two entries never compare their kinds or owners.
"""

from __future__ import annotations

from heapq import heapify, heappop, heappush
from itertools import count

__all__ = ["EventQueue"]


class EventQueue:
    """Priority queue of ``(time, rank, seq, kind, owner, version)`` entries.

    Each owner holds at most one live entry; the queue keeps its time in ``owner.due`` (None when
    it has none: never scheduled, invalidated, or popped).

    >>> class Owner: version = 0
    >>> q, o = EventQueue(), Owner()
    >>> _ = q.push(2, 1, "b", o); _ = q.push(1, 5, "a", o)
    >>> q.pop()[3], o.due
    ('a', None)
    >>> o.version += 1          # the owner changed: its remaining entry is stale
    >>> q.pop() is None
    True
    """

    __slots__ = ("_heap", "_seq", "_stale")

    def __init__(self):
        self._heap = []
        self._seq = count()
        self._stale = 0

    def __len__(self) -> int:
        """Number of stored entries, stale ones included."""
        return len(self._heap)

    def push(self, time, rank: int, kind, owner):
        """Schedule ``kind`` at ``time`` for ``owner`` at its current version.

        Runtime complexity: O(log n).
        """
        entry = (time, rank, next(self._seq), kind, owner, owner.version)
        heappush(self._heap, entry)
        owner.due = time
        return entry

    def invalidate(self, owner) -> None:
        """Bump ``owner``'s version: all its scheduled entries become stale (``owner.due`` None)."""
        owner.version += 1
        owner.due = None
        self._stale += 1
        if self._stale > 16 and 2 * self._stale > len(self._heap):
            self._compact()

    def _compact(self) -> None:
        """Drop every stale entry. Runtime complexity: O(n), amortised O(1) per invalidation."""
        self._heap = [e for e in self._heap if e[4].version == e[5]]
        heapify(self._heap)
        self._stale = 0

    def peek(self):
        """The next live entry without removing it, or None. Amortised O(log n)."""
        heap = self._heap
        while heap:
            e = heap[0]
            if e[4].version == e[5]:
                return e
            heappop(heap)
            if self._stale:
                self._stale -= 1
        return None

    def pop(self):
        """Remove and return the next live entry, or None when nothing is scheduled."""
        e = self.peek()
        if e is not None:
            heappop(self._heap)
            e[4].due = None
        return e

    def pop_by_rank(self, window, limit=None):
        """Float mode: among the live entries whose time lies within ``window(first, entry)`` of the
        first one's (and not after ``limit``), remove and return the one of lowest rank (then
        earliest scheduled). An owner whose entry is in the window may name a time its event comes
        before, whatever the rounding of time (its ``precedes``, a zone's detachment before its
        break meets an edge): nothing at or after that time is in the window.

        The entries are taken off the heap in order up to the first one outside the window; the
        live ones not chosen go back. Runtime complexity: O(k log n) for k entries in the window.
        """
        best, others = self._window(window, limit)
        for e in others:
            heappush(self._heap, e)
        if best is not None:
            best[4].due = None
        return best

    def peek_by_rank(self, window):
        """Float mode: the entry ``pop_by_rank`` would remove next, without removing it (None when
        nothing is scheduled). Runtime complexity: O(k log n) for k entries in the window."""
        best, others = self._window(window, None)
        for e in others:
            heappush(self._heap, e)
        if best is not None:
            heappush(self._heap, best)
        return best

    def _window(self, window, limit):
        """Take the live entries of the window off the heap (stale ones are dropped): the one of
        lowest rank, and the others, as ``pop_by_rank`` chooses; ``(None, [])`` when nothing is
        scheduled."""
        first = self.peek()
        if first is None:
            return None, []
        heap = self._heap
        heappop(heap)
        best, others = first, []
        cut = first[4].precedes
        while heap:
            e = heap[0]
            if (e[0] > first[0] + window(first, e) or (limit is not None and e[0] > limit)
                    or (cut is not None and e[0] >= cut)):
                break
            heappop(heap)
            if e[4].version != e[5]:
                if self._stale:
                    self._stale -= 1
                continue
            p = e[4].precedes
            if p is not None and (cut is None or p < cut):
                cut = p
            if (e[1], e[2]) < (best[1], best[2]):
                best, e = e, best
            others.append(e)
        return best, others

    def live(self):
        """The live entries in order (for checks). Runtime complexity: O(n log n)."""
        return sorted(e for e in self._heap if e[4].version == e[5])
