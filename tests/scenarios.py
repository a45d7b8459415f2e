"""Random scenarios for the stress and grid tests: sub-critical piles and inflow schedules."""

from fractions import Fraction


def rational(rng, lo, hi, den=8):
    """A random rational in [lo, hi] with denominator up to ``den``."""
    d = rng.randint(1, den)
    return Fraction(rng.randint(int(lo * d), int(hi * d)), d)


def random_pile(rng, theta_f, max_points=4):
    """A continuous pile [(x0, h0), ..., (0, hN)] with every slope in [-theta_f, theta_f]."""
    n = rng.randint(1, max_points)
    xs = sorted({-rational(rng, 1, 12) for _ in range(n - 1)})
    xs.append(Fraction(0))
    h = rational(rng, 0, 2)
    pts = [(xs[0], h)]
    for a, b in zip(xs, xs[1:]):
        slope = theta_f * rational(rng, -1, 1, 6)
        h = h + slope * (b - a)
        pts.append((b, h))
    return pts


def random_inflow(rng, max_points=4):
    """A schedule of steps and ramps from t = 0, with stops and restarts, values >= 0."""
    pts = [(Fraction(0), rational(rng, 1, 3, 4))]
    t = Fraction(0)
    for _ in range(rng.randint(0, max_points)):
        t = t + rational(rng, 1, 25, 4)
        kind = rng.choice(["step", "ramp", "stop", "hold"])
        q = pts[-1][1]
        if kind == "step":
            pts += [(t, q), (t, rational(rng, 0, 3, 4))]
        elif kind == "ramp":
            pts.append((t, rational(rng, 0, 3, 4)))
        elif kind == "stop":
            pts += [(t, q), (t, Fraction(0))]
        else:
            pts.append((t, q))
    # a ramp that starts from zero is refused by the laws; keep most schedules inside them
    return pts


def random_model_args(rng):
    """(v, v_u, theta_f) as positive rationals."""
    return rational(rng, 1, 20, 10) / 10, rational(rng, 5, 20, 5) / 10, rational(rng, 1, 10, 5) / 10
