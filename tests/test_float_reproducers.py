"""Float runs that once parted from the exact run, each replayed whole (``tests/fuzzgen.py``).

Each seed is a scenario the differential fuzz found (``python benchmarks/fuzz.py --seeds N``
replays it): the exact run reaches its horizon or event cap, and the float run used to refuse or
stall. Each must now complete, with profiles within 1e-9 relative L1 of the exact ones.
A unit test beside each one pins the rule that fixed it, with a control that the rule is not
applied where it does not hold.
"""

import types
from fractions import Fraction as F

import pytest

import thickflow_events as tfe
from thickflow_events import laws
from thickflow_events.boundaries import ClimbingStep
from thickflow_events.events import Regime
from thickflow_events.policy import FloatPolicy
from thickflow_events.state import RunState
from thickflow_events.static import StaticProfile
from thickflow_events.zone import Zone

import fuzzgen

REPRODUCERS = {
    # a front reached a closed wall, which reflected a step of h; a downhill break crossing the
    # step had its r brought to 0 by the jump there, then stayed at 0 (the cell's r = 0 by its
    # wall). In floats that read as r falling to 0 at the crossing: a detachment exact runs do
    # not have, and 1.3 time units later the float run was refused
    716723207: "a jump of r to 0 at a crossing",
    # a zone detached at the front of a closed cell, where r = 0 all along: the tail found the
    # stretch below it empty in exact arithmetic, but in floats its offsets were 3e-18 and 3e-17
    # instead of 0, and it read a rising r and a regime-B speed of 0
    716725154: "offsets within rounding of the repose slopes",
    # the same offsets gave a new downhill break at the wall a rate of -6e-17 where r was -1e-14,
    # both 0 in exact arithmetic: a detachment at the wall; later a break whose r a jump brought
    # to -1e-14 fell by 5e-15 before meeting the closed wall: a detachment 0.013 from it
    716727050: "r within rounding of 0 until the edge",
    # r on a downhill break falls to 0 exactly at its crossing of an uphill break, and stays
    # there (a closed cell draining at its foot); in floats the zero came one rounding past the
    # crossing and was lost, and the float run later detached at another place
    900000307: "r falls to 0 at a crossing",
    # a downhill break reaches a regime-B front as its r reaches 0 (the front's own zero); after
    # 10^4 time units r's rounding had grown past 450 ulps of its terms, and the float run
    # detached 1e-8 ahead of the front
    900000489: "the front's own zero, late in a run",
    # a tail's trail was written up to the front of the zone above, 1 ulp above it: a sliver of
    # ground the front then met again and again at one instant
    900006535: "a trail sliver of one ulp",
    # the same, 1.6e-11 wide: the front read the sliver's slope, rounded above theta_f
    900006932: "a trail sliver within rounding",
    # a front met a stretch of ground 1e-7 wide between two heights of 10: its slope, read off
    # them, lay 6e-6 of itself above theta_f (their rounding), and the regime-B law refused it
    900006228: "the slope of a narrow stretch, within its rounding of theta_f",
    # a critical trail (slope theta_f = 2, exactly, by its law) written into the ground read 2.9e-11
    # below theta_f off its two heights of 13, 0.054 apart (their rounding allows 4.8e-10): the
    # front emitted D = 2.9e-14 for 0, the wall (gain k v_u / v = 999) made it E = 2.9e-11, and a
    # front that retreats in exact arithmetic (E = 0) advanced at -1.4e-13; the float run
    # detached where the exact one does not, and was refused 80 events on (speed below -v)
    716827487: "a slope read off two heights a rounding below theta_f",
    # a thin wedge of rolling grains late in a run (v/v_u = 1000, t = 38,361): r = 6.3e-8 on a
    # downhill break, 9e-13 of its terms (|c t| + |k h| = 6.7e4), read as 0 but for rounding; the
    # float run detached and froze the wedge where the exact run has a downhill_at_front, and
    # its profiles ended 7.9e-9 off the exact ones. Five more seeds did the same (1e-9 to 2.6e-9)
    716825979: "a thin wedge of rolling grains is not r = 0",
    716822587: "a thin wedge of rolling grains is not r = 0 (three times)",
    716823737: "a thin wedge of rolling grains is not r = 0 (four times)",
    # a ground slope read a rounding below theta_f (the rule of 716827487) gave the float run
    # eleven events more than the exact one, and profiles 4.6e-9 off
    716825860: "a slope read off two heights a rounding below theta_f, in a closed cell",
    # a regime-A front reaches a static break as its r- reaches 0: one instant in exact
    # arithmetic. In floats the zero, known only to 2.5e-8, came 7.5e-11 early; the front was
    # put on the break, 1.5e-11 away, and read r- there across a slope of r of 108: -1.6e-9
    716822665: "r- reaches 0 as a front reaches a break",
    1802000244: "r- reaches 0 as a front reaches a break (a critical pile, an open edge)",
    716724413: "r- reaches 0 as a front reaches a break (theta_f = 1/300)",
    # a regime-B front moving at -5.5e-8 had just left a static break, 5.9e-11 behind it; within
    # the rounding of lengths (6e-11), it was put back on it, though a point that slow is known to
    # 1e-12: the breaks it emitted lay 6e-11 off, a break's r read 1.6e-9 low, and the float run
    # detached where the exact run does not
    716722792: "a slow front put back on the break it left",
    # a front 7.8e-12 from the start of the trail of the tail below it, where r_x = 5333: put on
    # it, the front read r- = -4.2e-8, 20 times r's rounding
    716823014: "a front put on a break across a steep r",
    # a regime-A front reached a static break 2.4e-10 before its r- reached 0, two events in
    # exact arithmetic, taken as one at the later time in floats (within the rounding of time,
    # 1e-8, but r- fell by 1e-8 in it); and a slope read off heights 1.8e-5 apart came 2e-9 off
    # the one the front had read there (their rounding allows 8.5e-7): a new slope, read at once
    3000000112: "a break just before r- reaches 0; a slope within the rounding of its reading",
    # a front reached the start of the trail of the tail below it, 4.6e-12 below a static break
    # (one place in exact arithmetic); put on the first mark within rounding, the break it had
    # left, it met the trail's start again and again at one instant
    716825702: "a front put on the nearest of two marks within rounding",
    716725038: "a front put on the nearest of two marks within rounding (1,700 events for 400)",
    # an uphill break just emitted by a closed wall, where r = 0, carried r = 1e-14 "falling" at
    # -4e-15 (both 0 in exact arithmetic) to a crossing: taken for r falling to 0 there, a
    # detachment whose new tail would have climbed (refused as an uphill avalanche)
    1805000188: "r within its rounding of 0 all along has not fallen to 0",
    # a downhill break met a regime-B tail moving at -v - 2.45e-8, at the instant the tail met
    # the front below it (the zone froze): the float meeting time came 1.1e-5 early, ten times
    # the rounding of time, and the zone froze then; the run was refused 11 events on
    716725741: "a meeting of two points moving almost together",
    # a zone detached from one whose lower part stood at repose with r = 0 (it froze at that
    # instant in exact arithmetic); in floats the new tail read D = -2.5e-15 and r_x = -8.4e-18
    # below it, a rise of r of 1.2e-14 over the stretch, and the regime-B law gave a speed of 0
    3100000381: "r within rounding of 0 all along the stretch below a tail",
    # a tail stood 1 ulp below a static break when the stretch below it was found empty: the
    # ground written up to the tail left a piece 2.2e-16 wide, which a front then met again and
    # again at one instant (time could not move on by 3.7e-16)
    3300000696: "no piece of ground narrower than rounding where a stretch empties",
    # r reached 0 on a reflected step that had left the foot of a cliff 2.1e-10 before, climbing
    # at v_u; within the rounding of lengths (1.2e-9) the split was put back on the cliff, though
    # the step's place is known to 5.6e-11 there (r_x = -25): the new tail read r = 5.2e-9, four
    # times r's rounding, as a regime-A jump, the part above lost the step, and 14 events on a
    # step of h reached that tail with a jump of r larger than its r-
    3300000794: "a detachment on a step put back on the cliff it left",
    # a small zone (0.0011 wide, h = 0.24) detached low on a pile 30.8 tall: its regime-A tail
    # read r- = 2.0e-9 (known to 2e-15; r's rounding, 1e-12 of its terms of 1.59, is 1.6e-12) and
    # took it for 0 within r_slack = 3.1e-9, whose floor is the pile's height: the tail turned to
    # B and the zone froze at once, 0.0147 before the exact run. And two uphill breaks reached a
    # tail 4.6e-9 apart: the 3.45e-10 of trail between was not written, which left the ground
    # under it, a cliff 0.405 lower, as a pit the laws never lay; a front fell into it, and the
    # float run was refused 8 events on (an event before the current time)
    716824144: "a regime-A tail's genuine jump below r_slack; a trail sliver over a cliff",
    # a front at a cliff emitted a step of h, on which r falls to 0 1.18e-8 before the step meets
    # the regime-B tail above (exact: a detachment, then the sliver between freezes). In floats
    # the zero lay within the rounding of time (1.24e-8 at t = 124) of that meeting, and was read
    # as the tail's own, though the meeting is known to 9.3e-12 and the zero to 6.5e-11; and the
    # queue took the two as one instant, the tail's event first: the step reached the tail with r
    # below it at -1.9e-8
    716722538: "a zero just before a break meets an edge, beyond both their roundings",
    # the same 3.3e-7 before the meeting at t = 272,255 (time's rounding 2.7e-5; the meeting is
    # known to 5.3e-9, the zero to 6.8e-11)
    1805000555: "a zero just before a break meets an edge, beyond both their roundings (late)",
    # a slow regime-B front (-3.96e-6) reached the closed wall 1.78e-8 after the downhill break
    # that reaches it at the same instant in exact arithmetic (within the rounding of time, one
    # event at the front's later time); the wall reflected the break 1.78e-8 late, which put the
    # reflected uphill break v_u / v = 1000 times farther off than the downhill one (3.6e-8). On
    # its way round the cell it met a regime-B tail where r_x = -328: r- = -1.5e-8 (five times
    # r's rounding), a detachment just before the tail met a break, and the float run was refused
    # (a retreating front with r_x < 0). And a front read one ground slope a rounding (2.9e-10,
    # off two heights) differently from a reading that had given a deficit: a new uphill break
    # 1.5e-11 of itself off the one emitted, 43 events exact runs do not have
    3100000134: "a slow front reaches a wall as a break does; a deficit within its slope's rounding",
    # the stretch below a regime-B tail emptied between its place and the next break, 1.4e-14
    # below it (one place in exact arithmetic, -90753/1100): commit_trail wrote no sliver of it,
    # and the tail's next trail started at the far end, so that the ground under the zone was left
    # bare between the end of the ground written and the trail's start, 1.65 below the trail. The
    # front above reached the break there, read the bare ground, and met the trail's start 1.4e-14
    # ahead again and again at one instant (t = 1692.18: time could not move on by 9.5e-14)
    6444153389: "a stretch that empties within rounding of no width",
    6444154029: "a stretch that empties within rounding of no width (1 ulp)",
    6444153980: "a stretch that empties within rounding of no width (1 ulp, theta_f = 1)",
    # a zone froze 8.2e-14 below the start of its tail's trail (one place in exact arithmetic): its
    # sliver of trail was written over the cliff beside it (the rule of 716824144). The front of the
    # zone above, moving at -10, stood on the sliver's upper end, a break it had read, and met the
    # lower end again and again at one instant: it moves 2.8e-13 in one ulp of t = 215.9, and
    # ``snap`` kept it on the nearest mark, the break where it stood
    6444153915: "a front on a break it has read, within the rounding of its place of the next",
    # r reached 0 on a downhill break (moving at -v = -2500) where it crossed an uphill break, one
    # place in exact arithmetic, -27082025/12012, where h_x drops from theta_f = 2 to -443 (a
    # steep segment the cliff's foot left). In floats the zero came 6.3e-9 above the uphill
    # break, within the rounding of the place (6.8e-7), which Family.split ended at the split:
    # the part below read h off the segment of slope 2, the part above off the steep one, 2.8e-6
    # lower (r_slack 1.9e-6); the new front stood below the ground the tail laid, a cliff that no
    # front meets other than by reaching its foot, and the float run was refused
    6444154478: "a split within rounding of an uphill break is on it",
    # refused on the engine before the rules above (an event before the current time, a
    # regime-B tail or front speed out of its range, r < 0 arriving at a front, 1,700 float
    # events for 400), complete with them together: no one rule alone brings any of them back
    716727072: "the rules above together",
    716727369: "the rules above together",
    1806000055: "the rules above together",
    1806000138: "the rules above together",
    1804000010: "the rules above together",
    1804000823: "the rules above together",
    # a tail settled onto a cliff's filled top and wrote its trail, laid at theta_f = 1, from
    # heights near 20.1 that the zone computed from terms near 3,500 (h = w + v_u theta_f t at
    # t = 1397); 2.5e-3 wide, it read 3.6e-8 above theta_f, 2.3 times the rounding of the heights
    # themselves. The front on that top then moved 2e-8 faster than -v, and was refused
    31416481: "a trail read above theta_f by the rounding of the terms of its heights",
}


