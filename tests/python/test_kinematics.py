"""The unicycle's arc, written once (atstar.frames.arc_pose): the closed form, its straight-line limit,
numbers and arrays alike, the simulator and the follower moving by it, and the C++ safety core's
rollout agreeing with it."""

from __future__ import annotations

import math

import numpy as np
import pytest

from atstar import Follower, Scan, sim
from atstar.follow import FollowerConfig, PredictedPeople, Safety
from atstar.frames import STRAIGHT_OMEGA, arc_pose, wrap

STARTS = [(0.0, 0.0, 0.0), (1.5, -2.0, 0.7), (-3.0, 4.0, -2.9), (0.2, 0.1, math.pi)]
COMMANDS = [(0.8, 0.5), (0.8, -1.3), (-0.4, 0.9), (1.1, 0.0), (0.0, 1.2), (-0.6, -0.05)]


def _integrated(v: float, omega: float, t: float, start: tuple[float, float, float],
                steps: int = 4000) -> tuple[float, float, float]:
    """The unicycle ODE x' = v cos(theta), y' = v sin(theta), theta' = omega by RK4 (an independent oracle)."""
    x, y, th = start
    h = t / steps

    def f(s: tuple[float, float, float]) -> tuple[float, float, float]:
        return v * math.cos(s[2]), v * math.sin(s[2]), omega

    for _ in range(steps):
        s0 = (x, y, th)
        k1 = f(s0)
        k2 = f(tuple(a + h / 2 * b for a, b in zip(s0, k1)))
        k3 = f(tuple(a + h / 2 * b for a, b in zip(s0, k2)))
        k4 = f(tuple(a + h * b for a, b in zip(s0, k3)))
        x, y, th = (a + h / 6 * (b + 2 * c + 2 * d + e) for a, b, c, d, e in zip(s0, k1, k2, k3, k4))
    return x, y, th


@pytest.mark.parametrize("start", STARTS)
@pytest.mark.parametrize("v,omega", COMMANDS)
def test_the_arc_is_the_unicycles_motion(start, v, omega):
    for t in (0.0, 0.1, 0.7, 2.5):
        got = arc_pose(v, omega, t, start)
        assert got == pytest.approx(_integrated(v, omega, t, start), abs=1e-9)
        assert all(type(c) is float for c in got), "a number in: floats out"


def test_the_closed_form_by_hand():
    # a quarter of the circle of radius 1 from the origin, then the whole circle back to the start
    assert arc_pose(1.0, 1.0, math.pi / 2) == pytest.approx((1.0, 1.0, math.pi / 2), abs=1e-15)
    assert arc_pose(2.0, -4.0, math.pi / 8) == pytest.approx((0.5, -0.5, -math.pi / 2), abs=1e-15)
    x, y, th = arc_pose(0.7, 0.35, 2 * math.pi / 0.35, (1.0, 2.0, 0.3))
    assert (x, y) == pytest.approx((1.0, 2.0), abs=1e-12) and th == pytest.approx(0.3 + 2 * math.pi)
    # from the origin: the robot-frame motion the C++ core writes as v / w sin(w t), v / w (1 - cos(w t))
    v, w, t = 0.9, 0.6, 0.4
    assert arc_pose(v, w, t) == (v / w * math.sin(w * t), v / w * (1.0 - math.cos(w * t)), w * t)
    # the heading is not wrapped: the caller wraps it (the simulator does)
    assert arc_pose(1.0, 2.0, 3.0, (0.0, 0.0, 3.0))[2] == 9.0


