"""The physics: every characteristic relation and boundary law, as pure functions.

This module is the only place where the physics of docs/model.md is written. The engine calls these
functions and never writes a formula of its own; ``thickflow_events.analytic`` (the paper's closed
forms) is never used here.

Conventions (docs/model.md §1-§2): the domain is x <= 0, grains roll toward -x at speed v, and

    r_t - v r_x = v_u (h_x - theta_f),    h_t = -v_u (h_x - theta_f)      where r > 0.

Two families of characteristics carry the solution through a rolling zone:

- uphill, speed +v_u: ``h = w(x - v_u t) + v_u theta_f t``; w is the uphill invariant;
- downhill, speed -v: ``R = r + k h = u(x + v t) - c t``; u is the downhill invariant;

with ``k = v_u / (v + v_u)`` and ``c = v k theta_f``. Each function takes the model first (any
object with ``v``, ``v_u``, ``theta_f``, ``k`` and ``c``) and works in the model's number type.
"""

from __future__ import annotations

from itertools import repeat
from operator import mul

from .errors import UnsupportedRegimeError
from .numbers import square_root
from .surd import QuadraticSurd
from .events import Regime

__all__ = [
    "coefficients",
    "uphill_speed",
    "downhill_speed",
    "uphill_invariant",
    "downhill_invariant",
    "height_from_invariant",
    "rolling_from_invariants",
    "downhill_value",
    "rolling_thickness",
    "wall_emitted_slope",
    "wall_invariant",
    "front_regime_A_speed",
    "front_regime_A_rate",
    "front_regime_B_speed",
    "front_emitted_slope",
    "front_retreat_speed",
    "frozen_slope",
    "tail_regime_A_speed",
    "tail_regime_A_rate",
    "tail_regime_B_speed",
    "rolling_rate_on_downhill",
    "rolling_rate_on_uphill",
    "rolling_jumps_down_steps",
    "closed_wall_height",
    "edge_flux",
    "front_emitted_deficit",
    "front_deficit_rounding",
    "wall_emitted_excess",
    "front_regime_B_speed_from_excess",
    "speed_ratio",
    "above_repose",
    "relative_slope",
    "static_slope",
    "slope_deficit",
    "slope_from_deficit",
    "slope_from_excess",
    "slope_excess",
    "front_regime",
    "front_advances",
    "rolling_slope",
    "open_edge_emitted_deficit",
    "closed_wall_emitted_deficit",
    "closed_wall_holds",
    "front_speed",
    "tail_regime",
    "tail_speed",
    "rolling_jump_across_step",
    "open_edge_is_steady",
    "cell_period",
    "cell_break_keeps_rolling",
    "height_rate",
    "climbing_step_trail_slope",
    "inflow_mass",
    "layer_width",
    "height_magnitude",
    "rolling_magnitude",
    "first_event_time",
    "above_static_limit",
    "metastable_ground",
    "erodes",
    "front_regime_on_ground",
    "standing_slope",
]


# --- Section 2: the two families -------------------------------------------------------------

def coefficients(v, v_u, theta_f):
    """Return ``(k, c)`` with ``k = v_u / (v + v_u)`` and ``c = v k theta_f`` (docs/model.md §2).

    >>> from fractions import Fraction
    >>> coefficients(Fraction(3, 10), 1, Fraction(1, 2))
    (Fraction(10, 13), Fraction(3, 26))
    """
    k = v_u / (v + v_u)
    return k, v * k * theta_f


def derived_constants(v, v_u, theta_f) -> dict:
    """The constant combinations the laws use, computed once per model.

    ``k``, ``c``, ``k_theta = k theta_f`` (the slope R_x that separates advance from retreat),
    ``vu_theta = v_u theta_f`` and ``wall_gain = k v_u / v`` (docs/model.md §2, §3.1, §3.2).
    """
    k, c = coefficients(v, v_u, theta_f)
    return {"k": k, "c": c, "k_theta": k * theta_f, "vu_theta": v_u * theta_f, "wall_gain": k * v_u / v}


