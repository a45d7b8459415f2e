"""The event queue: one sorted list of scheduled events, keyed by (time, rank, sequence).

Each scheduled event belongs to an *owner* (a boundary of a rolling zone) that carries a
``version`` number. When the owner's state changes it bumps its version and schedules afresh;
entries with an old version are stale and are dropped when they surface, so nothing is ever
rescanned. Stale entries are compacted away once they outnumber the live ones, so the queue's
size stays proportional to the number of live owners.

Ties: equal times are resolved by ``rank`` (the fixed order of ``EventKind``), then by the
sequence number, i.e. the order in which the events were scheduled.
"""

from __future__ import annotations

from itertools import count

from sortedcontainers import SortedList

__all__ = ["EventQueue"]


class EventQueue:
    """Priority queue of ``(time, rank, seq, kind, owner, version)`` entries.

    >>> class Owner: version = 0
    >>> q, o = EventQueue(), Owner()
    >>> _ = q.push(2, 1, "b", o); _ = q.push(1, 5, "a", o)
    >>> q.pop()[3]
    'a'
    >>> o.version += 1          # the owner changed: its remaining entry is stale
    >>> q.pop() is None
    True
    """

    __slots__ = ("_entries", "_seq", "_stale")

    def __init__(self):
        self._entries = SortedList()
        self._seq = count()
        self._stale = 0

    def __len__(self) -> int:
        """Number of stored entries, stale ones included."""
        return len(self._entries)

    def push(self, time, rank: int, kind, owner):
        """Schedule ``kind`` at ``time`` for ``owner`` at its current version.

        Runtime complexity: O(log n).
        """
        entry = (time, rank, next(self._seq), kind, owner, owner.version)
        self._entries.add(entry)
        return entry

    def invalidate(self, owner) -> None:
        """Bump ``owner``'s version: all its scheduled entries become stale."""
        owner.version += 1
        self._stale += 1
        if self._stale > 16 and 2 * self._stale > len(self._entries):
            self._compact()

    def _compact(self) -> None:
        """Drop every stale entry. Runtime complexity: O(n log n), amortised O(1) per invalidation."""
        self._entries = SortedList(e for e in self._entries if e[4].version == e[5])
        self._stale = 0

    def peek(self):
        """The next live entry without removing it, or None. Amortised O(log n)."""
        entries = self._entries
        while entries:
            e = entries[0]
            if e[4].version == e[5]:
                return e
            entries.pop(0)
            self._stale = max(self._stale - 1, 0)
        return None

    def pop(self):
        """Remove and return the next live entry, or None when nothing is scheduled."""
        e = self.peek()
        if e is not None:
            self._entries.pop(0)
        return e

    def pop_by_rank(self, window, limit=None):
        """Float mode: among the live entries whose time lies within ``window(first, entry)`` of the
        first one's (and not after ``limit``), remove and return the one of lowest rank (then
        earliest scheduled).

        Runtime complexity: O(k log n) for k entries in the window.
        """
        first = self.peek()
        if first is None:
            return None
        best = first
        for e in self._entries.islice(1):
            if e[0] > first[0] + window(first, e) or (limit is not None and e[0] > limit):
                break
            if e[4].version == e[5] and (e[1], e[2]) < (best[1], best[2]):
                best = e
        self._entries.remove(best)
        return best

    def live(self):
        """The live entries in order (for checks). Runtime complexity: O(n)."""
        return [e for e in self._entries if e[4].version == e[5]]
