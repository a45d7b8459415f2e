"""Sweeps: a grid of parameter points, measured by the engine at the Nth stall, on any executor."""

import csv
import io
from concurrent.futures import Executor, ProcessPoolExecutor, ThreadPoolExecutor
from fractions import Fraction

import pytest

from thickflow_events.analytic import PouringSolution
from thickflow_events.errors import UnsupportedRegimeError
from thickflow_events.sweep import (DEFAULTS, OBSERVABLES, grid_points, measure, sweep,
                                    write_csv)

GRID = {"v": [Fraction(1, 10), Fraction(3, 10), Fraction(1, 2)], "r0": [1, 2]}


def slope_gap(sim, stalls):
    """A custom top-level observable: theta_f minus the slope at the wall."""
    return sim.model.theta_f - sim.profiles()[1].slope(sim.model.zero, side="left")


def refuse(sim, stalls):
    """An observable that refuses, as the engine does where its laws stop."""
    raise UnsupportedRegimeError(law="test law (docs/model.md §3.6)", detail="refused on purpose",
                                 time=stalls[-1].time, x=stalls[-1].x)


class RecordingExecutor(Executor):
    """Runs submissions at once and remembers them."""

    def __init__(self):
        self.calls = []

    def submit(self, fn, *args, **kwargs):
        from concurrent.futures import Future
        self.calls.append(fn)
        f = Future()
        f.set_result(fn(*args, **kwargs))
        return f


def test_grid_points_are_the_product_in_key_order():
    """A dict grid is the Cartesian product, last key fastest; a list of dicts is taken as given."""
    assert grid_points({"v": [1, 2], "r0": [3, 4, 5]}) == [
        {"v": 1, "r0": 3}, {"v": 1, "r0": 4}, {"v": 1, "r0": 5},
        {"v": 2, "r0": 3}, {"v": 2, "r0": 4}, {"v": 2, "r0": 5}]
    assert grid_points({"r0": 2, "stall": [1, 2]}) == [{"r0": 2, "stall": 1}, {"r0": 2, "stall": 2}]
    assert grid_points([{"v_u": 3}, {"theta_f": 1}]) == [{"v_u": 3}, {"theta_f": 1}]


@pytest.mark.parametrize("grid,error,word", [
    ({"speed": [1]}, ValueError, "speed"),
    ({"v": []}, ValueError, "'v' is empty"),
    ([{"v": 1}, 3], TypeError, "grid point 1"),
    ([{"R0": 1}], ValueError, "'R0'"),
])
def test_bad_grids_are_refused_naming_the_problem(grid, error, word):
    """An unknown parameter, an empty list or a non-dict point raises, naming it."""
    with pytest.raises(error, match=word):
        grid_points(grid)


def test_observables_equal_the_closed_forms_exactly():
    """At the Nth stall: lambda (measured spacing), x_N, the wall slope (eq. 12), t_{2N-1}, h(0) all exact."""
    n = 12
    rows = sweep(GRID, observables=list(OBSERVABLES), stall=n)
    assert len(rows) == 6
    for row, point in zip(rows, grid_points(GRID)):
        sol = PouringSolution(row["v"], row["v_u"], row["theta_f"], row["r0"])
        assert row["v"] == point["v"] and row["r0"] == point["r0"] and row["stall"] == n
        assert (row["v_u"], row["theta_f"]) == (DEFAULTS["v_u"], DEFAULTS["theta_f"])
        assert row["layer_width"] == sol.layer_width
        assert row["front"] == sol.stall_position(n) == sol.event_x(2 * n - 1)
        assert row["time"] == sol.event_time(2 * n - 1)
        assert row["wall_slope"] == sol.slope(n)
        assert row["emitted_slope"] == sol.slope(n + 1)
        assert row["wall_height"] == sol.h(0, row["time"])
        assert row["front_speed"] == -row["v"] * row["v_u"] / sol.V(n)
        assert row["mass"] == sol.mass(row["time"])
        assert row["events"] == 2 * n - 1
        assert all(isinstance(row[k], Fraction) for k in ("layer_width", "front", "wall_slope", "time"))


def test_layer_width_is_proportional_to_r0():
    """The measured layer width scales with r0 (the abstract: 'space periods are proportional to r0')."""
    rows = sweep({"r0": [1, 2, 3, Fraction(7, 2)]}, ["layer_width"], stall=5)
    widths = [row["layer_width"] / row["r0"] for row in rows]
    assert len(set(widths)) == 1