def uphill_speed(model):
    """Speed of the uphill characteristics and of every break of h: ``+v_u`` (docs/model.md §2)."""
    return model.v_u


def downhill_speed(model):
    """Speed of the downhill characteristics and of a break of r alone: ``-v`` (docs/model.md §2)."""
    return -model.v


def uphill_invariant(model, h, t):
    """The value ``w = h - v_u theta_f t`` carried unchanged along an uphill line (docs/model.md §2)."""
    return h - model.vu_theta * t


def downhill_invariant(model, r, h, t):
    """The value ``u = r + k h + c t`` carried unchanged along a downhill line (docs/model.md §2)."""
    return r + model.k * h + model.c * t


def height_from_invariant(model, w, t):
    """Static height from the uphill invariant: ``h = w + v_u theta_f t`` (docs/model.md §2)."""
    return w + model.vu_theta * t


def downhill_value(model, u, t):
    """``R = r + k h`` from the downhill invariant: ``R = u - c t`` (docs/model.md §2)."""
    return u - model.c * t


def rolling_thickness(model, R, h):
    """``r = R - k h``; being linear, it also turns slopes ``(R_x, h_x)`` into ``r_x`` (docs/model.md §2)."""
    return R - model.k * h


def rolling_from_invariants(model, u, h, t):
    """Rolling thickness from the downhill invariant and the height: ``r = u - c t - k h``."""
    return rolling_thickness(model, downhill_value(model, u, t), h)


# --- Section 3.1: the inflow wall at x = 0 ------------------------------------------------------

def wall_emitted_slope(model, h_x, dr0_dt):
    """Downhill slope the inflow wall emits (docs/model.md §3.1).

    ``R_x = k theta_f + (k v_u / v)(theta_f - h_x) + r0'(t) / v``, where h_x is the uphill slope
    arriving at the wall. It follows from r(0, t) = r0(t) and the downhill law R_t - v R_x = -c.
    This is ``wall_emitted_excess`` (the form the engine uses) written in slopes.
    """
    return slope_from_excess(model, wall_emitted_excess(model, slope_deficit(model, h_x), dr0_dt))


def wall_invariant(model, r0, h_wall, t):
    """Downhill invariant the wall emits: u = r0(t) + k h(0, t) + c t (docs/model.md §3.1)."""
    return downhill_invariant(model, r0, h_wall, t)


# --- Section 3.2: the front, with a static profile g ahead (slope g' <= theta_f) ----------------

def front_regime_A_speed(model):
    """A front in regime A (r jumps from r- > 0 to 0) moves at ``s = -v`` (docs/model.md §3.2)."""
    return -model.v


def front_regime_A_rate(model, g_slope):
    """Rate of the jump r- behind a regime-A front: ``d r-/dt = -v k (theta_f - g')`` (docs/model.md §3.2)."""
    return -model.c + model.v * model.k * g_slope


def front_regime_B_speed(model, R_x, g_slope):
    """Speed of an advancing regime-B front: ``s = v (k theta_f - R_x) / (R_x - k g')`` (docs/model.md §3.2).

    Right after the A -> B switch of the paper's problem, ``R_x = k theta_f (1 + k)`` on a flat
    floor and the front moves at ``-v v_u / (v + 2 v_u)``:

    >>> from fractions import Fraction
    >>> from thickflow_events import ThickFlow
    >>> m = ThickFlow(Fraction(3, 10), 1, Fraction(1, 2))
    >>> front_regime_B_speed(m, m.k * m.theta_f * (1 + m.k), 0)
    Fraction(-3, 23)

    The law holds for ``R_x > k theta_f``, where it gives a speed in (-v, 0), or exactly -v over a
    critical slope ``g' = theta_f``; anything else raises ``UnsupportedRegimeError``. This is
    ``front_regime_B_speed_from_excess`` (the form the engine uses) written in slopes.
    """
    return front_regime_B_speed_from_excess(model, R_x - model.k_theta, g_slope)


