"""The controller (ALGORITHM.md §10, §11): a plan's heading and the tracked
person to (v, omega), with the lost-target rules, as one named state per
cycle."""

from __future__ import annotations

import math

from .config import FollowerConfig
from .tracker import Estimate

__all__ = ["STATES", "Controller"]

#: What the robot is doing, one per cycle.
#: following: driving toward the person; close: within the following distance (v = 0);
#: searching: the person is not seen, driving to where they were last seen / are predicted;
#: turning: turning in place toward a prediction outside the field of view;
#: lost: not seen for lost_timeout, stopped; blocked: no path, or the robot touches an obstacle, stopped;
#: no_target: never seen, stopped; sensor_fault: a scan with no reading that tells of the world
#: (every beam NaN, an error code, out of limits or the robot itself), stopped at once (Follower.step).
STATES = ("following", "close", "searching", "turning", "lost", "blocked", "no_target", "sensor_fault")

# Below this speed (m/s) the robot turns in place; above it, braking, it still follows the plan's heading.
_ROLLING = 0.1


class Controller:
    """``step(estimate, heading, ever_seen, contact, dt) -> (v, omega, state)``.

    ``heading`` is the plan's desired heading in the robot frame (radians;
    None without a plan); ``contact`` is True when an obstacle point lies
    within the robot's radius. Speeds change within ``accel_max`` /
    ``decel_max`` (an emergency stop on contact is immediate).
    """

    def __init__(self, config: FollowerConfig | None = None) -> None:
        self.config = config or FollowerConfig()
        self.reset()

    def reset(self) -> None:
        self._turning = False
        self.v = 0.0
        self.omega = 0.0

    def halt(self) -> None:
        """Stop at once (a sensor fault): the next step's speed limits start from standstill."""
        self._turning = False
        self.v = 0.0
        self.omega = 0.0

    def step(self, estimate: Estimate | None, heading: float | None, ever_seen: bool, contact: bool,
             dt: float) -> tuple[float, float, str]:
        cfg = self.config
        v, omega, state = self._target(estimate, heading, ever_seen, contact)
        if state == "blocked" and contact:
            self.v = 0.0  # touching something: stop now
        else:
            self.v = min(max(v, self.v - cfg.decel_max * dt), self.v + cfg.accel_max * dt)
        if state == "turning" and self.v > _ROLLING:  # still braking: keep to the plan until slow enough to turn
            omega = 0.0 if heading is None else self._steer(heading)
        self.omega = omega
        return self.v, self.omega, state

    def _steer(self, angle: float) -> float:
        """The turn rate toward ``angle`` (radians, robot frame): ``steer_gain`` x it, within ``omega_max``."""
        cfg = self.config
        return max(-cfg.omega_max, min(cfg.omega_max, cfg.steer_gain * angle))

    def _target(self, estimate: Estimate | None, heading: float | None, ever_seen: bool,
                contact: bool) -> tuple[float, float, str]:
        cfg = self.config
        if estimate is None:
            self._turning = False
            return 0.0, 0.0, "lost" if ever_seen else "no_target"
        if contact:
            return 0.0, 0.0, "blocked"
        bearing = estimate.bearing
        if estimate.seen or estimate.age < cfg.turn_delay:
            # seen, or only just out of view (the robot itself may have turned away to follow its path:
            # the fresh estimate is good enough to drive on)
            self._turning = False
        elif self._turning:
            self._turning = abs(bearing) > math.radians(cfg.turn_stop_deg)
        else:
            self._turning = abs(bearing) > math.radians(cfg.turn_start_deg)
        if self._turning:
            return 0.0, math.copysign(cfg.omega_max, bearing), "turning"
        dist = estimate.distance
        if heading is None:  # no goal or no path: face the person if close, else stop
            if estimate.seen and dist <= cfg.follow_distance:
                return 0.0, self._steer(bearing), "close"
            return 0.0, 0.0, "blocked"
        omega = self._steer(heading)
        if not estimate.seen:
            state = "searching"
            if dist <= cfg.follow_distance + cfg.look_distance:
                # nearly where the person should be: stop and face it, so that the camera can see them
                # (a person standing just outside its view while the robot came round a box was lost)
                return 0.0, self._steer(bearing), state
        else:
            state = "close" if dist <= cfg.follow_distance else "following"
        if dist <= cfg.follow_distance or abs(heading) > math.radians(cfg.max_heading_error_deg):
            return 0.0, omega, state
        # The person's own speed away from the robot, plus a term that closes the gap.
        away = (estimate.velocity[0] * estimate.xy[0] + estimate.velocity[1] * estimate.xy[1]) / max(dist, 1e-9)
        v = max(0.0, away) + cfg.speed_gain * (dist - cfg.follow_distance)
        return min(cfg.v_max, v) * math.cos(heading), omega, state
