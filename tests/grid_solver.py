"""An independent first-order finite-volume solver for the thick-flow sandpile equations.

It exists to check the exact event engine (docs/model.md §6), so it shares no code with
``thickflow_events`` and knows none of the boundary laws of docs/model.md §3: it only
discretises the equations (docs/model.md §1) on x in [-L, 0]:

    r_t - v r_x = v_u (h_x - theta_f),   h_t = -v_u (h_x - theta_f)   where r > 0,
    h_t = 0                                                             where r = 0.

Grid: ``n_cells`` cells of width dx = L / n_cells; cell i is [-L + i dx, -L + (i+1) dx]
and cell n_cells - 1 touches the inflow wall x = 0. r and h are cell averages.

One step of length dt (explicit, all from the state at the start of the step):

1. Transport (upwind from the right). Grains move left at speed v, so the flux through
   the right face of cell i is v r_{i+1}, with r_{n_cells} = r0(t + dt/2) at the wall:
   r*_i = r_i + (v dt / dx)(r_{i+1} - r_i) - [left-face flux]. Through x = -L the flux
   is v r_0 for ``far="floor"`` and ``far="open_edge"`` (it is counted as outflow),
   and 0 for ``far="closed_wall"``. Since v dt / dx <= cfl <= 1, r* >= 0.
2. Slope (upwind from the left, because h information moves uphill at +v_u):
   s_i = (h_i - h_{i-1}) / dx, with a ghost value h_{-1}:
   - floor: h0(-L - dx/2), the undisturbed initial profile continued;
   - open_edge: 2 h_edge - h_0 with h_edge = h0(-L), so that h(-L) = h_edge exactly;
   - closed_wall: none needed, see step 3.
3. Exchange e_i = dt v_u (theta_f - s_i), moved from r* to h:
   - e > 0 (below repose) deposits min(e, r*): never more grains than are rolling;
   - e < 0 (above repose) erodes -e, but only where r* > r_min (``r_min = 0`` by default): a
     static pile is frozen. A threshold r_min > 0 is the activation of a metastable slope
     (docs/model.md §3.7): without it, the numerical precursor that smears a front ahead of
     itself erodes such a slope at once, and the front runs at the grid speed dx / dt;
   - closed_wall: cell 0 deposits all of r*_0, the discrete form of r(-L) = 0 (the grains
     stopped by the wall come to rest against it; a finite capacity there would pile them up
     as a rolling reservoir instead of reflecting them as a step in h).
   The exchange moves grains between r and h, so r + h changes only by the transport
   fluxes: dx sum(r + h) grows by exactly (inflow - outflow) up to rounding.

dt = cfl dx / max(v, v_u). The scheme converges slowly: numerical diffusion smears jumps over
a width ~ sqrt(dx t), so near fronts errors fall like dx^(1/2) (tests/test_grid_solver.py
measures orders 0.35 to 0.5 for the paper's problem). It also damps the closed-wall
oscillation of docs/model.md §3.5, which the exact solution does not; the damping per period is
roughly proportional to dx. h0 is taken as given: slopes above theta_f are not rejected, they
stay frozen until grains roll over them and then erode.

Cost: O(n_cells) numpy work per step, O(n_cells^2 / cfl) for a run to a fixed time.
"""

from __future__ import annotations

import math
from typing import Callable, Optional, Tuple, Union

import numpy as np

__all__ = ["GridSolver", "FAR_BOUNDARIES"]

FAR_BOUNDARIES = ("floor", "open_edge", "closed_wall")


def _positive(name: str, value: float) -> float:
    value = float(value)
    if not (value > 0 and math.isfinite(value)):
        raise ValueError(f"{name} must be a positive finite number (got {value!r})")
    return value