@pytest.mark.parametrize("seed", sorted(REPRODUCERS))
def test_float_run_completes_and_matches_exact(seed):
    res = fuzzgen.run_pair(tfe, seed, budget=120.0)
    assert res["exact"]["status"] == "ok", res["exact"]["message"]
    assert res["float"]["status"] == "ok", (REPRODUCERS[seed], res["float"]["message"])
    assert not res["failures"], (REPRODUCERS[seed], res["failures"])
    assert res["rel_r"] <= 1e-9 and res["rel_h"] <= 1e-9


def _policy():
    return FloatPolicy(slope=1e-3, speed=1.65).for_run(length=55.0, time=1.0, height=11.0)


def test_a_zero_within_rounding_past_a_crossing_is_at_the_crossing():
    """Seed 900000307's break: r = 9.675e-7 falls at -1.3636e-6 to a crossing 0.7095 later, where
    it reaches 0 in exact arithmetic. In floats its zero lands a rounding after the crossing; it is
    the crossing's. A zero a physical distance past the crossing is not (control)."""
    t, cross = 7750.569749999019, 7751.279249999108
    pieces = [(-1.3636363636362488e-06, cross, -3.2297397080004557e-15), (-0.0, None, None)]
    found = Zone._zero_along(_policy(), t, 9.67500001891608e-07, pieces, 7758.374250000001, None, 11.0)
    assert found is not None and found[0] == cross and found[1] is None
    # control: r larger by 1e-9 (far above the rounding of its terms, 1e-11) stays above 0 past
    # the crossing, and never falls again
    assert Zone._zero_along(_policy(), t, 9.675e-07 + 1e-9, pieces, 7758.374250000001, None, 11.0) is None


def test_in_exact_arithmetic_a_zero_at_a_crossing_is_found_and_one_past_it_is_not():
    """The exact rule the float one follows: r reaching 0 at the crossing is a zero there."""
    pol = tfe.ThickFlow(F(3, 20), F(3, 2), F(1, 1000)).policy
    t, cross = F(0), F(7095, 10000)
    pieces = [(F(-13636, 10**10), cross, F(0)), (F(0), None, None)]
    r = F(13636, 10**10) * cross
    assert Zone._zero_along(pol, t, r, pieces, F(8), None, 0)[0] == cross
    assert Zone._zero_along(pol, t, r + F(1, 10**20), pieces, F(8), None, 0) is None


def test_a_jump_of_r_to_0_at_a_crossing_is_no_zero():
    """Seed 716723207's break: r = 0.6167 falls at -0.00198 for 0.0305 to a crossing where a jump
    of -0.6166 brings it to 0 within rounding, and it stays there: no zero, as in exact
    arithmetic. The same r falling by its rate to 0 at that crossing is one (control)."""
    pol = FloatPolicy(slope=0.1, speed=2.02).for_run(length=10.1, time=505.0, height=1.0)
    t, cross, end, size = 136.90476190476187, 136.93526190476186, 139.9852619047619, 0.395436409712403
    rate = -0.0019801980198019802
    jumped = [(rate, cross, -0.6166427982083924), (-0.0, None, None)]
    assert Zone._zero_along(pol, t, 0.6167031942479929, jumped, end, None, size) is None
    fallen = [(rate, cross, 0.0), (-0.0, None, None)]
    found = Zone._zero_along(pol, t, -rate * (cross - t) * (1 + 1e-15), fallen, end, None, size)
    assert found is not None and found[0] == cross


def test_an_offset_within_rounding_of_0_is_the_repose_slope():
    """Float mode reads an offset of a few hundred ulps of theta_f as 0: seed 716727050's 1.2e-16
    and 3.1e-16 at theta_f = 1/10. A genuine offset of a long run (1e-8 of theta_f after 10^7
    periods) is kept (control); exact mode keeps every offset, however small."""
    pol = FloatPolicy(slope=0.1, speed=0.65).for_run(length=39.0, time=260.0, height=3.0)
    assert pol.repose_offset(1.214393169357564e-16) == 0 and pol.repose_offset(-3.1138286393783687e-16) == 0
    assert pol.repose_offset(1e-9) == 1e-9 and pol.repose_offset(-1e-9) == -1e-9
    assert tfe.ThickFlow(F(3, 20), F(1, 2), F(1, 10)).policy.repose_offset(F(1, 10**30)) == F(1, 10**30)


