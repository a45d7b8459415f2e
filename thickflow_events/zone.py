"""A rolling zone: its two families, its two edges, and the events of its interior.

A zone is an interval where grains roll (r > 0). Its lower edge is a front or a far boundary, its
upper edge the inflow wall or a tail (``boundaries.py``). Its state inside is held by two
families of characteristics (``family.py``): the uphill invariant w with ``h = w + v_u theta_f t``
and the downhill invariant u with ``R = r + k h = u - c t`` (docs/model.md §2).

The zone owns two certificates of its interior: *freezing* (its two edges meet, docs/model.md §3.3) and
*detachment* (r reaches 0 at a break inside it, docs/model.md §3.4). It fires them itself.

>>> from fractions import Fraction
>>> import thickflow_events as tfe
>>> sim = tfe.Simulation(tfe.ThickFlow(Fraction(3, 10), 1, Fraction(1, 2)), r0=1, fast=False)
>>> z = sim.state.zones[0]
>>> z.interval(sim.time), z.edge_state(sim.model, -1, sim.time)      # x, h, D, E, r at the wall
((Fraction(0, 1), Fraction(0, 1)), (Fraction(0, 1), Fraction(0, 1), Fraction(3, 26), Fraction(50, 169), Fraction(1, 1)))
>>> z.certificate(sim.state, sim.time) is None                       # no break yet: nothing inside
True
"""

from __future__ import annotations

from . import laws
from .boundaries import Front, Tail, land_on_ground
from .events import EventKind, Fired, Regime
from .kinematics import decay_time, meeting_time, positions

__all__ = ["Zone"]

_UNKNOWN = (False, None, None)    # no bound kept for a break: compute one
_UNREAD = object()                # a value not read yet


def _ended_range(pol, fam, x, t):
    """``(lo, hi)``: the indices of the segments of ``fam`` on either side of the breaks that a split
    at x ends (``Family.split``: those within the rounding of places of x in float mode)."""
    q = fam.q_of(x, t)
    tol = pol.slack("x", q)
    return fam.index_left(q - tol), fam.index_right(q + tol)