def front_emitted_slope(model, s, g_slope):
    """Uphill slope an advancing front emits: ``h_x = (v_u theta_f - s g') / (v_u - s)`` (docs/model.md §3.2).

    It follows from h being continuous at the front, for both advancing regimes. This is
    ``front_emitted_deficit`` (the form the engine uses) written in slopes.
    """
    return slope_from_deficit(model, front_emitted_deficit(model, s, g_slope))


def front_retreat_speed(model, deficit, r_x):
    """Speed of a retreating regime-B front: ``s = -v + v_u (theta_f - h_x) / r_x`` (docs/model.md §3.2, derived).

    ``deficit = theta_f - h_x`` and ``r_x`` are the zone's just uphill of the front. The zone dies
    from its lower end; the law needs ``r_x > 0`` and gives ``s >= v_u`` (``= v_u`` exactly when
    ``R_x = k theta_f``).
    """
    law = "retreating front, regime B (docs/model.md §3.2)"
    if not r_x > 0:
        raise UnsupportedRegimeError(law=law, detail=f"r_x = {r_x} <= 0 just uphill of the front")
    s = -model.v + model.v_u * deficit / r_x
    if s < model.v_u:
        if s < model.v_u - _slack(model, model.v_u):
            raise UnsupportedRegimeError(law=law, detail=f"speed s = {s} below v_u = {model.v_u}")
        s = model.v_u                             # rounding, at R_x = k theta_f
    return s


def frozen_slope(model, h_x, s):
    """Slope of the surface a boundary moving at s leaves static: ``h_x + h_t / s`` (docs/model.md §3.2, §3.3).

    ``h_t = -v_u (h_x - theta_f)`` is the zone's deposition rate at the boundary.
    """
    return h_x - model.v_u * (h_x - model.theta_f) / s


def tail_regime_A_speed(model):
    """A tail in regime A (r jumps from r- > 0 below to 0 above) moves at ``s = -v`` (docs/model.md §3.3)."""
    return -model.v


def tail_regime_A_rate(model, deficit):
    """Rate of the jump below a regime-A tail: ``d r-/dt = -v_u (theta_f - h_x)`` (docs/model.md §3.3)."""
    return -model.v_u * deficit


def tail_regime_B_speed(model, deficit, r_x):
    """Speed of a regime-B tail: ``s = -v + v_u (theta_f - h_x) / r_x`` with ``r_x < 0`` (docs/model.md §3.3).

    ``deficit = theta_f - h_x``. The result is below -v (the tail outruns the grains) while
    h_x < theta_f.
    """
    law = "tail, regime B (docs/model.md §3.3)"
    if not r_x < 0:
        raise UnsupportedRegimeError(law=law, detail=f"r_x = {r_x} >= 0 just below the tail")
    s = -model.v + model.v_u * deficit / r_x
    if s > -model.v:
        if s > 0:
            raise UnsupportedRegimeError(
                law="tail, uphill avalanche (docs/model.md §3.3, §3.7)",
                detail=f"speed s = {s} above -v = {-model.v} and positive: the tail would climb into the "
                       f"static ground above it, which needs a rule for setting static grains in motion "
                       f"that the model lacks")
        if s > -model.v + _slack(model, model.v):
            raise UnsupportedRegimeError(law=law, detail=f"speed s = {s} above -v = {-model.v}")
        s = -model.v                              # rounding, at h_x = theta_f
    return s


def rolling_rate_on_downhill(model, deficit):
    """Along a downhill line, ``dr/dt = v_u (h_x - theta_f) = -v_u deficit`` (docs/model.md §2)."""
    return -model.v_u * deficit