def test_r_within_rounding_of_0_until_the_edge_is_the_edges():
    """Seed 716727050's break: a jump brings r to -1e-14 at a crossing, then it falls at -5.5e-14
    (both 0 in exact arithmetic) for 0.085 until it meets the closed wall: r stays within its
    rounding (7e-11) of 0, so no detachment. Falling at -1e-8, it would leave that rounding 0.085
    before the wall: a detachment at the crossing (control)."""
    pol = FloatPolicy(slope=0.1, speed=0.65).for_run(length=39.0, time=260.0, height=3.0)
    t, cross, end, size = 1745.8872222222226, 1745.912606837607, 1745.997222222222, 68.14612179487177
    r, jump = 1.1416064064250548, -1.1416064064250646
    assert Zone._zero_along(pol, t, r, [(-0.0, cross, jump), (-5.490639993947882e-14, None, None)],
                            end, None, size) is None
    found = Zone._zero_along(pol, t, r, [(-0.0, cross, jump), (-1e-8, None, None)], end, None, size)
    assert found is not None and found[0] == cross


def test_in_exact_arithmetic_a_jump_of_r_to_0_that_stays_there_is_no_zero():
    """The exact rule the float one follows: r brought to 0 by a jump has a zero only if it then falls."""
    pol = tfe.ThickFlow(F(3, 20), F(3, 2), F(1, 1000)).policy
    t, cross, rate = F(0), F(3, 100), F(-1, 500)
    r = F(6167, 10000)
    jump = -(r + rate * cross)
    assert Zone._zero_along(pol, t, r, [(rate, cross, jump), (F(0), None, None)], F(3), None, 0) is None
    assert Zone._zero_along(pol, t, r, [(rate, cross, jump), (F(-1), None, None)], F(3), None, 0)[0] == cross


def test_a_zero_within_the_grown_rounding_of_r_before_the_front_is_the_fronts():
    """Seed 900000489's break: its r = 4.47e-9 of terms of size 15 falls at -9.49e-10 and reaches
    0 1.8e-3 before it meets the front, that is 1.7e-12 of r early: the rounding of r, not a
    detachment. A zero a physical time before the front is one (control)."""
    pol = _policy()
    t, end = 10853.427706442815, 10858.135519008521
    pieces = [(-9.49048049866523e-10, None, None)]
    assert Zone._zero_along(pol, t, 4.466249592383065e-09, pieces, end, None, 14.994036448178129) is None
    found = Zone._zero_along(pol, t, 4.466249592383065e-09 * 0.99, pieces, end, None, 14.994036448178129)
    assert found is not None and found[0] < end - 0.04


def test_a_slope_read_off_close_heights_is_theta_f_within_their_rounding():
    """Seed 900006228's ground: a stretch 1e-7 wide between heights near 10, whose slope reads
    6e-6 of theta_f above it. Over that width the heights' rounding allows a slope error of
    2e-4, so the laws read theta_f. The same slope over a stretch of width 1 is steeper than
    theta_f beyond rounding, and stays as it is (control); exact mode has no such allowance."""
    m = tfe.ThickFlow(1 / 60, 0.5, 1 / 3)
    pol = m.policy
    steep = (1 / 3) * (1 + 6e-6)
    assert laws.static_slope(m, steep, pol.slope_rounding(10.0, 1e-7)) == 1 / 3
    assert laws.static_slope(m, steep, pol.slope_rounding(10.0, 1.0)) == steep
    assert laws.static_slope(m, steep) == steep
    exact = tfe.ThickFlow(F(1, 60), F(1, 2), F(1, 3))
    assert exact.policy.slope_rounding(F(10), F(1, 10**7)) == 0
    assert laws.static_slope(exact, F(1, 3) + F(1, 10**9), 0) == F(1, 3) + F(1, 10**9)


def test_a_slope_read_above_theta_f_within_the_rounding_of_its_heights_terms_is_theta_f():
    """Seed 31416481's ground: a trail laid at theta_f = 1, 2.53e-3 wide, at heights near 20.1
    that zones computed from terms near 3,500 by t = 1397 (``laws.height_magnitude``), reads
    3.6e-8 above theta_f: beyond the rounding of the heights themselves (1.6e-8), within that of
    their terms (2.8e-6), and no ground lies above theta_f, so the laws read theta_f. Controls:
    the same distance below theta_f is a genuine slope (only the heights' own rounding applies
    there), and so is one 1e-5 above it; exact mode has no such allowance."""
    m = tfe.ThickFlow(0.0025, 2.5, 1.0)
    pol = m.policy
    read, h, width, t = 1.0000000358488021, 20.10792082496937, 0.002530369539510968, 1397.2420619232971
    rounding = pol.slope_rounding(h, width)
    above = pol.slope_rounding(laws.height_magnitude(m, h, t), width)
    assert 1.5e-8 < rounding < read - 1.0 < 4e-8 and 2e-6 < above < 3e-6
    assert laws.static_slope(m, read, rounding) == read                 # the heights' own rounding
    assert laws.static_slope(m, read, rounding, above) == 1.0
    assert laws.static_slope(m, 2.0 - read, rounding, above) == 2.0 - read
    assert laws.static_slope(m, 1.0 + 1e-5, rounding, above) == 1.0 + 1e-5
    exact = tfe.ThickFlow(F(1, 400), F(5, 2), F(1))
    assert exact.policy.slope_rounding(laws.height_magnitude(exact, F(20), F(1397)), F(1, 400)) == 0


def test_a_slope_read_a_rounding_below_theta_f_off_two_heights_is_theta_f():
    """Seed 716827487's ground: a critical trail written into the ground between heights of
    13.0130 and 13.1213, 0.0542 apart, reads 2.9e-11 below theta_f = 2 (1.5e-11 of it, beyond the
    regime threshold's 1e-12); over that width the heights' rounding allows 4.8e-10, so the laws
    read theta_f, as above it. Controls: the same slope over a stretch 100 times wider (a rounding
    of 4.8e-12) stays as it is, and so does a near-critical slope, 1e-6 below theta_f, over the
    narrow stretch; exact mode has no such allowance."""
    m = tfe.ThickFlow(1 / 400, 2.5, 2.0)
    pol = m.policy
    lo, hi, width = 13.012954803198227, 13.121288136529984, 0.05416666666666625
    read = (hi - lo) / width
    assert 2.8e-11 < 2.0 - read < 3e-11
    rounding = pol.slope_rounding(hi, width)
    assert 4e-10 < rounding < 5e-10
    assert laws.static_slope(m, read, rounding) == 2.0
    assert laws.static_slope(m, read, pol.slope_rounding(hi, 100 * width)) == read
    assert laws.static_slope(m, read) == read
    near = 2.0 * (1 - 1e-6)
    assert laws.static_slope(m, near, rounding) == near
    exact = tfe.ThickFlow(F(1, 400), F(5, 2), F(2))
    assert laws.static_slope(exact, F(2) - F(1, 10**11), exact.policy.slope_rounding(F(13), F(1, 20))) == F(2) - F(1, 10**11)


def test_a_front_over_a_critical_trail_written_into_the_ground_follows_the_exact_run():
    """Seed 716827487: at event 34 a front reads a critical trail written into the ground, a
    rounding below theta_f; the deficit it emitted, amplified 999 times at the wall, turned a
    retreat at event 144 into an advance at -1.4e-13, and event 145 into a detachment. Now the
    float run follows the exact one kind for kind through 171 events."""
    exact, _ = _kind_for_kind(716827487, 171)
    assert exact[144].kind is tfe.EventKind.DOWNHILL_AT_FRONT     # the float run detached here


