"""The event queue orders by (time, rank, sequence) and drops stale entries by version."""

from fractions import Fraction

from thickflow_events.queue import EventQueue


class Owner:
    def __init__(self):
        self.version = 0


def test_order_is_time_then_rank_then_sequence():
    """Equal times resolve by rank, equal ranks by the order of scheduling."""
    q, o = EventQueue(), Owner()
    q.push(Fraction(2), 0, "late", o)
    q.push(Fraction(1), 2, "rank2", o)
    q.push(Fraction(1), 1, "rank1-first", o)
    q.push(Fraction(1), 1, "rank1-second", o)
    assert [q.pop()[3] for _ in range(4)] == ["rank1-first", "rank1-second", "rank2", "late"]
    assert q.pop() is None


def test_stale_entries_are_dropped():
    """An owner that invalidates loses every entry it scheduled before."""
    q, a, b = EventQueue(), Owner(), Owner()
    q.push(1, 0, "a-old", a)
    q.push(2, 0, "b", b)
    q.invalidate(a)
    q.push(3, 0, "a-new", a)
    assert [e[3] for e in q.live()] == ["b", "a-new"]
    assert [q.pop()[3], q.pop()[3]] == ["b", "a-new"]


def test_stale_entries_are_compacted():
    """Many invalidations keep the stored size proportional to the live entries."""
    q, o, other = EventQueue(), Owner(), Owner()
    q.push(0, 0, "keep", other)
    for i in range(1000):
        q.invalidate(o)
        q.push(10 + i, 0, "x", o)
    assert len(q) < 100
    assert [e[3] for e in q.live()] == ["keep", "x"]


def test_peek_does_not_remove():
    """peek() returns the next live entry and leaves it in place."""
    q, o = EventQueue(), Owner()
    q.push(5, 0, "e", o)
    assert q.peek()[0] == 5 and q.pop()[0] == 5 and q.peek() is None
