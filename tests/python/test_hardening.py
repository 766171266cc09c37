"""Hardening: limits, interrupts, threads, huge grids, and a seeded fuzz of
every public function (hypothesis): each call returns a valid result or raises
ValueError / TypeError / IndexError with a message; never a crash or a hang."""

from __future__ import annotations

import math
import subprocess
import sys
import threading
import time

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import atstar
import atstar.sim as sim
from atstar.follow import FollowerConfig

ALLOWED = (ValueError, TypeError, IndexError)
FUZZ = settings(max_examples=150, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
CASES = {"count": 0}


def test_max_expansions_status():
    free = np.ones((300, 300), bool)
    free[:299, 150] = False
    a = atstar.AStar(jump_points=False, max_expansions=100)
    assert a.search(free, (0, 0), (0, 299)) is None
    assert a.status == "limit" and a.expansions == 100 and a.max_expansions == 100
    b = atstar.AStar()
    assert b.status is None and b.max_expansions is None
    assert b.search(free, (0, 0), (0, 299)) is not None and b.status == "found"
    assert b.search(free[:, :150], (0, 0), (0, 149)) is not None
    closed = free.copy()
    closed[299, 150] = False
    assert b.search(closed, (0, 0), (0, 299)) is None and b.status == "unreachable"
    assert atstar.astar(free, (0, 0), (0, 299), max_expansions=5) is None
    with pytest.raises(ValueError, match="max_expansions"):
        atstar.AStar(max_expansions=0)
    with pytest.raises(TypeError, match="max_expansions"):
        atstar.astar(free, (0, 0), (0, 1), max_expansions=2.5)


_CTRL_C = """
import os, signal, sys, threading, time
import numpy as np
import atstar
signal.signal(signal.SIGINT, signal.default_int_handler)
rng = np.random.default_rng(0)
free = np.ones((3000, 3000), bool)
cost = rng.uniform(1.0, 20.0, free.shape)  # weighted: no jumps, a long search (seconds)
sent = []
def ctrl_c():
    sent.append(time.perf_counter())
    os.kill(os.getpid(), signal.SIGINT)
threading.Timer(0.3, ctrl_c).start()
try:
    atstar.astar(free, (0, 0), (2999, 2999), cost=cost)
except KeyboardInterrupt:
    print(f"interrupted {time.perf_counter() - sent[0]:.3f}")
    sys.exit(0)
print("finished" if sent else "finished before Ctrl-C")
sys.exit(1)
"""


def test_ctrl_c_interrupts_a_long_search_within_a_second():
    # In a fresh interpreter: signal handling is process-wide state, and a test run's worker process is
    # shared with whatever ran before (a library that installed its own SIGINT handler there would swallow
    # the Ctrl-C: on a clean clone's CI run the search once went on to its end).
    done = subprocess.run([sys.executable, "-c", _CTRL_C], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, (done.stdout, done.stderr[-2000:])
    waited = float(done.stdout.split()[-1])
    assert waited < 1.0, f"Ctrl-C took {waited:.2f} s to stop the search"


def test_huge_grids():
    free = np.zeros((20000, 20000), dtype=bool)  # 400 MB; the workspace is mapped lazily
    free[19999, :] = True
    free[19000:, 0] = True
    path = atstar.astar(free, (19000, 0), (19999, 19999))
    assert path is not None and len(path) == 999 + 19999 + 1
    del free
    too_big = np.lib.stride_tricks.as_strided(np.ones(50000, bool), shape=(50000, 50000), strides=(0, 1))
    with pytest.raises(ValueError, match="more than the 2"):
        atstar.astar(too_big, (0, 0), (1, 1))
    with pytest.raises(ValueError, match="more than the 2"):
        atstar.thin(too_big)


def test_threads_give_serial_results():
    rng = np.random.default_rng(5)
    grids = [atstar.maps.random_obstacles((120, 160), seed=i) for i in range(8)]
    for g in grids:
        g[0, 0] = g[-1, -1] = g[60, 0] = True
    windows = [atstar.maps.random_obstacles((50, 50), rectangles=4, discs=2, max_size=12, seed=100 + i) for i in range(8)]
    for w in windows:
        w[24:27, 0:2] = True
        w[20:30, 49] = True

    def work(i):
        out = []
        for _ in range(5):
            out.append(atstar.astar(grids[i], (0, 0), (119, 159)))
            out.append(atstar.thin(grids[i], [(0, 0), (119, 159)]))
            plan = atstar.ATStarPlanner().plan(windows[i], (25, 0), (25, 49), prev_heading=float(rng.uniform(-1, 1)))
            out.append(plan.path)
        return out

    serial = [work(i) for i in range(8)]
    results: list = [None] * 8
    threads = [threading.Thread(target=lambda i=i: results.__setitem__(i, work(i))) for i in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for s, r in zip(serial, results):
        for a, b in zip(s[:2], r[:2]):  # A* path and skeleton (the planner's prev_heading differs by rng)
            assert (a is None and b is None) or np.array_equal(a, b)


def test_one_object_from_two_threads_is_refused():
    free = np.ones((2500, 2500), bool)
    cost = np.random.default_rng(1).uniform(1.0, 5.0, free.shape)
    shared = atstar.AStar()
    done = threading.Event()

    def long_search():
        shared.search(free, (0, 0), (2499, 2499), cost=cost)
        done.set()

    t = threading.Thread(target=long_search)
    t.start()
    time.sleep(0.05)
    if done.is_set():  # pragma: no cover - the machine was faster than the search is long
        pytest.skip("the search finished before the second call")
    with pytest.raises(RuntimeError, match="in use by another thread"):
        shared.search(free, (0, 0), (10, 10))
    t.join()
    assert shared.search(free, (0, 0), (10, 10)) is not None  # usable again afterwards


# ---------------------------------------------------------------- fuzzing

shapes = st.tuples(st.integers(0, 12), st.integers(0, 12)) | st.sampled_from([(1, 40), (40, 1), (2, 60), (0, 0)])
dtypes = st.sampled_from(["bool", "uint8", "int64", "float64", "float_nan", "object", "complex"])
layouts = st.sampled_from(["c", "fortran", "strided", "readonly", "reversed"])


@st.composite
def grids(draw):
    shape = draw(shapes)
    dtype = draw(dtypes)
    layout = draw(layouts)
    seed = draw(st.integers(0, 2**16))
    rng = np.random.default_rng(seed)
    base = rng.random((shape[0], shape[1] * (2 if layout == "strided" else 1))) > 0.3
    if dtype == "float_nan":
        a = base.astype(float)
        if a.size:
            a.flat[int(rng.integers(a.size))] = np.nan
    elif dtype == "object":
        a = base.astype(object)
    else:
        a = base.astype(dtype)
    if layout == "strided":
        a = a[:, ::2]
    elif layout == "fortran":
        a = np.asfortranarray(a)
    elif layout == "readonly":
        a.setflags(write=False)
    elif layout == "reversed":
        a = a[::-1, ::-1]
    return a


coords = st.one_of(
    st.tuples(st.integers(-3, 14), st.integers(-3, 14)),
    st.tuples(st.floats(-2, 12), st.integers(0, 5)),
    st.just((np.int64(1), np.int32(1))),
    st.tuples(st.integers(0, 3), st.integers(0, 3), st.integers(0, 3)),
    st.just(None),
    st.just("ab"),
    st.tuples(st.integers(-(2**40), 2**40), st.integers(0, 2)),
)
reals = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-5, 5), st.just("x"), st.just(None))


def call(fn, *args, **kwargs):
    CASES["count"] += 1
    try:
        return fn(*args, **kwargs), None
    except ALLOWED as exc:
        assert str(exc), f"{type(exc).__name__} without a message"
        return None, exc


@FUZZ
@given(grids(), coords, coords, st.booleans(), st.booleans())
def test_fuzz_astar(free, start, goal, diagonal, corner_cutting):
    path, exc = call(atstar.astar, free, start, goal, diagonal=diagonal, corner_cutting=corner_cutting)
    if exc is None and path is not None:
        ok = np.asarray(free) != 0
        assert ok[path[:, 0], path[:, 1]].all()
        assert tuple(path[0]) == tuple(int(v) for v in start)
        assert np.abs(np.diff(path, axis=0)).max(initial=0) <= 1


@FUZZ
@given(grids(), coords, coords, st.one_of(st.integers(-2, 70), st.just(2.5), st.just(None)))
def test_fuzz_prepared_grid(free, start, goal, landmarks):
    prepared, exc = call(atstar.PreparedGrid, free, landmarks=landmarks)
    if exc is not None:
        return
    path, exc = call(atstar.astar, prepared, start, goal)
    plain, plain_exc = call(atstar.astar, free, start, goal)
    assert type(exc) is type(plain_exc)  # the same checks, the same verdicts
    assert (path is None) == (plain is None)
    if path is not None:
        assert atstar.path_length(path) == pytest.approx(atstar.path_length(plain), rel=1e-12)


@FUZZ
@given(grids(), st.one_of(st.none(), st.lists(coords, max_size=3)), st.sampled_from(["obstacle", "fixed", "x"]))
def test_fuzz_thin(free, keep, border):
    sk, exc = call(atstar.thin, free, keep, border=border)
    if exc is None:
        assert sk.shape == np.shape(free) and sk.dtype == np.bool_


@FUZZ
@given(grids(), coords, st.tuples(reals, reals), reals)
def test_fuzz_goal_los_candidates(free, robot, target, lookahead):
    call(atstar.select_goal, free, robot, target)
    call(atstar.select_goal, free, robot, target, prev_heading=lookahead)
    call(atstar.connection_candidates, free, robot, lookahead)
    call(atstar.los_point, [(0.0, 0.0), (3.0, 4.0)], robot, lookahead)
    call(atstar.inflate, free, lookahead)
    call(atstar.smooth, [robot, robot], free)


@FUZZ
@given(grids(), coords, coords, reals, reals, reals)
def test_fuzz_planners(free, start, goal, prev, lookahead, threshold):
    planner, exc = call(atstar.ATStarPlanner, lookahead=lookahead, heading_threshold=threshold)
    pulled, exc = call(atstar.AStarPlanner, clearance=threshold, path_mode="pulled")
    extra = [p for p in (planner, pulled) if p is not None]
    for p in extra + [atstar.AStarPlanner(path_mode="grid"), atstar.VFHPlanner()]:
        plan, exc = call(p.plan, free, start, goal, prev_heading=prev)
        if plan is not None and plan.path is not None:
            assert plan.branch in ("astar", "connection", "fallback")


paths = st.one_of(
    st.lists(st.tuples(st.integers(-3, 3), st.integers(-3, 3)), max_size=6),
    st.lists(st.tuples(st.floats(-3, 3), st.floats(-3, 3)), max_size=4),
    st.just(None), st.just([[1, 2, 3]]), st.just("path"),
)


@FUZZ
@given(grids(), paths, coords, reals, st.sampled_from(["contour", "bitwise", "full-scan", "?"]))
def test_fuzz_the_rest(free, path, cell, lookahead, method):
    call(atstar.path_length, path)
    call(atstar.keep_modification, free, [cell])
    call(atstar.obstacle_distance, free)
    call(atstar.los_heading, path, cell, lookahead)
    call(atstar.Thinning().thin, free, None, method=method)
    call(atstar.string_pull, path, free, clearance=lookahead)
    call(atstar.smooth_vertices, path, free, clearance=lookahead)
    call(atstar.shape_path, path, free, path_mode=method, clearance=lookahead)
    call(atstar.shape_path, path, free)
    a, _ = call(atstar.AStar, max_expansions=lookahead if isinstance(lookahead, int) else None)
    if a is not None:
        call(a.search, free, cell, cell)
    call(atstar.maps.occupancy_to_free, free)


vertices = st.one_of(
    st.lists(st.tuples(st.floats(-2, 2), st.floats(-2, 2)), max_size=7),
    st.lists(st.tuples(st.floats(allow_nan=True, allow_infinity=True), st.floats(-1, 1)), min_size=3, max_size=4),
    st.just([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]), st.just([[1, 2, 3]]), st.just("box"),
)
scan_values = st.lists(st.sampled_from([0.0, 0.01, 0.5, 3.0, 9.0, math.inf, -math.inf, math.nan]), min_size=1, max_size=40)


@FUZZ
@given(st.one_of(vertices, reals), vertices, scan_values, reals)
def test_fuzz_footprint_and_scan_edges(shape, points, ranges, range_min):
    from atstar.follow import Footprint, Scan, read_scans
    from atstar.sim.detector import Detection
    from atstar.sim.runner import detector_inputs

    fp, _ = call(Footprint, shape)
    if fp is not None:
        call(fp.distance, points)
        call(fp.inside, points)
        if fp.polygon is not None:
            call(fp.posed, (0.1, 0.2, 0.3))
    call(FollowerConfig, footprint=shape)
    scan, _ = call(Scan, ranges, -1.0, 0.05, range_min, 8.0)
    if scan is not None:
        reading, _ = call(read_scans, [scan], ((0.0, 0.0, 0.0),), fp)
        if reading is not None and fp is not None:
            assert not fp.inside(reading.points).any()
        cfg, _ = call(FollowerConfig, footprint=shape)
        follower = atstar.Follower("atstar", cfg or FollowerConfig())
        cmd, _ = call(follower.step, scan, 0.0, (2.0, 0.0))
        if cmd is not None:
            assert cmd.state in atstar.follow.STATES and (cmd.state != "sensor_fault" or cmd.v == cmd.omega == 0.0)
    dets = [Detection(float(b), r, sim_, 0.1) for b, r, sim_ in ((0.1, 2.0, 0.9), (0.2, None, 0.5), (0.0, 1.0, None))]
    call(detector_inputs, dets, [(0.1, 0.0, 0.05)], 0.1)


def test_fuzz_case_count():
    # run last in this module: the fuzz tests above ran this many calls
    assert CASES["count"] >= 5 * 150
    print(f"\nfuzzed calls: {CASES['count']}")


# ------------------------------------------------------- simulator faults

class NaNLaser(sim.Laser):
    def scan(self, world, pose, rng, mount=(0.0, 0.0, 0.0)):
        r = super().scan(world, pose, rng, mount)
        r[::7] = np.nan
        return r


class FlakyCompass(sim.Compass):
    def read(self, theta, rng):
        return math.nan if rng.random() < 0.2 else super().read(theta, rng)


def test_simulator_survives_faults():
    cfg = sim.SimConfig(laser=NaNLaser(), compass=FlakyCompass())
    run = sim.simulate("static", "atstar", seed=1, config=cfg)
    assert run.metrics["cycles"] == 150 and run.log["sensor_faults"][-1] > 10
    assert run.metrics["path_length_m"] > 1.0  # it still followed
    # boxed in: walls all round the robot, 0.1 m from its disc
    walls = [{"type": "box", "x": x, "y": y, "width": w, "height": h}
             for x, y, w, h in ((0.45, 0, 0.2, 1.1), (-0.45, 0, 0.2, 1.1), (0, 0.45, 1.1, 0.2), (0, -0.45, 1.1, 0.2))]
    boxed = {"duration": 5.0, "person": {"kind": "static", "x": 3.0, "y": 0.0}, "obstacles": walls}
    run = sim.simulate(boxed, "atstar", seed=0)
    assert run.metrics["cycles"] == 50 and run.metrics["collisions"] == 0 and run.metrics["path_length_m"] < 0.2
    # empty world, a person who is never seen, one lost for long
    assert sim.simulate({"duration": 3.0, "person": {"kind": "static", "x": 4.0, "y": 0.0}}, "vfh").metrics["cycles"] == 30
    away = {"duration": 30.0, "person": {"kind": "line", "x": 2.0, "y": 0.0, "velocity": [2.5, 0.0]}}  # outruns it
    run = sim.simulate(away, "astar", seed=0, config=sim.SimConfig(follower=FollowerConfig(lost_timeout=1.0)))
    assert run.metrics["cycles"] == 300 and run.end_reason.startswith("lost since")
    assert run.log["v"][-1] == 0