def test_r_is_0_but_for_rounding_only_within_the_rounding_it_gathers():
    """``cancelled`` takes r for 0 within ``CANCEL_ROUNDING`` (1e-13) of its terms: above the
    residue a run leaves where exact arithmetic gives 0 (at most 6e-14 of the terms over the fuzz
    runs), below a thin wedge of rolling grains late in a run. Seed 716825979's wedge: r = 6.26e-8
    against terms of 6.7e4 (9.3e-13 of them); the rounding of R_ROUNDING (1e-12) of the terms took
    it for 0. Exact mode: only 0 is 0."""
    pol = tfe.ThickFlow(1500.0, 1.5, 7 / 6).policy
    size = 6.7e4
    assert not pol.cancelled(6.26e-8, size)
    assert not pol.cancelled(-6.26e-8, size)
    assert pol.cancelled(6e-14 * size, size)                 # a residue of rounding
    assert not pol.cancelled(3.5e-13 * size, size)           # the thinnest wedge the fuzz found
    exact = tfe.ThickFlow(F(1500), F(3, 2), F(7, 6)).policy
    assert not exact.cancelled(F(1, 10**30), F(10**5)) and exact.cancelled(F(0), F(10**5))


def test_a_thin_wedge_late_in_a_run_rolls_on_as_in_exact_arithmetic():
    """Seed 716825979 (v/v_u = 1000): at t = 38,361 a downhill break with r = 6.3e-8 reaches the
    front (event 216). The float run took that r for 0 and detached there; now it follows the
    exact run kind for kind to its end, 294 events."""
    exact, _ = _kind_for_kind(716825979, 294)
    assert exact[216].kind is tfe.EventKind.DOWNHILL_AT_FRONT


def test_the_ground_gives_the_width_of_the_piece_it_reads_a_slope_off():
    g = StaticProfile([(-2.0, 0.0, 0.0), (-1e-7, 1.0, 1.0), (0.0, 1.0 + 1e-7 / 3, 1.0)])
    # the slope read off the two heights carries their rounding: 9e-10 off 1/3 here,
    # which slope_rounding allows for (2e-12 * 1 / 1e-7 = 2e-5)
    slope, width = g.piece_left(-0.5e-7)
    assert width == 1e-7 and slope == ((1.0 + 1e-7 / 3) - 1.0) / 1e-7
    assert 1e-10 < abs(slope - 1 / 3) < FloatPolicy(slope=1.0, speed=1.0).slope_rounding(1.0, width)
    assert g.piece_left(-1.0) == (1.0 / (2.0 - 1e-7), 2.0 - 1e-7)
    assert g.piece_left(-3.0) == (0.0, None) and g.piece_left(1.0) == (0.0, None)


def _kind_for_kind(seed, n):
    """The first n events of a seed's scenario, exact and as floats: the float events must follow
    the exact ones kind for kind, each within 1e-9 of its time. Returns both lists."""
    scen = fuzzgen.scenario(seed, tfe)
    runs = []
    for s in (scen, fuzzgen.floated(scen)):
        sim = tfe.Simulation(tfe.ThickFlow(*s["model"]), **s["kwargs"])
        runs.append(sim.run_events(n))
    exact, approx = runs
    assert len(exact) == n
    assert [e.kind for e in approx] == [e.kind for e in exact]
    assert all(abs(f.time - float(e.time)) <= 1e-9 * float(e.time) for e, f in zip(exact, approx))
    return exact, approx


def test_a_regime_changes_at_the_event_that_brings_r_to_within_its_rounding_of_0():
    """Seed 900006437 (a critical pile in a closed cell): a downhill break arriving at a front's
    step brings r- to 0 there, and the front turns to regime B at that instant. In floats r- was
    left within its rounding of 0, and the front turned 3.9e-8 later, after emitting one more
    uphill segment, 3e-9 wide: the float run then had a break the exact run has not, and refused
    the state 250 events on. The float events must follow the exact ones, kind for kind."""
    _kind_for_kind(900006437, 60)


def test_a_front_reaching_a_break_as_its_r_reaches_0_is_one_event_at_the_break():
    """Seed 1802000244: at event 29 a regime-A front reaches a static break as its r- reaches 0,
    one event (front_A_to_B) in exact arithmetic. The float zero time is known only to its doubt,
    the break's to rounding: they are one event, at the break, and the float run follows the exact
    one kind for kind to its end (it read the break as a separate event once)."""
    exact, approx = _kind_for_kind(1802000244, 179)
    assert exact[28].kind is tfe.EventKind.FRONT_A_TO_B
    assert abs(approx[28].x - float(exact[28].x)) <= 1e-14 * abs(approx[28].x)


def test_a_slow_front_is_not_put_back_on_the_break_it_has_left():
    """Seed 716722792: a regime-B front moving at -5.5e-8 was put back on the static break it
    had left 5.9e-11 behind, and the float run detached at event 79 where the exact run does not.
    Now it follows the exact run kind for kind through 100 events."""
    _kind_for_kind(716722792, 100)


def test_a_slope_within_the_rounding_of_its_reading_is_no_new_slope():
    """Seed 3000000112: at event 143 a front read, where it stood, a slope 2e-9 off the one it
    had read there, over a stretch 1.8e-5 wide whose heights allow 8.5e-7: a new slope in floats,
    none in exact arithmetic. Now the float run follows the exact one through 160 events."""
    _kind_for_kind(3000000112, 160)


def test_the_place_of_a_point_is_known_to_its_own_rounding():
    """``FloatPolicy.place_rounding``: seed 716722792's front, moving at -5.5e-8, is known to
    1e-12 of the length scale, not to the rounding of lengths (2e-10 here), which a front moving
    at -1.2 gets (control). Where r has a slope of 5333 the place is known only to r's rounding
    over it. Exact mode: 0."""
    pol = FloatPolicy(slope=2.0, speed=5.2).for_run(length=1.95, time=1.625, height=3.0)
    x, t = -0.18390070056727112, 0.43255058385542355
    slow = pol.place_rounding(x, -5.5e-8, t)
    assert slow < 3e-12 < 5.9e-11
    assert pol.place_rounding(x, -1.2, t) == pol.slack("x", x) > 5.9e-11
    assert pol.place_rounding(x, -1.2, t, 5333.0, 2.2e-9) == 2.2e-9 / 5333.0
    assert pol.place_rounding(x, -1.2, t, -5333.0, 2.2e-9) == 2.2e-9 / 5333.0
    assert pol.place_rounding(x, -1.2, t, 1e-3, 2.2e-9) == pol.slack("x", x)
    exact = tfe.ThickFlow(F(3, 10), F(1), F(1, 2)).policy
    assert exact.place_rounding(F(-1, 5), F(-1), F(1), F(5333), F(1, 10**9)) == 0


def test_the_slope_ahead_of_a_front_comes_with_the_rounding_of_its_reading():
    """``RunState.static_ahead`` gives the slope ahead and its rounding: over a stretch 1e-5 wide
    between heights near 0.9, 2e-12 * 0.9 / 1e-5; over the stretch 2 wide below it, 100 000
    times less (control); exact mode: 0."""
    pile = [(-2.0, 0.0), (-1e-5, 0.9), (0.0, 0.9 + 4e-6)]
    state = tfe.Simulation(tfe.ThickFlow(0.3, 1.0, 0.5), r0=1.0, pile=pile).state
    pol = state.policy
    h, slope, nxt, rounding = state.static_ahead(None, -0.5e-5, 0.0)
    assert nxt == -1e-5 and abs(slope - 0.4) < 1e-6
    assert rounding == pol.slope_rounding(h, 1e-5) and 1e-7 < rounding < 1e-6
    wide_h, _, _, wide = state.static_ahead(None, -1.0, 0.0)
    assert wide == pol.slope_rounding(wide_h, 2.0 - 1e-5) < rounding / 1e4
    epile = [(F(-2), F(0)), (F(-1, 10**5), F(9, 10)), (F(0), F(9, 10) + F(4, 10**6))]
    exact = tfe.Simulation(tfe.ThickFlow(F(3, 10), F(1), F(1, 2)), r0=F(1), pile=epile).state
    assert exact.static_ahead(None, F(-1, 2 * 10**5), F(0)) == (F(9, 10) + F(2, 10**6), F(2, 5), F(-1, 10**5), 0)


def test_r_within_its_rounding_of_0_has_reached_it():
    """``RunState.r_zero``: r of 1e-14 among terms of size 10, falling at 1e-6, is 0 now (its
    rounding is 1e-11); r of 1e-9 reaches 0 a millisecond later (control); exact mode waits for
    r to reach 0 exactly."""
    sim = tfe.Simulation(tfe.ThickFlow(0.3, 1.0, 0.5), r0=1.0)
    state = sim.state
    when, doubt = state.r_zero(10.0, 5.0, 1e-14, -1e-6)
    assert when == 5.0 and doubt > 1e-8
    assert state.r_zero(10.0, 5.0, 1e-9, -1e-6)[0] == 5.0 + 1e-3
    assert state.r_zero(10.0, 5.0, 1e-9, 1e-6) == (None, 0)
    exact = tfe.Simulation(tfe.ThickFlow(F(3, 10), F(1), F(1, 2)), r0=F(1)).state
    assert exact.r_zero(F(10), F(5), F(1, 10**14), F(-1, 10**6)) == (F(5) + F(1, 10**8), 0)