def test_process_pool_gives_exactly_the_serial_result():
    """A ProcessPoolExecutor(max_workers=2) returns the same rows, in the same order, as a serial run."""
    observables = ["layer_width", "front", "wall_slope", "time", slope_gap]
    serial = sweep(GRID, observables, stall=30)
    with ProcessPoolExecutor(max_workers=2) as pool:
        parallel = sweep(GRID, observables, stall=30, executor=pool)
    assert parallel == serial
    assert [list(row) for row in parallel] == [list(row) for row in serial]
    assert all(row["slope_gap"] == row["theta_f"] - row["wall_slope"] for row in serial)


def test_thread_pool_and_a_list_of_points():
    """Any Executor works; a list of dicts gives rows in its order, with 'stall' per point."""
    points = [{"r0": 2, "stall": 3}, {"v": Fraction(1, 2)}, {"stall": 1}]
    with ThreadPoolExecutor(max_workers=2) as pool:
        rows = sweep(points, ["front"], stall=2, executor=pool)
    assert [row["stall"] for row in rows] == [3, 2, 1]
    assert [row["front"] for row in rows] == [Fraction(-78, 5), Fraction(-6), Fraction(-13, 5)]


def test_dask_executor_gives_the_serial_result():
    """A dask.distributed cluster's executor returns exactly the serial rows."""
    distributed = pytest.importorskip("dask.distributed")
    serial = sweep(GRID, ["layer_width", "front"], stall=4)
    with distributed.LocalCluster(n_workers=1, processes=False, dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        rows = sweep(GRID, ["layer_width", "front"], stall=4, executor=client.get_executor())
    assert rows == serial


def test_bad_values_raise_before_any_work_is_submitted():
    """Every point is validated first: a bad value raises naming it, and nothing was submitted."""
    executor = RecordingExecutor()
    with pytest.raises(ValueError, match="theta_f"):
        sweep({"theta_f": [Fraction(1, 2), -1]}, executor=executor)
    with pytest.raises(TypeError, match="r0"):
        sweep({"r0": [1, "2"]}, executor=executor)
    with pytest.raises(ValueError, match="stall"):
        sweep({"stall": [1, 0]}, executor=executor)
    with pytest.raises(ValueError, match="unknown observable 'lambda'"):
        sweep({"r0": [1]}, ["lambda"], executor=executor)
    with pytest.raises(ValueError, match="on_error"):
        sweep({"r0": [1]}, on_error="ignore", executor=executor)
    assert executor.calls == []
    assert len(sweep({"r0": [1, 2]}, ["front"], stall=1, executor=executor)) == 2
    assert len(executor.calls) == 2


def test_an_unsupported_regime_is_raised_or_recorded_across_processes():
    """An UnsupportedRegimeError in a worker is raised again naming the point, or recorded in 'error'."""
    with ProcessPoolExecutor(max_workers=2) as pool:
        with pytest.raises(UnsupportedRegimeError, match="refused on purpose") as info:
            sweep({"r0": [1, 2]}, ["front", refuse], stall=2, executor=pool)
        assert "sweep point {'r0': 1}" in str(info.value) and info.value.time == Fraction(143, 5)
        rows = sweep({"r0": [1, 2]}, ["front", refuse], stall=2, executor=pool, on_error="record")
    assert [row["front"] for row in rows] == [None, None]
    assert all("refused on purpose" in row["error"] for row in rows)


def test_float_mode():
    """exact=False (or float values) gives float rows close to the exact ones."""
    exact = sweep({"r0": [1, 2]}, ["layer_width", "wall_slope"], stall=20)
    floats = sweep({"r0": [1.0, 2.0]}, ["layer_width", "wall_slope"], stall=20, exact=False)
    for e, f in zip(exact, floats):
        assert isinstance(f["layer_width"], float)
        assert f["layer_width"] == pytest.approx(float(e["layer_width"]), rel=1e-9)
        assert f["wall_slope"] == pytest.approx(float(e["wall_slope"]), rel=1e-9)


def test_measure_is_one_row():
    """measure() is the work item: one point's row, the same as sweep's."""
    assert measure({"r0": 2}, ["front"], stall=3) == sweep({"r0": [2]}, ["front"], stall=3)[0]


def test_csv_writes_exact_values_as_fractions():
    """write_csv writes p/q strings that read back to the exact values."""
    rows = sweep(GRID, ["layer_width", "wall_slope"], stall=7)
    out = io.StringIO()
    write_csv(rows, out)
    back = list(csv.DictReader(io.StringIO(out.getvalue())))
    assert list(back[0]) == ["v", "v_u", "theta_f", "r0", "stall", "layer_width", "wall_slope"]
    assert back[1]["wall_slope"] == "38/77" and back[0]["v"] == "1/10"
    for row, text in zip(rows, back):
        assert all(Fraction(text[k]) == row[k] for k in row)