@pytest.mark.parametrize("start", STARTS)
def test_omega_to_zero_is_the_straight_line(start):
    x0, y0, th0 = start
    v, t = 1.3, 2.0
    line = (x0 + v * t * math.cos(th0), y0 + v * t * math.sin(th0), th0)
    assert arc_pose(v, 0.0, t, start) == pytest.approx(line, abs=1e-15)
    assert arc_pose(v, STRAIGHT_OMEGA, t, start)[:2] == pytest.approx(line[:2], abs=1e-15)  # at the threshold
    for omega in (1e-3, 1e-5, 1e-7, -1e-7, 2 * STRAIGHT_OMEGA, -2 * STRAIGHT_OMEGA):
        # the arc leaves the line by v t^2 omega / 2 (to first order), on either side of the threshold
        x, y, th = arc_pose(v, omega, t, start)
        assert math.hypot(x - line[0], y - line[1]) == pytest.approx(abs(v * t * t * omega / 2), rel=1e-2, abs=1e-6)
        assert th == th0 + omega * t


@pytest.mark.parametrize("v,omega", COMMANDS)
def test_arrays_of_times_as_numbers(v, omega):
    times = np.linspace(-1.0, 3.0, 41)
    for start in STARTS:
        xs, ys, ths = arc_pose(v, omega, times, start)
        assert xs.shape == ys.shape == ths.shape == times.shape
        one = np.array([arc_pose(v, omega, float(t), start) for t in times])
        np.testing.assert_allclose(np.column_stack([xs, ys, ths]), one, rtol=0, atol=1e-12)
    grid = np.arange(6.0).reshape(2, 3)
    assert arc_pose(v, omega, grid)[0].shape == (2, 3)


def test_the_simulator_and_the_follower_move_by_it():
    s = sim.Simulation("moving", seed=0)
    s.sense()
    s.x, s.y, s.theta = 1.0, -0.5, 2.0
    s.advance(sim.Cycle(0.7, -0.4))
    x, y, th = arc_pose(0.7, -0.4, s.config.dt, (1.0, -0.5, 2.0))
    assert (s.x, s.y, s.theta) == (x, y, wrap(th))  # exactly: the one formula
    # a follower given no odometry carries its window by its own last command's arc
    f = Follower("atstar", FollowerConfig())
    scan = Scan(np.full(181, np.inf), -math.pi / 2, math.pi / 180, 0.05, 8.0)
    f.step(scan, 0.0, (2.0, 1.0), dt=0.1)
    v, w = f._command
    assert v != 0 and abs(w) > STRAIGHT_OMEGA
    moved = f._motion(0.0, None, 0.1)
    assert moved[:2] == arc_pose(v, w, 0.1)[:2]


@pytest.mark.parametrize("v,omega", [(0.8, 0.5), (0.8, -0.9), (-0.5, 0.7), (0.6, 0.0), (-0.7, 0.0), (1.0, 1e-10)])
def test_the_safety_cores_rollout_agrees(v, omega):
    """The C++ rollout (a disc footprint: the first contact with a point in closed form) meets a point
    placed a check distance ahead of where arc_pose puts the robot at t*, at t*."""
    cfg = FollowerConfig(check_horizon=3.0)
    safety = Safety(cfg)
    reach = cfg.robot_radius + cfg.check_margin
    for t_star in (0.3, 0.9, 1.6):
        x, y, th = arc_pose(v, omega, t_star)
        ahead = math.copysign(reach, v)  # ahead along the direction of travel
        point = np.array([[x + ahead * math.cos(th), y + ahead * math.sin(th)]])
        stop, _ = safety.times(v, omega, point, PredictedPeople.none())
        assert stop == pytest.approx(t_star, abs=1e-9)


def test_the_python_arc_is_the_cores_bit_for_bit():
    """atstar.frames.arc_pose from the origin and the core's arc (cpp/include/atstar/arc.hpp, the one
    C++ copy the safety layer and the swept footprint use): the same numbers, bit for bit."""
    from atstar import _core

    rng = np.random.default_rng(32)
    cases = [(1.0, 0.0, 2.0), (-0.7, 1e-9, 1.5), (0.5, 2e-9, 1.0), (0.0, 1.2, 0.4), (1.5, -1.5, 2.0)]
    cases += [tuple(x) for x in rng.uniform(-2.0, 2.0, (200, 3))]
    for v, omega, t in cases:
        assert arc_pose(float(v), float(omega), float(t)) == _core.arc_pose(float(v), float(omega), float(t))