def test_a_place_is_put_on_the_nearest_mark_within_rounding():
    """``RunState.snap``: seed 716825702's front at -1310.8592948718288, the start of a trail,
    4.6e-12 below a static break at -1310.8592948718242: both within the rounding of lengths
    (1.3e-7 here). It goes on the trail's start, whichever mark comes first; a mark beyond the
    rounding is not taken (control), and exact mode leaves the place as it is."""
    sim = tfe.Simulation(tfe.ThickFlow(0.3, 1.0, 0.5), r0=1.0)
    state = sim.state
    x, brk = -1310.8592948718288, -1310.8592948718242
    assert state.snap(x, [brk, x]) == x and state.snap(x, [x, brk]) == x
    assert state.snap(x + 1e-13, [brk, x]) == x
    assert state.snap(x, [brk]) == brk
    assert state.snap(x, [brk], within=1e-12) == x
    assert state.snap(x, [x - 1.0]) == x
    exact = tfe.Simulation(tfe.ThickFlow(F(3, 10), F(1), F(1, 2)), r0=F(1)).state
    assert exact.snap(F(-1) + F(1, 10**15), [F(-1)]) == F(-1) + F(1, 10**15)


def test_r_within_its_rounding_of_0_all_along_has_not_fallen_to_0_at_a_crossing():
    """Seed 1805000188's break, just emitted by a closed wall: r = 1.07e-14 among terms of size
    20 (its rounding: 2e-11) "falls" at -3.8e-15 to a crossing, where a jump takes it to 0.106.
    It was 0 all along, and reaches no zero. The same crossing reached by r falling from 1e-9 (50
    times its rounding) to within it is a zero there (control)."""
    pol = FloatPolicy(slope=0.1, speed=0.26).for_run(length=0.5, time=10.0, height=1.0)
    t, cross, end = 3293.4434782608687, 3294.032538569424, 3295.182608695651
    pieces = [(-3.7643499428696714e-15, cross, 0.10614422206010232),
              (-0.0020058768072078997, 3294.7714678668012, -2.1316282072803006e-14),
              (-0.0014986217410621154, 3294.931649411948, -1.7408297026122455e-13),
              (2.3721114566184993, None, None)]
    mag = 20.17602063291387
    assert Zone._zero_along(pol, t, 1.0658141036401503e-14, iter(pieces), end, end, mag) is None
    rate = -1e-9 / (cross - t)
    falling = [(rate, cross, 0.0), (-0.0020058768072078997, 3294.7714678668012, 0.0)]
    found = Zone._zero_along(pol, t, 1e-9 + 1e-14, iter(falling), end, end, mag)
    assert found is not None and found[0] == cross


def test_the_meeting_of_two_points_moving_almost_together_is_known_to_their_gap_over_their_speeds():
    """``FloatPolicy.meeting_doubt``: seed 716725741's regime-B tail at x = -1206 runs 2.45e-8
    ahead of a downhill break: their meeting time is known to 1e-12 * 1206 / 2.45e-8 = 0.05,
    capped at 1e-6 of the time (0.011 at t = 10874). Closing at 0.15 (the tail meeting the
    front), the same gap gives 8e-12 (control). Exact mode: 0."""
    pol = FloatPolicy(slope=0.01, speed=1.65).for_run(length=1206.0, time=60.0, height=10.0)
    when = 10874.78721139697
    assert pol.meeting_doubt(-1206.33, -2.45e-8, when) == pytest.approx(1e-6 * when)
    assert pol.meeting_doubt(-1206.33, 2.45e-6, when) == pytest.approx(1e-12 * 1206.33 / 2.45e-6)
    closing = pol.meeting_doubt(-1206.33, 0.15, when)
    assert closing == pytest.approx(1e-12 * 1206.33 / 0.15) and closing < pol.slack("t", when)
    assert pol.meeting_doubt(-1.0, 0.15, when) == pytest.approx(1e-12 * 1206.0 / 0.15)
    exact = tfe.ThickFlow(F(3, 10), F(1), F(1, 2)).policy
    assert exact.meeting_doubt(F(-1206), F(1, 10**8), F(10874)) == 0


def test_two_places_of_a_moving_point_agree_to_the_distance_it_moves_in_its_time_doubt():
    """``policy.same_place``, which a checkpoint's detachment place is checked by: places 1e-6
    apart agree for a break at -2.5 whose time is known to 1e-6 (beyond the rounding of lengths,
    1e-9 here), and not when its time is known to 1e-8 (control), nor at 1e-5 apart. Places within
    the rounding of lengths agree whatever the doubt. Exact mode: only equal places agree."""
    pol = FloatPolicy(slope=0.5, speed=1.3).for_run(length=10.0, time=1.0, height=1.0)
    assert not pol.same(-1.0, -1.0 + 1e-6, "x")
    assert pol.same_place(-1.0, -1.0 + 1e-6, -2.5, 1e-6)
    assert not pol.same_place(-1.0, -1.0 + 1e-6, -2.5, 1e-8)
    assert not pol.same_place(-1.0, -1.0 + 1e-5, -2.5, 1e-6)
    assert pol.same_place(-1.0, -1.0 + 1e-10, -2.5, 0.0)
    exact = tfe.ThickFlow(F(3, 10), F(1), F(1, 2)).policy
    assert exact.same_place(F(-1), F(-1), F(-5, 2), 0) and not exact.same_place(F(-1), F(-1) + F(1, 10**30), F(-5, 2), 0)


def test_a_downhill_break_meeting_a_tail_that_moves_almost_with_it_is_simultaneous_with_freezing():
    """Seed 716725741: at event 32 the zone freezes (its tail meets its front) as a downhill
    break meets the tail, one instant in exact arithmetic. The float runs follow the exact one
    kind for kind through 140 events."""
    _kind_for_kind(716725741, 140)


def test_a_tail_over_a_stretch_where_r_rises_only_within_its_rounding_stands_on_an_empty_stretch():
    """Seed 3100000381: at event 361 a zone detaches from one whose lower part has r = 0 all
    along; the float tail reads r rising below it by 1.2e-14 over the stretch (a rounding), which
    the regime-B tail's law divided by. The stretch is empty, as in exact arithmetic, and the float
    run follows the exact one kind for kind through 380 events."""
    exact, _ = _kind_for_kind(3100000381, 380)
    assert exact[360].kind is tfe.EventKind.DETACHMENT and exact[361].kind is tfe.EventKind.ZONE_FROZEN


def test_a_stretch_that_empties_beside_a_tail_leaves_no_piece_of_ground_narrower_than_rounding():
    """Seed 3300000696: at event 323 the stretch below a tail 1 ulp below a static break empties;
    the ground written from the tail's place left a piece 2.2e-16 wide beside that break. The
    stretch now starts on the break: no piece of the float ground is narrower than 1e-12 of the
    length scale after 330 events (there was one at event 323)."""
    scen = fuzzgen.floated(fuzzgen.scenario(3300000696, tfe))
    sim = tfe.Simulation(tfe.ThickFlow(*scen["model"]), **scen["kwargs"])
    narrowest = float("inf")
    for _ in range(330):
        sim.step()
        xs = sim.state.ground.xs
        narrowest = min([narrowest] + [b - a for a, b in zip(xs, xs[1:]) if b > a])
    assert narrowest > 1e-12 * sim.policy.scales["x"]


def _float_run_of(seed, events):
    scen = fuzzgen.floated(fuzzgen.scenario(seed, tfe))
    sim = tfe.Simulation(tfe.ThickFlow(*scen["model"]), **scen["kwargs"])
    for _ in range(events):
        sim.step()
    return sim