def rolling_rate_on_uphill(model, excess):
    """Along an uphill line, ``dr/dt = (v + v_u)(R_x - k theta_f) = (v + v_u) excess`` (docs/model.md §2)."""
    return (model.v + model.v_u) * excess


def rolling_rates_on_downhill(model, deficits) -> list:
    """``rolling_rate_on_downhill`` of each deficit, as a list (one call for a whole family): the
    law is linear in the deficit, so its rate per unit deficit, read off the law, times each."""
    return list(map(mul, repeat(rolling_rate_on_downhill(model, 1)), deficits))


def rolling_rates_on_uphill(model, excesses) -> list:
    """``rolling_rate_on_uphill`` of each excess, as a list (one call for a whole family): the
    law is linear in the excess, so its rate per unit excess, read off the law, times each."""
    return list(map(mul, repeat(rolling_rate_on_uphill(model, 1)), excesses))


# --- The same laws in deficit form, for long float runs -------------------------------------------
# Late in a run h_x -> theta_f and R_x -> k theta_f; the differences carry the physics. Written in
# the differences, the laws above lose nothing to cancellation in floats (and are identical in
# exact arithmetic).

def front_emitted_deficit(model, s, g_slope):
    """``theta_f - h_x`` for the slope an advancing front emits: ``-s (theta_f - g') / (v_u - s)`` (docs/model.md §3.2)."""
    return -s * (model.theta_f - g_slope) / (model.v_u - s)


def front_deficit_rounding(model, s, g_rounding):
    """The rounding of ``front_emitted_deficit`` when the static slope g' is known to ``g_rounding``
    (read off two heights, ``policy.slope_rounding``): ``|s| g_rounding / (v_u - s)``. It bounds the
    change of the deficit with g' at the front's speed s in regime A (s = -v) and in regime B too,
    where s itself follows g' (docs/model.md §3.2). 0 when the slope is a law's (0 in exact mode)."""
    return abs(s) * g_rounding / (model.v_u - s) if g_rounding else g_rounding


def wall_emitted_excess(model, deficit, dr0_dt):
    """``R_x - k theta_f`` at the wall, from the arriving ``theta_f - h_x``: ``(k v_u / v) deficit + r0'/v`` (docs/model.md §3.1)."""
    E = model.wall_gain * deficit
    return E + dr0_dt / model.v if dr0_dt else E


def speed_ratio(model):
    """``v / v_u``: the one dimensionless ratio of the speeds, which sets the shape of the solution."""
    return model.v / model.v_u


def relative_slope(model, slope):
    """``slope / theta_f``: a slope in units of the repose slope (the paper's Fig. 3)."""
    return slope / model.theta_f


def above_repose(model, slope):
    """``slope - theta_f``: how far a static slope lies above the repose slope (> 0 cannot stand)."""
    return slope - model.theta_f


def static_slope(model, g_slope, rounding=0, above=None):
    """A static slope as the laws read it. A pile cannot stand steeper than theta_f, and a critical
    one lies exactly at it: in float mode a slope within rounding of theta_f (or above it by no more
    than the laws' allowance, or than ``above``, the rounding of a slope read off two heights close
    together) is theta_f itself, so that a critical pile emits exactly what the laws say over it,
    with no spurious deficit for the wall to amplify. Below theta_f the allowance is that of the
    regime threshold (``policy.threshold``), or ``rounding`` when it is larger: a slope read off
    two heights is known no better than that on either side (a critical trail written into the
    ground reads a little below theta_f as often as above it).

    ``above`` (``rounding`` when not given) may be the wider rounding of heights computed from
    larger terms (``height_magnitude``): no slope of the ground lies above theta_f, so a reading
    above it is rounding up to that, while below it a genuine slope is kept."""
    theta = model.theta_f
    slack = _slack(model, theta)
    below = model.policy.threshold(theta)
    if above is None:
        above = rounding
    if g_slope > theta - (rounding if rounding > below else below) and not g_slope > theta + (
            above if above > slack else slack):
        return theta
    return g_slope