class Zone:
    """A rolling zone: families ``up`` and ``down``, edges ``lower`` and ``upper``.

    ``split_at`` is the place of the detachment its certificate found, if any, and ``split_speed``
    the speed of the break whose r reaches 0 there; ``precedes`` (float mode) the time, the break's
    meeting with an edge of the zone less its rounding, that the detachment comes before.
    """

    __slots__ = ("up", "down", "lower", "upper", "version", "split_at", "split_speed", "doubt", "due",
                 "precedes", "looked_to", "_bounds")

    def __init__(self, up, down, lower, upper):
        self.up, self.down = up, down
        self.version = 0
        self.split_at = None
        self.split_speed = None
        self.doubt = 0
        self.precedes = None
        self.due = None
        self.looked_to = None              # the horizon its last certificate was computed to
        self._bounds = ({}, {})            # the bound of each break's zero time: downhill, uphill
        self.lower = self.upper = None
        self.set_lower(lower)
        self.set_upper(upper)

    def set_lower(self, edge) -> None:
        """Make ``edge`` the zone's lower edge."""
        self.lower = edge
        edge.zone = self

    def set_upper(self, edge) -> None:
        """Make ``edge`` the zone's upper edge."""
        self.upper = edge
        edge.zone = self

    # --- reading the state ---------------------------------------------------------------------

    def h_at(self, model, x, t, index):
        """h at x from the uphill segment ``index``."""
        return self.h_on(model, self.up.q_of(x, t), t, index)

    def R_at(self, model, x, t, index):
        """R = r + k h at x from the downhill segment ``index``."""
        return self.R_on(model, self.down.q_of(x, t), t, index)

    def h_on(self, model, q, t, index):
        """h on the uphill characteristic of coordinate q, from the uphill segment ``index``."""
        return laws.height_from_invariant(model, self.up.value(index, q), t)

    def R_on(self, model, q, t, index):
        """R = r + k h on the downhill characteristic of coordinate q, from the downhill segment ``index``."""
        return laws.downhill_value(model, self.down.value(index, q), t)

    def edge_state(self, model, end, t):
        """``(x, h, D, E, r)`` on the zone's side of its lower (end=0) or upper (end=-1) edge.

        ``D = theta_f - h_x`` and ``E = R_x - k theta_f`` are the offsets of the slopes there.
        """
        b = self.lower if end == 0 else self.upper
        x = b.x(t)
        h = self.h_at(model, x, t, end)
        R = self.R_at(model, x, t, end)
        return x, h, self.up.offset(end), self.down.offset(end), laws.rolling_thickness(model, R, h)

    def r_along(self, model, policy, fam, n, t):
        """``(r, rate, h)`` at break n of ``fam`` (one of the zone's families) at time t: r on the
        lower of its two sides, the rate at which r changes along the break until it crosses a
        break of the other family (the same on both sides: docs/model.md §2), and h there. The
        rate is read off the offsets as ``_rates_ahead`` reads them (``policy.repose_offset``)."""
        q = fam.breaks[n]
        x = fam.x_of(q, t)
        h = self.h_at_break(model, fam, n, t)
        if fam is self.up:
            down = self.down
            qd = down.q_of(x, t)
            k = down.index_right(qd)
            r = laws.rolling_thickness(model, self.R_on(model, qd, t, k), h)
            return r, laws.rolling_rate_on_uphill(model, policy.repose_offset(down.offset(k))), h
        up, down = self.up, self.down       # R is u - c t: the lower u, the lower R
        k = up.index_left(up.q_of(x, t))
        R = laws.downhill_value(model, min(down.value(n, q), down.value(n + 1, q)), t)
        return (laws.rolling_thickness(model, R, h),
                laws.rolling_rate_on_downhill(model, policy.repose_offset(up.offset(k))), h)

    def h_at_break(self, model, fam, n, t):
        """h at break n of ``fam`` (one of the zone's families) at time t, as ``r_along`` reads it:
        at an uphill break the higher of its two sides (h is w + v_u theta_f t: the higher w, the
        higher h), at a downhill one from the uphill segment there."""
        q = fam.breaks[n]
        up = self.up
        if fam is up:
            return laws.height_from_invariant(model, max(up.value(n, q), up.value(n + 1, q)), t)
        qu = up.q_of(fam.x_of(q, t), t)
        return self.h_on(model, qu, t, up.index_left(qu))

    def interval(self, t):
        """``(x_low, x_high)`` now."""
        return self.lower.x(t), self.upper.x(t)

    def where(self, t):
        """The place this owner's events are reported at: the lower edge."""
        return self.lower.x(t)

    def is_spent(self, state, t) -> bool:
        """True when the edges stand together (within rounding) below a tail: nothing rolls, and
        the zone freezes now. A zone born at the wall starts with no width and is not spent."""
        return not state.is_wall(self.upper) and state.policy.same(self.lower.x(t), self.upper.x(t), "x")

    # --- the interior certificate --------------------------------------------------------------

    def forget(self) -> None:
        """Drop the bounds kept from earlier certificates (after the families changed behind the
        zone's back: the fast path edits them in place)."""
        self._bounds = ({}, {})
        self.up.take_changes()
        self.down.take_changes()

    def dependents(self, state):
        """No other owner's certificate depends on the zone's next event."""
        return ()

    def watchers(self, state):
        """The owners whose events change the zone's families or the motion of its edges: its two
        edges, and the inflow schedule when its upper edge is the wall. Every other event leaves
        the zone as it is, so its interior certificate need look no further than their next one
        (the loop re-certifies the zone whenever one of them is re-certified or fires)."""
        if state.is_wall(self.upper):
            return (self.lower, self.upper, state.schedule)
        return (self.lower, self.upper)

    def horizon(self, state):
        """The earliest queued event of the zone's watchers (None when none has one): no
        detachment after it needs finding now."""
        out = None
        for w in self.watchers(state):
            due = w.due
            if due is not None and (out is None or due < out):
                out = due
        return out

    def certificate(self, state, t):
        """``(time, kind)`` of the zone's next interior event (freezing or detachment), or None."""
        lo, hi = self.lower, self.upper
        best = None
        self.split_at = self.split_speed = self.precedes = None
        self.doubt = 0
        self.looked_to = limit = self.horizon(state)
        if self.is_spent(state, t):
            return (t, EventKind.ZONE_FROZEN)           # its edges stand together: nothing rolls
        if lo.speed > hi.speed:
            x_lo, x_hi = self.interval(t)
            best = (t + (x_hi - x_lo) / (lo.speed - hi.speed), EventKind.ZONE_FROZEN)
        if self.up.breaks or self.down.breaks:
            if best is not None and (limit is None or best[0] < limit):
                limit = best[0]
            found = self._first_zero(state, t, limit)
            if found is not None and (best is None or found[0] < best[0]):
                best = (found[0], EventKind.DETACHMENT)
                self.split_at, self.doubt, self.split_speed, self.precedes = found[1:]
        steady = self.lower.steady_certificate(state, t)
        if steady is not None and (best is None or steady[0] < best[0]):
            best = steady
            self.precedes = None
        return best

    def _first_zero(self, state, t, limit=None):
        """The first time r reaches 0 at a break inside the zone, following every crossing exactly;
        a zero after ``limit`` (when given) is not looked for, and None is returned for it.

        Between crossings r at a break changes linearly: at a downhill break at
        ``v_u (h_x - theta_f)``, at an uphill break at ``(v + v_u)(R_x - k theta_f)`` (docs/model.md §2).
        A zero reached only when the break meets an edge of the zone does not count. When two
        breaks reach 0 at the same time, the downhill one, then the lower one, is taken.
        Returns ``(time, x, doubt, speed, precedes)`` or None (doubt: the rounding of that time;
        speed: that of the break whose r reaches 0; precedes: in float mode, when r falls to 0 before
        the break meets an edge of the zone, that meeting time less its rounding, which the zero
        precedes, else None); x is ``("step", x)`` when a crossing of a step of h drops r below 0
        at once.

        Each break carries a lower bound of its zero time (``_bound``): r, less every drop of r at
        a crossing still ahead of it, falling at the fastest rate ahead of it. The bound holds for
        the other family as it stands, its end segment extended; it is kept from one certificate to
        the next. When the other family changes where the break is still to go, with a faster fall
        or a new drop of r, the bound is carried over the change (``_compose``), or, when it is not
        a line, cut back to the time the break reaches the part that changed (``_cut_back``). It
        is recomputed only once it lies in the past. A break whose bound lies past the zone's
        horizon is passed over at once: its place, and when it meets an edge, are not computed.
        Breaks are followed in
        the order of their bounds, and a break whose bound lies after the best zero found so far,
        after the zone's horizon, or after it leaves the zone, is not followed at all. Runtime
        complexity: O(n_u + n_d) for the bounds kept, O(n_u + n_d) more when one is recomputed,
        O((n_u + n_d) log(n_u + n_d)) to order the breaks followed, plus O(n_u + n_d) for each.
        """
        m = state.model
        pol = state.policy
        up, down = self.up, self.down
        lo, hi = self.lower, self.upper
        xl, xh = self.interval(t)
        up_low, _, up_rebuilt = up.take_changes()             # what a downhill break meets ahead
        _, down_high, down_rebuilt = down.take_changes()      # what an uphill break meets ahead
        kept_d, kept_u = self._bounds
        if up_rebuilt or down_rebuilt:
            kept_d, kept_u = {}, {}
        nd = len(down.breaks)
        zero = m.zero
        tables = [None, None]              # the rates ahead along each family, built when needed
        candidates = []                    # (bound, order, end, family, q)
        fresh = {}                         # order -> (r, magnitude, segment) computed now
        slack = None if pol.exact else pol.slack
        lo_s, hi_s = lo.speed, hi.speed
        new_d, new_u = {}, {}
        for fam, side, kept, new, changed, other in ((down, 0, kept_d, new_d, up_low, up),
                                                     (up, 1, kept_u, new_u, down_high, down)):
            speed, order, other_speed = fam.speed, nd * side, other.speed
            # the lowest rate of r in the part of the other family that changed, and the drops of r
            # there, read once a kept bound needs them: a kept bound whose fall is no faster, with
            # no new drop, still holds
            worst = _UNREAD
            # the closing speeds of the edges that come toward the family's breaks (None: never)
            from_lo = lo_s - speed if lo_s > speed else None
            from_hi = speed - hi_s if hi_s < speed else None
            step = speed * t                  # a break's place is q + step (``kinematics.positions``)
            for n, q in enumerate(fam.breaks):
                # the bound kept holds unless the part of the other family that changed since
                # (beyond ``changed``) has a faster fall of r or a new drop: then it is carried over
                # the change (a line), or held only until the break reaches that part
                low, fall, line = kept.get(q, _UNKNOWN)
                if low is not False and changed is not None:
                    if worst is _UNREAD:
                        worst, dropped = self._changed_ahead(m, pol, side, changed)
                    if dropped < zero or worst < fall:
                        if line is not None:
                            low, fall, line = self._compose(pol, t, fall, line, worst, dropped)
                        else:
                            low = self._cut_back(low, q, speed, changed, other_speed, zero, slack)
                if low is not False and (low is None or (limit is not None and low > limit and not low < t)):
                    new[q] = (low, fall, line)    # it holds, and lies past the horizon: nothing to do now
                    continue
                x = q + step
                # when the break meets an edge that comes toward it (None: never)
                closing = None
                if from_lo is not None:
                    end, closing = t + (x - xl) / from_lo, from_lo
                    if from_hi is not None:
                        when = t + (xh - x) / from_hi
                        if when < end:
                            end, closing = when, from_hi
                elif from_hi is not None:
                    end, closing = t + (xh - x) / from_hi, from_hi
                else:
                    end = None
                if end is not None and end <= t:
                    continue                  # it meets an edge now: its r is that edge's to read
                if low is False or low < t:   # none kept, or one in the past: recompute it
                    table = tables[side] or self._rates_ahead(m, pol, side, tables)
                    r, magnitude, k = fresh[order + n] = self._r_now(m, pol, side, n, q, x, t)
                    fall = table[2][k]
                    floor = r + table[3][k]
                    low = self._bound(pol, t, floor, fall, magnitude)
                    line = (t, floor, magnitude) if floor > 0 else None
                new[q] = (low, fall, line)
                if low is not None and (end is None or low < end) and (limit is None or low <= limit):
                    candidates.append((low, order + n, end, fam, q, closing))
        self._bounds = (new_d, new_u)
        if not candidates:
            return None
        dx = positions(down.breaks, down.speed, t) if down.breaks else []
        ux = positions(up.breaks, up.speed, t) if up.breaks else []
        candidates.sort(key=lambda c: c[0])
        best = None
        gap = up.speed - down.speed                           # closing speed v_u + v
        for low, order, end, fam, q, closing in candidates:
            bound = best[0] if best is not None else limit
            if bound is not None and low > bound:
                break
            side = 0 if fam is down else 1
            rate, jump = (tables[side] or self._rates_ahead(m, pol, side, tables))[:2]
            n = order - nd * side
            r, magnitude, n0 = fresh.get(order) or self._r_now(m, pol, side, n, q, (dx, ux)[side][n], t)
            if side == 0:
                x = dx[n]
                pieces = ((rate[k], t + (x - ux[k - 1]) / gap if k > 0 else None,
                           jump[k - 1] if k > 0 else None) for k in range(n0, -1, -1))
            else:
                x = ux[n]
                pieces = ((rate[k], t + (dx[k] - x) / gap if k < nd else None,
                           jump[k] if k < nd else None) for k in range(n0, nd + 1))
            # the rounding of the time the break meets an edge: that of their gap over their closing speed
            end_doubt = pol.meeting_doubt(x, closing, end) if end is not None else 0
            found = self._zero_along(pol, t, r, pieces, end, bound, magnitude, end_doubt)
            if found is not None and (best is None or found[0] < best[0]
                                      or (found[0] == best[0] and order < best[1])):
                best = (found[0], order, q, fam, found[1], found[2], end, end_doubt)
        if best is None:
            return None
        hit, _, q, fam, how, doubt, end, end_doubt = best
        x = fam.x_of(q, hit)
        precedes = end - end_doubt if how is None and end is not None and slack else None
        return hit, (x if how is None else ("step", x)), doubt, fam.speed, precedes

    @staticmethod
    def _cut_back(low, q, speed, changed, other_speed, zero, slack):
        """A kept bound ``low`` of the break of coordinate q, cut back to the time the break
        reaches the characteristic ``changed`` of the other family (less the rounding of that
        time, ``slack``, in float mode); False (recompute it) when it met it before t = 0. A
        coordinate is the characteristic's place at t = 0."""
        reach = meeting_time(q, speed, changed, other_speed, zero)
        if reach is None:
            return False
        if slack is not None:
            reach -= slack("t", reach)
        return reach if low is None or reach < low else low

    @classmethod
    def _compose(cls, pol, t, fall, line, worst, dropped):
        """A kept bound carried over a change of the other family, without reading r again.

        ``line = (ta, floor, magnitude)`` says that r along the break, less every drop ahead of it
        at ``ta``, was ``floor`` (> 0) then, falling no faster than ``fall``. The change's rates
        ahead are no lower than ``worst`` and its crossings drop r by ``dropped`` (<= 0) in all. So
        r now, less every drop still ahead, is at least ``floor + fall (t - ta) + dropped``, and it
        falls no faster than the lower of ``fall`` and ``worst`` from now on. In float mode the
        floor is lowered by the rounding of r each time it is carried over.
        Returns the new ``(low, fall, line)``; low is False (read r again) when that floor is not
        above 0.
        """
        ta, floor, magnitude = line
        floor = floor + fall * (t - ta) + dropped
        if not pol.exact:
            floor -= pol.r_rounding(magnitude)
        if worst < fall:
            fall = worst
        if not floor > 0:
            return False, fall, None
        return cls._bound(pol, t, floor, fall, magnitude), fall, (t, floor, magnitude)

    def _changed_ahead(self, m, pol, side, changed):
        """``(worst, dropped)``: the lowest rate of r, along the breaks of one family (side 0:
        downhill, 1: uphill), in the part of the other family beyond coordinate ``changed`` that
        changed since the last certificate (``Family.take_changes``), and the sum of the drops of
        r at the crossings of the breaks there (0 when none lowers r). Read as ``_rates_ahead``
        reads them."""
        ro = pol.repose_offset
        zero = m.zero
        if side == 0:                    # below ``changed`` in the uphill family
            up = self.up
            i, j = up.index_left(changed), up.index_right(changed)
            jumps = [up.jump(b) for b in range(j)]
            dropped = sum((d for d in laws.rolling_jumps_down_steps(m, jumps) if d < zero), zero) if jumps else zero
            return min(laws.rolling_rate_on_downhill(m, ro(up.offset(s))) for s in range(i + 1)), dropped
        down = self.down                 # above ``changed`` in the downhill family
        i, j = down.index_right(changed), down.index_left(changed)
        dropped = sum((d for d in (down.jump(b) for b in range(j, len(down.breaks))) if d < zero), zero)
        return min(laws.rolling_rate_on_uphill(m, ro(down.offset(s))) for s in range(i, len(down.segments))), dropped

    def _rates_ahead(self, m, pol, side, tables):
        """The rates of r along the breaks of one family (side 0: downhill, 1: uphill), by the
        segment of the other family a break is in: ``(rates, jumps, fall, drop)``, where ``fall``
        is the lowest rate ahead and ``drop`` the sum of the drops of r ahead. Stored in ``tables``.
        The rates are read off the offsets as the policy reads them: in float mode an offset within
        its rounding of 0 gives no rate at all (r stays as it is along the repose slopes).

        Ahead of a downhill break in uphill segment i lie segments i..0 and the uphill breaks
        i-1..0; ahead of an uphill break in downhill segment j, segments j..nd and breaks j..nd-1.
        """
        zero = m.zero
        ro = pol.repose_offsets
        if side == 0:
            up = self.up
            rate = laws.rolling_rates_on_downhill(m, ro(up.offsets()))
            jump = up.jumps()
            if jump:                                # (no call when there is no break)
                jump = laws.rolling_jumps_down_steps(m, jump)
            ahead = range(1, len(rate))             # from the lowest segment up: segment n, the break below it
            step = -1
        else:
            down = self.down
            rate = laws.rolling_rates_on_uphill(m, ro(down.offsets()))
            jump = down.jumps()
            ahead = range(len(rate) - 2, -1, -1)    # from the highest segment down: segment n, the break above it
            step = 0
        low = rate[0] if side == 0 else rate[-1]
        total = zero
        fall, drop = [low], [total]
        for n in ahead:                         # the lowest rate, the drops so far
            r_n, jump_n = rate[n], jump[n + step]
            if r_n < low:
                low = r_n
            if jump_n < zero:
                total = total + jump_n
            fall.append(low)
            drop.append(total)
        if side:
            fall.reverse()
            drop.reverse()
        tables[side] = out = (rate, jump, fall, drop)
        return out

    def _r_now(self, m, pol, side, n, q, x, t):
        """``(r, magnitude, segment)`` at break n of one family (side 0: downhill, 1: uphill) at x:
        r, the size of its terms (float mode only; 0 in exact mode), and the segment of the other
        family the break is in. h comes from the uphill segment there, R = r + k h from the
        downhill one (at a downhill break, the lower of its two sides)."""
        if side == 0:
            up = self.up
            qu = up.q_of(x, t)
            k = up.index_left(qu)
            h = self.h_on(m, qu, t, k)
            r = laws.rolling_thickness(m, min(self.R_on(m, q, t, n), self.R_on(m, q, t, n + 1)), h)
        else:
            down = self.down
            qd = down.q_of(x, t)
            k = down.index_right(qd)
            h = self.h_on(m, q, t, n)
            r = laws.rolling_thickness(m, self.R_on(m, qd, t, k), h)
        return r, (0 if pol.exact else laws.rolling_magnitude(m, h, t)), k

    @staticmethod
    def _bound(pol, t, floor, fall, magnitude):
        """The earliest time a break's r could reach 0, or None when it cannot.

        ``floor`` is r now less every drop ahead, ``fall`` the lowest rate of r ahead. In float
        mode the bound is lowered by the rounding of a decay time (r is computed from terms of
        size ``magnitude``), so that a zero within rounding of it is still followed.
        """
        if not floor > 0:
            return t
        if not fall < 0:
            return None                                       # r never falls to 0 on this break
        low = t + floor / -fall
        return low - (pol.slack("t", low) + pol.doubt(magnitude, fall, low))

    @staticmethod
    def _zero_along(pol, t, r, pieces, end, bound, magnitude, end_doubt=0):
        """Follow r along one break from time t; return (time, how) of its first zero, or None.

        ``pieces`` yields, for each stretch between crossings, the rate of r, the time of the next
        crossing (None: none before the break leaves) and the jump of r there. ``end`` is when the
        break meets an edge of its zone (a zero then does not count); ``bound`` is the earliest zero
        already found elsewhere (a zero after it does not count). ``how`` is None, or "step" when a
        crossing drops r below 0 at once.
        In float mode a zero within rounding of ``end`` is the edge's own zero, not a detachment
        (``policy.zero_before``: the rounding of r, whose terms have the size ``magnitude``, over
        the rate at which r falls; ``end_doubt``, the rounding of the time the break meets the
        edge, ``policy.meeting_doubt``; and the rounding of times, unless r would reach the edge
        far below its rounding of 0);
        and r that falls from above that rounding to within it at a crossing, and does not rise
        after it, reached 0 there (in exact arithmetic it reaches 0 at the crossing, then stays or
        falls); r within its rounding of 0 all along has not fallen to 0.
        That is r falling at its rate, not a jump of r at the crossing that takes it to 0: in exact
        arithmetic r brought to 0 by a jump and then staying there has no zero. Past its last
        crossing, r that stays within that rounding of 0 until the break meets an edge has no zero
        either: it is the edge's.
        """
        tc = t
        grazed = None                 # float: the doubt of a zero r fell to within rounding at tc
        for rate, nxt, jump in pieces:
            if grazed is not None:
                if not rate > 0 and (end is None or pol.zero_before(tc, end, end_doubt, grazed)):
                    return tc, None, grazed       # tc <= bound: a crossing past it returned above
                grazed = None
            crossing = nxt is not None and (end is None or nxt < end)
            stop = nxt if crossing else end
            hit = decay_time(tc, r, rate)
            if hit is not None and hit < tc:
                # r < 0 already: a state between two events of one instant (a step reaching the
                # wall as r0 drops); now, and the event still to come at this instant re-certifies
                hit = tc
            doubt = pol.doubt(magnitude, rate, hit) if hit is not None else 0
            if hit is not None and (stop is None or hit <= stop) and (
                    end is None or pol.zero_before(hit, end, end_doubt, doubt)):
                if (not crossing and end is not None and not pol.exact
                        and pol.cancelled(r + rate * (end - tc), magnitude)):
                    return None           # r stays within its rounding of 0 until the edge meets it
                return None if bound is not None and hit > bound else (hit, None, doubt)
            if not crossing or (bound is not None and stop > bound):
                return None
            fell = rate < 0 and not pol.exact and not pol.cancelled(r, magnitude)
            r += rate * (stop - tc)
            tc = stop
            if fell and pol.cancelled(r, magnitude):
                grazed = pol.doubt(magnitude, rate, tc)   # r fell to within its rounding of 0
            r += jump
            if pol.negative(r, "r", r):
                return None if bound is not None and tc > bound else (tc, "step", 0)
        return None

    def can_fire(self, state, kind) -> bool:
        """True when an event of ``kind`` is one this zone could fire in its present state."""
        if kind is EventKind.ZONE_FROZEN:
            return True
        if kind is EventKind.DETACHMENT:
            return bool(self.up.breaks or self.down.breaks)
        return kind is EventKind.STEADY_STATE and self.lower.has_steady_state

    # --- firing --------------------------------------------------------------------------------

    def fire(self, state, kind, t):
        """Handle the zone's own event of ``kind`` at t; return the ``Fired`` record."""
        if kind is EventKind.ZONE_FROZEN:
            return self._freeze(state, t)
        if kind is EventKind.DETACHMENT:
            return self._detach(state, t)
        return self.lower.fire(state, kind, t)          # a certificate its lower edge added

    def _detach(self, state, t):
        """r reached 0 inside the zone: split it into a zone with a tail and one with a front (docs/model.md §3.4)."""
        m = state.model
        pol = state.policy
        x = self.split_at
        if isinstance(x, tuple):            # a crossing of a step of h drops r below 0 at once
            x = x[1]
        # Float mode: a place within rounding of a static break is put on it before the split, so
        # that the new tail and the new front stand at one place and neither part keeps a sliver
        # of the other's side (the front would snap onto the break alone, and read the bare ground
        # between the two as the ground ahead). The place is that of the break whose r reached 0,
        # known to its own rounding (``split_rounding``), not to that of lengths: a zero put on a
        # break beyond it reads an r that is not 0 (docs/model.md §3.6).
        # A place that no static mark takes, within that rounding of an uphill break that the split
        # ends there, is put on that break: h is continuous across it, and the two parts, each
        # reading h off the segment on its own side, agree on h only there (off it, the part above
        # would stand below the ground the part below lays by the jump of h_x times the distance:
        # a cliff, where a steep segment of h meets a gentle one).
        if not pol.exact:
            within = self.split_rounding(state, x, t)
            on = state.snap(x, within=within)
            x = on if on != x else state.snap(x, self.ended_uphill_breaks(state, x, t), within)
        qu, qd = self.up.q_of(x, t), self.down.q_of(x, t)
        upper_up = self.up.split(qu, t, state.paths.ended_breaks, pol.slack("x", qu))
        upper_down = self.down.split(qd, t, state.paths.ended_breaks, pol.slack("x", qd))
        old_upper = self.upper
        zero = m.zero
        front = Front(Regime.B, x, t, zero, state.paths.track)
        tail = Tail(Regime.B, x, t, zero, state.paths.track)
        new = state.new_zone(upper_up, upper_down, front, old_upper)
        self.set_upper(tail)
        state.insert_zone_above(self, new)
        _, h, _, _, r_below = self.edge_state(m, -1, t)
        tail.regime = Regime.A if pol.positive(r_below, "r", h) else Regime.B
        touched = tail.settle(state, t)
        r_above = new.edge_state(m, 0, t)[4]
        front.regime = Regime.A if pol.positive(r_above, "r", h) else Regime.B
        gone = ()
        top = front.cliff_top(state, t, x)
        if top is None:
            emitted, more = front.settle(state, t)
        else:                 # on a step of h: the part above stands on the ground laid below
            emitted, more, gone = land_on_ground(state, new, x, t, top, front)
        return Fired(EventKind.DETACHMENT, x, emitted, touched + more + [new, old_upper, self, self.lower],
                     gone=gone)

    def ended_uphill_breaks(self, state, x, t):
        """The places of the uphill breaks that a split at x ends (``Family.split``, within the
        rounding of places in float mode; none in exact mode but a break at x itself)."""
        up = self.up
        lo, hi = _ended_range(state.policy, up, x, t)
        return [up.x_of(up.breaks[i], t) for i in range(lo, hi)]

    def split_rounding(self, state, x, t):
        """Float mode: the rounding of the place x where r reaches 0 at one of the zone's breaks
        (``policy.place_rounding``): that of a point moving at the break's speed, and no more than
        the distance over which r, on the steeper of the two sides the split leaves (the new
        tail's and the new front's), changes by its own rounding."""
        m = state.model
        pol = state.policy
        ro = pol.repose_offset
        (u_lo, u_hi), (d_lo, d_hi) = (_ended_range(pol, fam, x, t) for fam in (self.up, self.down))
        r_x = max(abs(laws.rolling_slope(m, ro(self.up.offset(u)), ro(self.down.offset(d))))
                  for u, d in ((u_lo, d_lo), (u_hi, d_hi)))
        h = self.h_at(m, x, t, u_lo)
        speed = self.split_speed
        if speed is None:                            # a place restored from a checkpoint alone
            speed = max(abs(self.up.speed), abs(self.down.speed))
        return pol.place_rounding(x, speed, t, r_x, state.r_slack(h, t))

    def _freeze(self, state, t):
        """The edges of the zone met: it vanishes, and everything it covered is static (docs/model.md §3.3)."""
        m = state.model
        x = state.snap(self.lower.x(t))
        self.upper.refuse_freezing(state, t)
        h = self.h_at(m, x, t, 0)
        below = state.below(self)
        self.lower.before_freezing(state, t)
        if below is not None:
            state.clip_trail(below.upper, min(self.lower.x0, x))
        for b in (self.lower, self.upper):
            pending = state.commit_trail(b, x, h, t)
            if pending is not None:         # float mode: no next trail will start from a sliver
                state.lay_sliver(x, h, pending)
        self.up.close_all(t)
        self.down.close_all(t)
        above = state.above(self)
        state.remove_zone(self)
        for b in (self.lower, self.upper):
            b.detach_from_zone(state, t)
        touched = [above.lower] if above is not None else []
        emitted = None
        if state.is_wall(self.upper):
            touched.append(state.schedule)            # its next breakpoint may now change nothing
            if state.policy.positive(state.inflow.right(t), "r"):
                # the ground a climbing step laid reached the wall: the pouring starts on it anew
                emitted, born = state.schedule.birth(state, t)
                touched += born
        return Fired(EventKind.ZONE_FROZEN, x, emitted, touched, gone=(self, self.lower, self.upper))