def test_a_regime_A_tail_keeps_a_jump_above_the_rounding_of_r():
    """Seed 716824144's 27th event: an uphill break reaches the regime-A tail of a zone 0.0011 wide
    at h = 0.24, whose r- = 2.0e-9 then falls at -1.4e-7 to 0 as the tail meets the front, 0.0147
    later (the zone freezes then, exact event 28). r's terms are 1.59, so r is known to 1.6e-12;
    r_slack (3.1e-9) is floored by the pile's height, 30.8. The tail keeps its jump, as its
    certificate does (``r_zero``); an r- within r's rounding turns it to B (control)."""
    sim = _float_run_of(716824144, 27)
    tail = sim.state.zones[2].upper
    x, h, _, _, r_minus = tail.zone.edge_state(sim.model, -1, sim.time)
    assert 1e-9 < r_minus < sim.state.r_slack(h, sim.time)
    assert tail.regime is laws.Regime.A and tail.speed == -sim.model.v
    e = sim.step()
    assert e.kind.value == "zone_frozen" and abs(e.time - 10.080136910120531) <= 1e-9 * 10.08
    # control: the rule's allowance is r's own rounding, and a residue within it is 0
    allowance = sim.state.r_rounding(h, sim.time)
    assert allowance == pytest.approx(1e-12 * laws.rolling_magnitude(sim.model, h, sim.time))
    assert laws.tail_regime(laws.Regime.A, allowance / 2, allowance) is laws.Regime.B
    assert laws.tail_regime(laws.Regime.A, r_minus, allowance) is laws.Regime.A
    assert tfe.ThickFlow(F(3, 40), F(3, 4), F(2)).policy.r_rounding(F(3, 2)) == 0


def test_a_trail_sliver_is_written_with_the_next_piece_not_dropped():
    """Seed 716824144's events 77 and 78: two uphill breaks reach a regime-A tail 4.6e-9 apart; it
    lays 3.45e-10 of trail between them, narrower than the rounding of lengths (1.7e-9), over
    ground that lies 0.405 lower (the foot of the cliff the tail climbs). The sliver is not written
    as a piece of its own, nor dropped: it starts the next trail, so the ground stays a cliff and
    a slope, with no pit (the exact profile, within the rounding of heights); and no break within rounding of
    another is laid (control)."""
    ex = tfe.Simulation(tfe.ThickFlow(*fuzzgen.scenario(716824144, tfe)["model"]),
                        **fuzzgen.scenario(716824144, tfe)["kwargs"])
    for _ in range(79):
        ex.step()
    sim = _float_run_of(716824144, 79)          # the zone has frozen: its trail is all written
    g, ge = sim.state.ground, ex.state.ground
    for x in (-0.9505797966, -0.9505797965, -0.9505797964):    # the pit was 0.405 deep
        assert abs(g.value_left(x) - float(ge.value_left(F(x)))) <= sim.state.policy.slack("r", 2.2)
    near = [x for x in g.xs if -0.95058 < x < -0.95057]
    assert len(near) == 1, near


def test_a_detachment_is_put_on_a_static_break_only_within_the_rounding_of_its_own_place():
    """Seed 3300000794: at event 182 r reaches 0 on a reflected step of h that left the foot of a
    cliff 2.1e-10 before, climbing at v_u = 1, with r_x = -25 beside it. Within the rounding of
    lengths (1.2e-9) but not within that of its own place (``Zone.split_rounding``, 5.6e-11: r
    changes by 5.2e-9 over the 2.1e-10, four times its rounding of 1.4e-9), the split stays on the
    step, as in exact arithmetic: the tail below is regime B, the part above climbs with the step.
    A split within the rounding of its own place is still put on the break (control)."""
    scen = fuzzgen.scenario(3300000794, tfe)
    sims = [tfe.Simulation(tfe.ThickFlow(*s["model"]), **s["kwargs"]) for s in (scen, fuzzgen.floated(scen))]
    for sim in sims:
        sim.run_events(181)
    exact, approx = sims
    z = approx.state.zones[0]
    t, x = z.due, z.split_at
    cliff = approx.state.ground.breaks_around(x)[0]
    assert 2e-10 < x - cliff < approx.policy.slack("x", x)
    e, f = exact.step(), approx.step()
    assert e.kind is f.kind is tfe.EventKind.DETACHMENT
    assert abs(f.x - float(e.x)) <= 1e-14 * abs(f.x)                 # it was put on the cliff
    for sim in sims:
        lower, upper = sim.state.zones[0], sim.state.zones[1]
        assert lower.upper.regime is Regime.B
        assert isinstance(upper.lower, ClimbingStep)
    # the rule: the rounding of the split's own place, and a control within it
    fl = fuzzgen.floated(scen)
    again = tfe.Simulation(tfe.ThickFlow(*fl["model"]), **fl["kwargs"])
    again.run_events(181)
    z = again.state.zones[0]
    within = z.split_rounding(again.state, x, t)
    assert 5e-11 < within < 6e-11
    assert again.state.snap(x, [cliff], within) == x
    assert again.state.snap(cliff + within / 2, [cliff], within) == cliff


def test_a_zone_that_freezes_at_once_writes_its_sliver_of_trail_over_the_pit_below_it():
    """Seed 3300000794, events 182 and 183: the detachment leaves a zone 4.2e-10 wide below the
    split, across the cliff whose foot (h = 12.51) the step above has just filled to the cliff's
    top (17.50). The zone is spent and freezes at once; its tail's trail, 2.1e-10 from the cliff,
    is narrower than the rounding of lengths, and no next trail will start from it. It is written
    (``RunState.lay_sliver``): the ground there is the fill of the exact run, not the foot of the
    cliff, a pit 5 deep that a regime-B front met 75 events on with r = 2.5. The run keeps every
    invariant (``check=True``) to its event cap. A sliver over ground within rounding of it is
    not written (control)."""
    scen = fuzzgen.scenario(3300000794, tfe)
    exact = tfe.Simulation(tfe.ThickFlow(*scen["model"]), **scen["kwargs"])
    exact.run_events(182)
    fl = fuzzgen.floated(scen)
    sim = tfe.Simulation(tfe.ThickFlow(*fl["model"]), check=True, **fl["kwargs"])
    sim.run_events(181)
    d, e = sim.step(), sim.step()
    assert d.kind is tfe.EventKind.DETACHMENT and e.kind is tfe.EventKind.ZONE_FROZEN and e.time == d.time
    g = sim.state.ground
    cliff = g.breaks_around(e.x)[0]
    under = cliff + 1e-10
    fill = float(exact.profiles()[1](F(under)))
    assert abs(fill - 17.5004333) < 1e-6
    assert abs(g.value_left(under) - fill) <= sim.policy.slack("r", fill)
    sim.run_events(400 - 183)                      # check=True raises on any broken invariant
    assert sim.event_count == 400
    # control: a sliver over ground that already lies within rounding of it adds no break
    ground = StaticProfile([(-2.0, 0.0, 0.0), (0.0, 1.0, 1.0)])
    st = types.SimpleNamespace(policy=sim.policy, ground=ground)
    RunState.lay_sliver(st, -1.0, 0.5, (-1.0 + 1e-11, 0.5 + 5e-12))
    assert ground.xs == [-2.0, 0.0]
    RunState.lay_sliver(st, -1.0, 0.7, (-1.0 + 1e-11, 0.7))
    assert ground.xs == [-2.0, -1.0, -1.0 + 1e-11, 0.0]