def slope_deficit(model, h_x):
    """``theta_f - h_x``: how far an uphill slope lies below repose."""
    return model.theta_f - h_x


def slope_from_deficit(model, deficit):
    """The uphill slope ``h_x = theta_f - deficit``."""
    return model.theta_f - deficit


def slope_excess(model, R_x):
    """``R_x - k theta_f``: how far a downhill slope lies from the one that separates advance from retreat."""
    return R_x - model.k_theta


def slope_from_excess(model, excess):
    """The downhill slope ``R_x = k theta_f + excess``."""
    return model.k_theta + excess


def ramp_birth_front_speed(model, a, g_slope):
    """Speed of the front of a zone born at the wall by an inflow that ramps up from 0, ``r0 = a (t - t0)``,
    onto static ground of slope ``g' <= theta_f`` (docs/model.md §3.3).

    Nothing is scaled in the problem but time, so the zone is self-similar: the front leaves the
    wall at a constant speed s in regime B (r = 0 there), h and r are linear in x and t inside.
    With ``G = theta_f - g'``, the front's emitted deficit ``D = -s G / (v_u - s)``, the wall's
    ``r = a (t - t0)`` and ``r_t - v r_x = -v_u D`` give ``r_x = (a + v_u D) / v``, and ``r = 0``
    at ``x = s (t - t0)`` closes the system:

        (a + v_u G) s^2 - a (v_u - v) s - a v v_u = 0,

    whose roots have the product ``-a v v_u / (a + v_u G) < 0``: s is the negative one, in
    [-v, 0) (-v exactly over a critical slope, G = 0). In exact mode an irrational root is an exact
    ``QuadraticSurd`` of Q(sqrt(discriminant)), and the run goes on in that field.
    """
    G = model.theta_f - g_slope
    if metastable_ground(model, g_slope):
        raise UnsupportedRegimeError(
            law="birth of a zone at the wall by a ramp from 0 (docs/model.md §3.3, §3.7)",
            detail=f"the ground at the wall has slope {g_slope} > theta_f = {model.theta_f}: the front is "
                   f"born in regime A there (laws.front_regime_on_ground), not by this law")
    A = a + model.v_u * G
    B = a * (model.v_u - model.v)
    disc = B * B + 4 * A * a * model.v * model.v_u
    if isinstance(disc, QuadraticSurd):
        raise UnsupportedRegimeError(
            law="birth of a zone at the wall by a ramp from 0 (docs/model.md §3.3)",
            detail=f"the front's speed needs the square root of {disc}, itself a number with a square "
                   f"root: an exact run holds one square root; run this scenario in float mode")
    root = square_root(disc)
    if root is None:                              # exact, irrational: a number of Q(sqrt(disc))
        root = QuadraticSurd.root(disc)
    s = (B - root) / (2 * A)
    if s < -model.v:
        s = -model.v                              # rounding, over a critical slope
    return s


def front_regime_B_speed_from_excess(model, excess, g_slope):
    """Advancing regime-B speed from ``E = R_x - k theta_f > 0``: ``s = -v E / (E + k (theta_f - g'))`` (docs/model.md §3.2).

    The same law as ``front_regime_B_speed``, written in the excess E, which keeps its precision in
    floats however small it is. The speed lies in (-v, 0), or is exactly -v over a critical slope.
    """
    law = "advancing front, regime B (docs/model.md §3.2)"
    v = model.v
    if not excess > 0:
        raise UnsupportedRegimeError(law=law, detail=f"R_x - k theta_f = {excess} <= 0")
    s = -v * excess / (excess + model.k * (model.theta_f - g_slope))
    if s < -v:
        if s < -v - _slack(model, v):
            raise UnsupportedRegimeError(law=law, detail=f"speed s = {s} outside [-v, 0)")
        s = -v                                    # rounding, over a critical slope
    return s