class GridSolver:
    """First-order finite-volume solver on [-L, 0]; see the module docstring for the scheme.

    Parameters: ``v``, ``v_u``, ``theta_f`` as in docs/model.md; ``L`` the domain length;
    ``n_cells`` the number of cells; ``cfl`` in (0, 1]; ``h0`` a vectorised callable giving
    the initial static profile (default 0), sampled at cell centres; ``inflow`` a callable
    r0(t) >= 0 or a constant; ``far`` one of "floor", "open_edge", "closed_wall"; ``r_min``
    the erosion threshold (>= 0, see step 3); ``r_init`` a vectorised callable giving the rolling
    layer at t = 0 (default 0), averaged over each cell from samples.

    >>> s = GridSolver(0.3, 1.0, 0.5, L=4.0, n_cells=40, inflow=1.0)
    >>> s.run_until(2.0)
    >>> abs(s.mass() - s.inflow_mass()) < 1e-12
    True
    """

    def __init__(
        self,
        v: float,
        v_u: float,
        theta_f: float,
        *,
        L: float,
        n_cells: int,
        cfl: float = 0.9,
        h0: Optional[Callable[[np.ndarray], np.ndarray]] = None,
        inflow: Union[float, Callable[[float], float]] = 1.0,
        far: str = "floor",
        r_min: float = 0.0,
        r_init: Optional[Callable[[np.ndarray], np.ndarray]] = None,
    ) -> None:
        self.v = _positive("v", v)
        self.v_u = _positive("v_u", v_u)
        self.theta_f = _positive("theta_f", theta_f)
        self.L = _positive("L", L)
        if int(n_cells) != n_cells or n_cells < 2:
            raise ValueError(f"n_cells must be an integer >= 2 (got {n_cells!r})")
        if not (0 < cfl <= 1):
            raise ValueError(f"cfl must lie in (0, 1] (got {cfl!r})")
        if far not in FAR_BOUNDARIES:
            raise ValueError(f"far must be one of {FAR_BOUNDARIES} (got {far!r})")
        self.far = far
        self.n_cells = int(n_cells)
        self.dx = self.L / self.n_cells
        self.dt = float(cfl) * self.dx / max(self.v, self.v_u)
        self.x = -self.L + (np.arange(self.n_cells) + 0.5) * self.dx

        if h0 is None:
            h0 = lambda x: np.zeros_like(x)  # noqa: E731
        self.h0 = np.asarray(h0(self.x), dtype=np.float64) * np.ones(self.n_cells)
        self._h_ghost = float(np.asarray(h0(np.array([-self.L - 0.5 * self.dx])))[0])
        self.h_edge = float(np.asarray(h0(np.array([-self.L])))[0])

        if callable(inflow):
            self._r0 = inflow
        else:
            r0 = float(inflow)
            if not (r0 >= 0 and math.isfinite(r0)):
                raise ValueError(f"inflow must be >= 0 (got {inflow!r})")
            self._r0 = lambda t: r0

        self.r_min = float(r_min)
        if not (self.r_min >= 0 and math.isfinite(self.r_min)):
            raise ValueError(f"r_min must be a finite number >= 0 (got {r_min!r})")
        self.r = np.zeros(self.n_cells)
        if r_init is not None:                     # cell averages from 8 samples in each cell
            sub = (np.arange(8) + 0.5) / 8 - 0.5
            samples = np.asarray(r_init(self.x[:, None] + sub[None, :] * self.dx), dtype=np.float64)
            self.r = np.maximum(samples.mean(axis=1), 0.0)
        self.h = self.h0.copy()
        self.time = 0.0
        self._inflow_mass = 0.0
        self._outflow = 0.0

    # -- the scheme -------------------------------------------------------------------

    def _ghost(self) -> float:
        if self.far == "floor":
            return self._h_ghost
        if self.far == "open_edge":
            return 2.0 * self.h_edge - self.h[0]
        return self.h[0]  # closed_wall: unused, cell 0 deposits all its grains (step 3)

    def step(self, dt: Optional[float] = None) -> float:
        """Advance by one step of length ``dt`` (default and maximum: self.dt); return it."""
        dt = self.dt if dt is None else float(dt)
        if not (0 < dt <= self.dt * (1 + 1e-12)):
            raise ValueError(f"dt must lie in (0, {self.dt}] (got {dt!r})")
        r0 = float(self._r0(self.time + 0.5 * dt))
        if not (r0 >= 0 and math.isfinite(r0)):
            raise ValueError(f"inflow r0(t) must be >= 0 (got {r0!r} at t={self.time + 0.5 * dt})")
        r, h = self.r, self.h
        nu = self.v * dt / self.dx

        # 1. transport: flux v r through each face, upwind from the right
        face = np.empty(self.n_cells + 1)  # face[i]: leftward flux * dt/dx, x = -L + i dx
        face[1:-1] = nu * r[1:]
        face[-1] = nu * r0
        face[0] = 0.0 if self.far == "closed_wall" else nu * r[0]
        r_star = r + face[1:] - face[:-1]  # >= 0: a convex combination since nu <= 1

        # 2. slope, upwind from the left
        h_left = np.empty(self.n_cells)
        h_left[0] = self._ghost()
        h_left[1:] = h[:-1]
        slope = (h - h_left) / self.dx

        # 3. exchange: deposit (limited by the grains present) or erode (only where rolling)
        e = dt * self.v_u * (self.theta_f - slope)
        e = np.where(e > 0, np.minimum(e, r_star), np.where(r_star > self.r_min, e, 0.0))
        if self.far == "closed_wall":
            e[0] = r_star[0]  # r(-L) = 0: every grain reaching the wall comes to rest there
        self.r = r_star - e  # >= 0 since e <= r_star
        self.h = h + e

        self._inflow_mass += float(face[-1]) * self.dx
        self._outflow += float(face[0]) * self.dx
        self.time += dt
        return dt

    def run_until(self, t: float) -> None:
        """Step until ``time == t`` exactly; the last step is shortened to land on t."""
        t = float(t)
        if t < self.time:
            raise ValueError(f"t ({t}) must not be earlier than the current time ({self.time})")
        while t - self.time > 1e-12 * max(1.0, t):
            self.step(min(self.dt, t - self.time))
        self.time = t

    # -- observables ------------------------------------------------------------------

    def state(self) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return copies of (cell centres, r, h)."""
        return self.x.copy(), self.r.copy(), self.h.copy()

    def front(self, threshold: float = 0.0) -> Optional[float]:
        """Centre of the leftmost cell with r > threshold, or None if there is none."""
        idx = np.flatnonzero(self.r > threshold)
        return float(self.x[idx[0]]) if idx.size else None

    def mass(self) -> float:
        """Grains added to the domain: dx * sum(r + h - h0), so 0 at t = 0 with no rolling layer."""
        return float(self.dx * (np.sum(self.r) + np.sum(self.h - self.h0)))

    def inflow_mass(self) -> float:
        """Grains fed through x = 0 so far: sum of v r0(t + dt/2) dt over the steps taken."""
        return self._inflow_mass

    def outflow(self) -> float:
        """Grains that left through x = -L so far (always 0 for a closed wall)."""
        return self._outflow