def test_a_zero_before_a_break_meets_an_edge_is_the_breaks_when_r_would_reach_it_far_below_0():
    """Seed 716722538's step of h, just emitted by a front at a cliff: r = 9.9e-7 falls at -1.64 to
    0 at t = 123.974244666, 1.18e-8 before the step, climbing at 0.75, meets the regime-B tail
    above, at -7.5: within the rounding of times (1.24e-8), but 180 roundings of the zero's own
    time (6.5e-11) early. r would reach the tail far below 0, so the zero is the break's, a
    detachment, as in exact arithmetic (``policy.zero_before``). Seed 1805000555's step does the
    same 3.3e-7 (4,800 of its roundings) before its meeting, late in a run (t = 272,255).
    Controls: the same zero, with r's terms 20 times larger (9 roundings early), is the tail's;
    seed 3100000134's zero, 2.5e-8 before a break meets a front (8 roundings), which is one
    instant in exact arithmetic, is the front's; a zero within the rounding of the meeting itself
    is the edge's; and in exact mode any zero before the meeting is a detachment."""
    pol = FloatPolicy(slope=1.2, speed=8.25).for_run(length=76.86796684118674, time=3.666666666666667,
                                                     height=121.66990777)
    t, r, end, size = 123.97424406367338, 9.901487345587157e-07, 123.97424467808426, 107.11826722808266
    pieces = [(-1.6430170951795793, None, None)]
    meeting = pol.meeting_doubt(-67.61433047755034, 0.75 + 7.500004108297703, end)
    assert 9e-12 < meeting < 1e-11 and end - 123.97424466631395 < pol.slack("t", end)
    found = Zone._zero_along(pol, t, r, pieces, end, None, size, meeting)
    assert found is not None and found[1] is None
    assert abs(found[0] - 123.97424466631395) <= 1e-14 * end            # the exact zero
    assert 150 < (end - found[0]) / found[2] < 200
    assert Zone._zero_along(pol, t, r, pieces, end, None, 20 * size, meeting) is None
    late = 1.6430170951795793 * (end - 3e-11 - t)                      # a zero 3e-11 before the meeting
    assert Zone._zero_along(pol, t, late, pieces, end, None, size, meeting) is None
    # seed 1805000555: the step crosses a downhill break 1.3e-4 before its zero
    pol = FloatPolicy(slope=1 / 300, speed=0.5166666666666667).for_run(
        length=2762.6050995024875, time=55800.00000000001, height=12.133823640833333)
    t, r, end, size = 272253.1446798266, 0.6667063285608936, 272255.59642672, 22.14687373422653
    pieces = [(-0.27192821165817765, 272255.5962927299, -2.2737367544323206e-13),
              (-0.3263141765704583, None, None)]
    meeting = pol.meeting_doubt(-1669.1857446637878, 0.5 + 0.01666666675179254, end)
    assert 5e-9 < meeting < 6e-9 and 3e-7 < end - 272255.5964263928 < pol.slack("t", end)
    found = Zone._zero_along(pol, t, r, pieces, end, None, size, meeting)
    assert found is not None and abs(found[0] - 272255.5964263928) <= 1e-14 * end
    # seed 3100000134, event 83: exact has downhill_at_front at 359.9837463379155
    pol = FloatPolicy(slope=4 / 3, speed=2.002).for_run(length=2.25225, time=1126.125, height=3.0)
    t, r, end = 356.85269366977946, 0.005923352682793315, 359.9837463397258
    rate = -0.0018918087153522497
    size = 3.0378907266626657e-09 * -rate / 1e-12                      # its zero is known to 3.0e-9
    assert Zone._zero_along(pol, t, r, [(rate, None, None)], end, None, size, 0.0) is None
    assert 2e-8 < end - (t + r / -rate) < pol.slack("t", end)
    # exact mode: a zero before the meeting, however close, is a detachment; one at it is not
    exact = tfe.ThickFlow(F(15, 2), F(3, 4), F(6, 5)).policy
    assert exact.meeting_doubt(F(-67), F(33, 4), F(124)) == 0
    one = [(F(-1), None, None)]
    assert Zone._zero_along(exact, F(0), F(1), one, F(1) + F(1, 10**20), None, 0, 0)[0] == 1
    assert Zone._zero_along(exact, F(0), F(1), one, F(1), None, 0, 0) is None


def test_a_detachment_before_its_break_meets_the_tail_comes_before_that_meeting():
    """Seed 716722538's event 46: the detachment precedes the step's meeting with the tail by
    1.18e-8, less than the rounding of time (1.24e-8) within which the queue takes events for one
    instant, and by rank (the tail's event first). The zone's certificate knows better
    (``Zone.precedes``: the meeting less its rounding): the detachment comes first, the sliver
    above it freezes next, and the float run follows the exact one kind for kind (control: the
    tail's meeting lies within the rounding of time of the detachment). Seed 1805000555 does the
    same at its events 133 and 134."""
    sim = _float_run_of(716722538, 45)
    z = sim.state.zones[0]
    tail = z.upper
    assert z.split_at is not None and z.due < z.precedes <= tail.due
    assert tail.due - z.due < sim.policy.slack("t", z.due)
    exact, _ = _kind_for_kind(716722538, 120)
    assert exact[45].kind is tfe.EventKind.DETACHMENT and exact[46].kind is tfe.EventKind.ZONE_FROZEN
    exact, _ = _kind_for_kind(1805000555, 140)
    assert exact[132].kind is tfe.EventKind.DETACHMENT and exact[133].kind is tfe.EventKind.ZONE_FROZEN


def test_a_slow_front_reaching_a_wall_as_a_break_does_is_one_event_at_the_breaks_time():
    """Seed 3100000134's 99th event: a regime-B front moving at -3.96e-6 reaches the closed wall
    at -0.1875 as a downhill break (at -v = -0.002) reaches the front, one instant in exact
    arithmetic (t = 467.9169570061219). In floats the break reaches the front 7e-14 from the
    wall, within the rounding of the front's place there (2.3e-12), and its own arrival would come
    1.78e-8 later (within the rounding of time): one event, the front's arrival, now at the
    break's time, so that the wall reflects the break on time. A front 1e-9 from the wall when
    the break reaches it (400 times its rounding) is not there yet (control)."""
    scen = fuzzgen.scenario(3100000134, tfe)
    sims = [tfe.Simulation(tfe.ThickFlow(*s["model"]), **s["kwargs"]) for s in (scen, fuzzgen.floated(scen))]
    for sim in sims:
        sim.run_events(98)
    exact, approx = sims
    front = approx.state.zones[0].lower
    assert front.regime is Regime.B and -4e-6 < front.speed < -3.9e-6
    pol, at = approx.policy, approx.state.far.at
    late = 467.916957023958                           # the front's own arrival, in floats
    (te, ke, _), (tf, kf, _) = exact.scheduled()[0], approx.scheduled()[0]
    assert ke is kf is tfe.EventKind.FRONT_AT_CLOSED_WALL
    assert abs(tf - float(te)) <= 1e-9 < late - float(te) < pol.slack("t", late)
    within = pol.place_rounding(at, front.speed, tf)
    assert 5e-14 < front.x(tf) - at < 1e-13 < within < 3e-12
    e, f = exact.step(), approx.step()
    assert abs(f.time - float(e.time)) <= 1e-9
    e, f = exact.step(), approx.step()              # the break's reflection, on time
    assert e.kind is f.kind is tfe.EventKind.DOWNHILL_AT_CLOSED_WALL
    assert abs(f.time - float(e.time)) <= 1e-9
    assert exact.policy.place_rounding(F(-3, 16), F(-1, 10**6), F(468)) == 0


def test_a_deficit_within_the_rounding_of_its_ground_slope_is_the_one_emitted():
    """Seed 3100000134's 76th event: a regime-B front reads a ground slope g' = 0.384845 off two
    heights (known to 2.95e-10) and, at s = -0.0019965, emits D = 9.459043576778e-4, where it
    emitted 9.459043576629e-4 (the same in exact arithmetic: the loop front -> wall -> front
    carried a reading of the same slope 1.3e-11 off at event 60). They differ by 1.6e-11 of
    themselves, beyond OFFSET_RELATIVE, but within the deficit's rounding from g' (2.9e-13,
    ``laws.front_deficit_rounding``): no new uphill break, and the float run follows the exact
    one kind for kind through 400 events. A deficit 1e-9 of itself off is a new one (control);
    a slope a law gave has no rounding, and exact mode none at all."""
    m = tfe.ThickFlow(0.002, 2.0, 4 / 3)
    pol = m.policy.for_run(length=2.25225, time=1126.125, height=3.0)
    s, g_rounding = -0.0019965424387597876, 2.9518046902232606e-10
    new, old = 0.0009459043576778316, 0.0009459043576628776
    rounding = laws.front_deficit_rounding(m, s, g_rounding)
    assert 2.5e-13 < rounding < 3.5e-13
    assert not pol.same_offset(new, old)
    assert pol.same_offset(new, old, rounding)
    assert not pol.same_offset(old * (1 + 1e-9), old, rounding)
    assert laws.front_deficit_rounding(m, s, 0.0) == 0
    ex = tfe.ThickFlow(F(1, 500), F(2), F(4, 3))
    assert laws.front_deficit_rounding(ex, F(-1, 500), 0) == 0
    assert not ex.policy.same_offset(F(1, 1000), F(1, 1000) + F(1, 10**30), 0)
    _kind_for_kind(3100000134, 400)


@pytest.mark.parametrize("seed, events", [(900006228, 264), (1805000555, 400)])
def test_a_float_run_keeps_every_invariant_to_the_rounding_of_its_readings(seed, events):
    """``check=True`` judges a float run with its own number policy: a slope read off two heights
    is known to twice their allowance over its width. Seed 900006228 lays a stretch 3.6e-6 wide
    from h = -2.3e-13 (0 in exact arithmetic) to 1.2e-6, which reads 1.4e-7 of itself above
    theta_f; seed 1805000555 one 7e-5 wide 4.4e-10 above. Both were false alarms; the runs keep
    every invariant to the end (``tests/test_check_invariants.py`` has the controls)."""
    scen = fuzzgen.floated(fuzzgen.scenario(seed, tfe))
    sim = tfe.Simulation(tfe.ThickFlow(*scen["model"]), check=True, **scen["kwargs"])
    while sim.event_count < events and sim.next_event_time() <= scen["horizon"]:
        sim.step()
    assert sim.event_count == events