# --- Section 3.5: the far boundary at x = -L ----------------------------------------------------

def edge_flux(model, r):
    """The flux of grains over an open edge: ``v r`` (docs/model.md §3.5)."""
    return model.v * r


def height_rate(model, deficit):
    """``h_t = v_u (theta_f - h_x)`` where grains roll, at a place that stands still (docs/model.md §1)."""
    return model.v_u * deficit


def climbing_step_trail_slope(model, excess):
    """Slope of the ground a lower edge that carries a step of h lays as it climbs at v_u:
    ``theta_f + (v + v_u)^2 (R_x - k theta_f) / v_u^2`` (the ground is R/k there; docs/model.md §3.2).
    It is at most theta_f while ``excess = R_x - k theta_f <= 0``."""
    return model.theta_f + (model.v + model.v_u) ** 2 * excess / model.v_u ** 2


def closed_wall_height(model, R):
    """At a closed wall r = 0, so ``h = R / k`` there (docs/model.md §3.5)."""
    return R / model.k


# --- Regime transitions (docs/model.md §3.2, §3.3) -------------------------------------------------------

def front_regime(model, regime, r_minus, excess, r_slack):
    """The regime of a front once what arrived has been absorbed (docs/model.md §3.2).

    ``r_minus`` is r just uphill of the front, ``excess = R_x - k theta_f`` of the arriving
    downhill slope and ``r_slack`` the rounding allowance of r (0 in exact mode). A regime-B or
    retreating front that receives a downhill jump (r- > 0) turns to regime A; otherwise regime A
    stays A, and a continuous front advances in regime B while ``R_x > k theta_f`` and retreats
    otherwise.
    """
    if regime is not Regime.A:
        if r_minus > r_slack:
            return Regime.A
        if r_minus < -r_slack:
            raise UnsupportedRegimeError(law="front (docs/model.md §3.2)", detail=f"r = {r_minus} < 0 arrived at the front")
        return Regime.B if front_advances(model, excess) else Regime.RETREAT
    return Regime.A


def front_advances(model, excess) -> bool:
    """A continuous front advances when the arriving ``R_x - k theta_f > 0`` (beyond rounding) (docs/model.md §3.2)."""
    return excess > model.policy.threshold(model.k_theta)


def front_speed(model, regime, deficit, excess, g_slope):
    """A front's speed in its regime (docs/model.md §3.2): -v in A, the regime-B law, or the retreat law.

    ``deficit = theta_f - h_x`` and ``excess = R_x - k theta_f`` are the zone's just uphill of the
    front, ``g_slope`` the static slope ahead of it.
    """
    if regime is Regime.A:
        return front_regime_A_speed(model)
    if regime is Regime.B:
        return front_regime_B_speed_from_excess(model, excess, g_slope)
    return front_retreat_speed(model, deficit, rolling_slope(model, deficit, excess))


def rolling_slope(model, deficit, excess):
    """``r_x = R_x - k h_x = (R_x - k theta_f) + k (theta_f - h_x)``, in the deficit form (docs/model.md §2)."""
    return excess + model.k * deficit


def empty_stretch_heights(model, h_low, h_high):
    """The static heights at the ends of a stretch where r = 0 all along, at an edge of a zone: nothing
    rolls there, so nothing deposits or erodes, and the stretch keeps the heights it has (docs/model.md §3.3)."""
    return h_low, h_high


def rolling_slope_magnitude(model, deficit, excess):
    """The size of the terms of ``r_x = (R_x - k theta_f) + k (theta_f - h_x)``, which sets its rounding in floats."""
    return abs(excess) + abs(model.k * deficit)


