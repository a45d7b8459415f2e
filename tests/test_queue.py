"""The event queue orders by (time, rank, sequence) and drops stale entries by version."""

from fractions import Fraction

from thickflow_events.queue import EventQueue


class Owner:
    precedes = None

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


def test_pop_by_rank_takes_the_lowest_rank_in_the_window_and_nothing_an_entry_precedes():
    """Float mode: within the window the lowest rank goes first, but an entry whose owner names a
    time it precedes (a detachment before its break meets an edge) keeps everything at or after
    that time out of the window, even when it is not the window's first entry (control: without
    it, the later entry of lower rank goes first)."""
    def queue(precedes):
        q, a, d, b = EventQueue(), Owner(), Owner(), Owner()
        q.push(1.0, 5, "unrelated", a)
        q.push(1.1, 3, "detachment", d)
        q.push(1.2, 1, "at the meeting", b)
        d.precedes = precedes
        return q
    window = lambda first, e: 0.5                       # noqa: E731
    q = queue(1.15)
    assert [q.pop_by_rank(window)[3] for _ in range(3)] == ["detachment", "at the meeting", "unrelated"]
    q = queue(None)
    assert [q.pop_by_rank(window)[3] for _ in range(3)] == ["at the meeting", "detachment", "unrelated"]
    q = queue(1.2)                                     # at the time it names: out of the window too
    assert q.pop_by_rank(window)[3] == "detachment"


def test_peek_by_rank_names_the_entry_pop_by_rank_takes_and_leaves_the_queue_as_it_was():
    """``peek_by_rank`` gives the entry ``pop_by_rank`` removes next (the lowest rank in the
    window, not the earliest entry), and removes nothing; a stale entry on the way is dropped."""
    q, a, b, c, gone = EventQueue(), Owner(), Owner(), Owner(), Owner()
    q.push(1.0, 5, "first", a)
    q.push(1.0000001, 1, "lower rank", b)
    q.push(2.0, 0, "later", c)
    q.push(1.00000005, 0, "stale", gone)
    q.invalidate(gone)
    window = lambda first, e: 1e-6                      # noqa: E731
    order = []
    while True:
        peeked = q.peek_by_rank(window)
        assert q.peek_by_rank(window) is peeked         # nothing removed
        popped = q.pop_by_rank(window)
        assert popped is peeked
        if popped is None:
            break
        order.append(popped[3])
    assert order == ["lower rank", "first", "later"]
    assert q.peek() is None