def test_a_stretch_that_empties_within_rounding_of_no_width_leaves_no_bare_ground():
    """Seed 6444153389's 25th event: an uphill break reaches a regime-B tail at -82.50272727272711
    and the stretch below it, to the next break at -82.50272727272713 (one place in exact
    arithmetic, -90753/1100), is empty. Its far end within the rounding of lengths (1.4e-8) is the
    tail's place: the tail's next trail starts where the ground written ends, and a front there
    reads the trail (h = 3.5749), not the ground under the zone 1.65 below it, with a break
    1.4e-14 ahead (without the rule). A far end beyond the rounding stays where it is (control);
    exact mode keeps it as it is."""
    sim = _float_run_of(6444153389, 25)
    state = sim.state
    x, end = -82.50272727272711, -82.50272727272713
    tail = state.zones[0].upper
    assert tail.x(sim.time) == x and tail.trail[0] == x
    assert state.ground.breaks_around(x)[0] == x
    assert state.ground.value_left(x) == pytest.approx(1.9249090909, abs=1e-9)     # under the zone
    assert state.static_ahead(state.zones[0], x, sim.time) == (tail.trail[1], tail.trail[2], None, 0)
    assert abs(tail.trail[1] - 3.5749090909) <= 1e-9
    # the rule, and a control beyond the rounding of lengths
    assert state.snap(end, [x]) == x
    far = x - 2 * state.policy.slack("x", x)
    assert state.snap(far, [x]) == far
    exact = tfe.Simulation(tfe.ThickFlow(F(3, 10), F(1), F(1, 2)), r0=F(1)).state
    assert exact.snap(F(-90753, 1100) - F(1, 10**15), [F(-90753, 1100)]) == F(-90753, 1100) - F(1, 10**15)


def test_a_front_on_a_break_it_has_read_is_on_the_next_within_the_rounding_of_its_place():
    """Seed 6444153915's 165th event: a zone freezes at -0.23345117845175511, 8.2e-14 below the
    start of its tail's trail, and writes the sliver between over the cliff beside it. The front
    of the zone above (regime B, -10) stands on the sliver's upper end, a break it has read (its
    slope, off two heights 8.2e-14 apart, is theta_f within their rounding): the break ahead lies
    within the rounding of its place (5.1e-9), and less than it moves in one ulp of t = 215.9. It
    is put on that break and reads the ground beyond it, and the float run follows the exact one
    kind for kind through 400 events (it met the break 200 times at one instant). A front whose
    next break lies beyond that rounding stays where it is (control)."""
    sim = _float_run_of(6444153915, 165)
    state, t = sim.state, sim.time
    front = state.zones[0].lower
    x = front.x(t)
    g_val, g_slope, nxt, g_rounding = state.static_ahead(None, x, t)
    assert x == -0.2334511784516735 and nxt == -0.23345117845175511
    assert front.regime is Regime.B and front.speed == -10.0 and front.ahead == g_slope == 0.5
    assert not front._unread(state, t, x, g_val, g_slope, g_rounding)
    assert x - nxt < 1e-13 < front._place_rounding(state, t, x)
    assert t + (x - nxt) / front.speed == t                        # time cannot move on to it
    e = sim.step()
    assert e.kind is tfe.EventKind.FRONT_AT_STATIC_BREAK and e.x == nxt
    assert front.ahead == state.static_ahead(None, nxt, t)[1] != 0.5
    assert sim.step().kind is tfe.EventKind.INFLOW_CHANGE
    # control: on that break, the next one (at -1.0936) is far beyond the rounding of its place
    x0 = front.x0
    front._onto_break_ahead(state, sim.time)
    assert front.x0 == x0
    _kind_for_kind(6444153915, 400)


def test_a_split_within_the_rounding_of_its_place_of_an_uphill_break_is_on_that_break():
    """Seed 6444154478's 355th event: r reaches 0 on a downhill break (speed -2500) as it crosses
    the lowest uphill break of the zone, at -27082025/12012 in exact arithmetic, where h_x drops
    from theta_f = 2 to -443. In floats the zero lies 6.3e-9 above that break (uphill), within the
    rounding of its place (6.8e-7), and ``Family.split`` ends the break at the split: without the
    rule, the part below reads h off the segment of slope 2, the part above off the steep one,
    2.8e-6 lower (beyond r_slack, 1.9e-6), and the new front stood below the ground the new tail
    laid: "the front meets a cliff other than by reaching its foot". Put on the break, both
    parts read the same h there; the float run follows the exact one kind for kind to its cap.
    A split beyond the rounding of any uphill break stays where it is (control); exact mode
    ends only a break at the split itself."""
    sim = _float_run_of(6444154478, 354)
    state = sim.state
    z = state.zones[0]
    t, x = z.due, z.split_at
    assert z.split_speed == -2500.0
    brk = z.up.x_of(z.up.lowest, t)
    within = z.split_rounding(state, x, t)
    assert 4e-9 < x - brk < 7e-9 < within < 7e-7
    m = state.model
    gap = z.h_at(m, x, t, 0) - z.h_at(m, x, t, 1)      # the two sides at the zero's own place
    assert gap > state.r_slack(z.h_at(m, x, t, 0), t) > 1e-6     # a cliff beyond rounding
    at_break = abs(z.h_on(m, z.up.lowest, t, 0) - z.h_on(m, z.up.lowest, t, 1))
    assert at_break < 1e-8 < gap / 100                                   # within the rounding of q
    # the rule: the break the split ends, within the rounding of the split's place
    assert z.ended_uphill_breaks(state, x, t) == [brk]
    assert state.snap(x, z.ended_uphill_breaks(state, x, t), within) == brk
    e = sim.step()
    assert e.kind is tfe.EventKind.DETACHMENT and e.x == brk
    assert [sim.step().kind for _ in range(2)] == [tfe.EventKind.ZONE_FROZEN, tfe.EventKind.FRONT_AT_CLIFF]
    # control: a split beyond the rounding of lengths of every uphill break stays where it is
    far = brk - 3 * state.policy.slack("x", brk)
    assert _float_run_of(6444154478, 354).state.zones[0].ended_uphill_breaks(state, far, t) == []
    # exact mode: only a break at the split itself
    scen = fuzzgen.scenario(6444154478, tfe)
    exact = tfe.Simulation(tfe.ThickFlow(*scen["model"]), **scen["kwargs"])
    exact.run_events(354)
    ze = exact.state.zones[0]
    te, xe = ze.due, ze.split_at
    assert xe == F(-27082025, 12012) and ze.ended_uphill_breaks(exact.state, xe, te) == [xe]
    assert ze.ended_uphill_breaks(exact.state, xe - F(1, 10**12), te) == []
    _kind_for_kind(6444154478, 400)


def test_a_tail_that_collapses_below_a_split_leaves_no_old_ground_under_the_new_front():
    """Seed 135's 269th event, in float: a detachment 1.9e-9 above the foot of a cliff at
    x = -7.43416666667045 (on it in exact arithmetic), within the rounding of lengths of it but not
    of its own place. Below the split nothing rolls, and the tail collapses to the closed wall.
    Its stretch started on the cliff's foot, leaving the sliver between the foot and the split
    unwritten: the new front read the old ground there, 11.5 below its zone's surface. It went on
    in regime B with r = 2.87 at it (``check=True`` refused the state), and a front_at_cliff
    exact runs do not have. The stretch may start on a break beyond its edge only; the run now
    follows exact kind for kind and keeps every invariant."""
    exact, approx = _kind_for_kind(135, 275)
    assert approx[268].kind is tfe.EventKind.DETACHMENT and approx[269].kind is tfe.EventKind.ZONE_FROZEN
    sim = _float_run_of(135, 269)
    state, t = sim.state, sim.time
    front = state.zones[-1].lower
    x, foot = front.x(t), -7.43416666667045
    assert x == -7.434166664786005
    assert state.snap(x, [foot]) == foot                # within the rounding of lengths of the foot
    assert state.ground.breaks_around(x)[0] == x        # the stretch written reaches the split
    z = state.zones[-1]
    assert state.ground.value_left(x) == pytest.approx(z.h_at(sim.model, x, t, 0), abs=1e-9)
    assert abs(z.edge_state(sim.model, 0, t)[4]) <= state.r_slack(z.h_at(sim.model, x, t, 0), t)
    checked = tfe.Simulation(tfe.ThickFlow(*fuzzgen.floated(fuzzgen.scenario(135, tfe))["model"]), check=True,
                             **fuzzgen.floated(fuzzgen.scenario(135, tfe))["kwargs"])
    assert len(checked.run_events(275)) == 275