def tail_regime(regime, r_minus, r_slack, erodes=False):
    """The regime of a tail once what arrived has been absorbed (docs/model.md §3.3, §3.7).

    A regime-B tail that overtook a jump (r- > 0 below it) turns to A; a regime-A tail whose jump
    is gone (r- <= 0) turns to B. ``erodes``: the zone's slope at the tail lies above repose
    (``laws.erodes``), so r below the tail grows along the downhill lines: a tail with r- = 0
    there is in regime A, its jump growing from 0 (docs/model.md §3.7).
    """
    if regime is Regime.B and (r_minus > r_slack or (erodes and not r_minus < -r_slack)):
        return Regime.A
    if regime is Regime.A and not r_minus > r_slack and not erodes:
        return Regime.B
    return regime


def tail_speed(model, regime, deficit, excess):
    """A tail's speed in its regime (docs/model.md §3.3): -v in A, the regime-B law otherwise."""
    if regime is Regime.A:
        return tail_regime_A_speed(model)
    return tail_regime_B_speed(model, deficit, rolling_slope(model, deficit, excess))


def rolling_jump_across_step(model, h_jump):
    """The jump of r carried by a jump [h] of the uphill family at fixed R: ``[r] = -k [h]`` (docs/model.md §2)."""
    return -model.k * h_jump


def rolling_jumps_down_steps(model, h_jumps) -> list:
    """The jump of r along a downhill line as it crosses each uphill break of ``h_jumps`` (the jumps
    [h] of h across them, right minus left): it crosses from right to left, so R fixed gives
    ``k [h]`` (``rolling_jump_across_step`` of -[h])."""
    return list(map(mul, repeat(model.k), h_jumps))


def open_edge_is_steady(model, deficit, excess, inflow_slope) -> bool:
    """The open-edge pile is in its steady state when the whole zone carries the uphill slope
    theta_f (no deficit) and the downhill slope the wall emits for it under a constant inflow
    (no excess) (docs/model.md §3.5)."""
    return inflow_slope == 0 and deficit == open_edge_emitted_deficit(model) and excess == wall_emitted_excess(
        model, deficit, inflow_slope)


def open_edge_emitted_deficit(model):
    """The open edge emits h_x = theta_f exactly: no deficit (docs/model.md §3.5)."""
    return model.zero


def closed_wall_emitted_deficit(model, excess):
    """``theta_f - h_x`` of the slope a closed wall emits: ``v (R_x - k theta_f) / (k v_u)`` (docs/model.md §3.5)."""
    return model.v * excess / (model.k * model.v_u)


def closed_wall_holds(model, excess) -> bool:
    """The closed-wall law holds while ``R_x - k theta_f >= 0`` (within rounding) (docs/model.md §3.5)."""
    return excess >= -model.policy.threshold(model.k_theta)


def cell_break_keeps_rolling(model, r_jump, r0, rounding=0) -> bool:
    """True when r stays above 0 along the one break in flight in a closed cell, from the wall it
    leaves to the wall it reaches (where it may fall to 0): ``0 <= [r] < r0``, with ``[r]`` the
    jump of r across the break (its upper side less its lower) and r0 the constant inflow; in
    float mode, beyond ``rounding`` (that of r) from both ends of that range.

    r is linear along the break at one rate on both sides (docs/model.md §2). On the side of the
    inflow wall r = r0, on that of the closed wall r = 0 (§3.5), and the jump is carried unchanged:
    the break's two sides run from r0 - [r] and r0 (a downhill break) to 0 and [r], or from 0 and
    [r] (an uphill one) to r0 - [r] and r0. The lower side decides."""
    if not rounding:
        return model.zero <= r_jump < r0
    return rounding <= r_jump < r0 - rounding


def cell_period(model, L):
    """The period of a closed cell of length L once one zone spans it: ``P = L/v + L/v_u`` (docs/model.md §3.5)."""
    return L / model.v + L / model.v_u


def inflow_mass(model, r0_integral):
    """The mass fed through the wall: v times the integral of r0 (docs/model.md §1)."""
    return model.v * r0_integral


def height_magnitude(model, h, t):
    """The size of the terms of ``h = w + v_u theta_f t``, which sets the rounding of a height that
    a zone computed by time t, in floats: ``|h| + |v_u theta_f t|``."""
    return abs(h) + abs(model.vu_theta * t)


def rolling_magnitude(model, h, t):
    """The size of the terms of ``r = u - c t - k h``, which sets the rounding of r in floats: ``|k h| + |c t|``."""
    return abs(model.k * h) + abs(model.c * t)


def layer_width(model, r0):
    """The layer width ``lambda = (v + v_u) r0 / (v_u theta_f)`` (docs/model.md §4): the problem's length scale."""
    return (model.v + model.v_u) * r0 / (model.v_u * model.theta_f)


def first_event_time(model, r0):
    """``t_1 = (v + v_u) r0 / (v v_u theta_f)`` (docs/model.md §4): the problem's time scale."""
    return layer_width(model, r0) / model.v


# --- Section 3.7: metastable ground (static slopes in (theta_f, theta_max]) ---------------------------

def above_static_limit(model, slope):
    """``slope - theta_max``: how far a static slope lies above the steepest one that can stand
    (> 0 cannot stand; docs/model.md §3.7)."""
    return slope - model.theta_max


def metastable_ground(model, g_slope) -> bool:
    """True when the static slope ahead of a front is metastable, ``theta_f < g' <= theta_max`` (beyond
    rounding above theta_f, within it of theta_max): grains that reach it erode it (docs/model.md
    §3.7). Never with ``theta_max = theta_f``, and never for a steeper slope, which no static pile
    has (in float mode, a sliver of a cliff)."""
    if not model.theta_max > model.theta_f:
        return False
    return (g_slope > model.theta_f + model.policy.threshold(model.theta_f)
            and not g_slope > model.theta_max + _slack(model, model.theta_max))


def erodes(model, deficit) -> bool:
    """True when a zone's slope lies above repose (``theta_f - h_x < 0`` beyond rounding) in a model
    with metastable ground: r grows along the downhill lines there, at ``-v_u (theta_f - h_x)``
    (docs/model.md §2, §3.7). With ``theta_max = theta_f`` no zone slope lies above repose but by
    rounding, and this is never True."""
    return model.theta_max > model.theta_f and deficit < -model.policy.threshold(model.theta_f)


def front_regime_on_ground(model, regime, g_slope):
    """The regime of a front over static ground of slope g' (docs/model.md §3.7).

    An advancing regime-B front that reaches metastable ground (g' > theta_f) turns to regime A:
    r- = 0 there, but the regime-B speed ``-v E / (E + k (theta_f - g'))`` would be faster than
    the grains themselves, and just behind the front r grows along the downhill lines at
    ``d r-/dt = v k (g' - theta_f) > 0``. Any other regime is kept.
    """
    if regime is Regime.B and metastable_ground(model, g_slope):
        return Regime.A
    return regime


def standing_slope(model, slope, where, x=None):
    """A slope that a boundary lays as static ground, refused when it is steeper than theta_max
    (docs/model.md §3.7): such ground cannot stand, and the laws have no rule for its collapse.

    With ``theta_max = theta_f`` the laws of §3 never lay a slope above theta_f, and the slope is
    returned as it is.
    """
    if model.theta_max > model.theta_f and model.policy.positive(above_static_limit(model, slope), "slope",
                                                                  model.theta_max):
        raise UnsupportedRegimeError(
            law=f"{where}, static ground laid above theta_max (docs/model.md §3.7)", x=x,
            detail=f"the ground left static has slope {slope} > theta_max = {model.theta_max} "
                   f"(theta_f = {model.theta_f}); it cannot stand, and the model has no law for its collapse")
    return slope


def _slack(model, scale):
    """Rounding allowance in a comparison of speeds or slopes, from the model's number policy."""
    return model.policy.relative(scale)
