"""The controller (ALGORITHM.md §10, §11; docs/algorithm.md §11): a plan's
heading and the tracked person to a desired (v, omega), with the lost-target
rules and the recovery from a blocked path, as one named state per cycle. The
vehicle limits and the safety layer ([`atstar.follow.safety`][atstar.follow.safety]) come after
it; [`Controller.sent()`][Controller.sent] tells it what was sent."""

from __future__ import annotations

import math

from .config import FollowerConfig
from .tracker import Estimate

__all__ = ["STATES", "Controller"]

#: What the robot is doing, one per cycle.
#: following: driving toward the person; close: within the following distance (v = 0);
#: searching: the person is not seen, driving to where they were last seen / are predicted;
#: turning: turning in place toward the person (predicted outside the field of view, or seen behind or beside);
#: waiting: blocked (no path, or the safety layer holds the robot), standing for wait_time;
#: recovering: still blocked, turning toward the person, backing off or side-stepping for recovery_time;
#: emergency_stop: the collision monitor brakes harder than decel_max (logged and counted);
#: lost: not seen for lost_timeout, stopped; no_target: never seen, stopped;
#: sensor_fault: a scan with no reading that tells of the world (every beam NaN, an error code, out of
#: limits or the robot itself), stopped at once (Follower.step).
STATES = ("following", "close", "searching", "turning", "waiting", "recovering", "emergency_stop", "lost",
          "no_target", "sensor_fault")

# The recovery manoeuvres, tried in turn while the robot stays blocked.
_MANOEUVRES = ("face", "back_off", "side_step")
# A side-step: forward at this fraction of backoff_speed x 2 on an arc of this fraction of omega_max.
_SIDE_TURN = 0.6
# Slower than this (m/s), a robot with a body within check_margin of it is not driving away: it evades.
_CREEP = 0.1


class Controller:
    """``step(estimate, heading, ever_seen, dt) -> (v, omega, state)``: the desired command.

    ``heading`` is the plan's desired heading in the robot frame (radians;
    None without a plan). The vehicle limits and the safety checks apply
    afterwards; [`sent()`][sent] records the command that went to the wheels and
    whether the safety layer held the robot back (blocked). ``may_reverse``
    (set by the follower each cycle) says whether space behind the robot is
    known to be free.
    """

    def __init__(self, config: FollowerConfig | None = None) -> None:
        self.config = config or FollowerConfig()
        self.reset()

    def reset(self) -> None:
        self._turning = False
        self.v = 0.0
        self.omega = 0.0
        self.may_reverse = False
        self.crowded: float | None = None  # bearing (rad) of a body within check_margin of the robot, or None
        self._blocked = 0.0  # seconds blocked in a row
        self._held = False  # the safety layer held the robot back last cycle
        self._recovery: tuple[str, float, float] | None = None  # manoeuvre, seconds left, its sign
        self._attempt = 0

    def sent(self, v: float, omega: float, held: bool) -> None:
        """The command sent this cycle, and whether the safety layer stopped a motion the controller wanted."""
        self.v, self.omega, self._held = v, omega, held

    def halt(self) -> None:
        """Stop at once (a sensor fault): the next step's speed limits start from standstill, and a
        manoeuvre under way is dropped."""
        self._turning = False
        self._recovery = None
        self._blocked = 0.0
        self.v = 0.0
        self.omega = 0.0

    def step(self, estimate: Estimate | None, heading: float | None, ever_seen: bool,
             dt: float) -> tuple[float, float, str]:
        v, omega, state = self._target(estimate, heading, ever_seen)
        blocked = state == "blocked" or (self._held and state in ("following", "searching"))
        if self.crowded is not None and abs(v) < _CREEP and state not in ("lost", "no_target") and \
                (self._recovery is None or not self._recovery[0].startswith("evade")):
            # a body within the margin of a robot that is not driving away from it (something closing in
            # on a robot that stands): step away from it now, without waiting
            b = self.crowded
            kind = "evade_forward" if abs(b) > math.pi / 3 else "evade_back" if self.may_reverse else "evade_turn"
            self._recovery = (kind, self.config.recovery_time / 2, -1.0 if b > 0 else 1.0)
        if self._recovery is not None:
            return self._recover(estimate, dt)
        if not blocked:
            self._blocked = 0.0
            return v, omega, state
        self._blocked += dt
        if self._blocked < self.config.wait_time:
            return 0.0, 0.0, "waiting"
        self._start_recovery(estimate)
        return self._recover(estimate, dt)

    def _start_recovery(self, estimate: Estimate | None) -> None:
        cfg = self.config
        bearing = 0.0 if estimate is None else estimate.bearing
        order = [m for m in _MANOEUVRES if m != "face" or abs(bearing) > math.radians(cfg.turn_stop_deg)]
        kind = order[self._attempt % len(order)]
        if kind == "back_off" and not self.may_reverse:
            kind = "side_step"
        self._attempt += 1
        self._recovery = (kind, cfg.recovery_time, 1.0 if bearing >= 0 else -1.0)

    def _recover(self, estimate: Estimate | None, dt: float) -> tuple[float, float, str]:
        assert self._recovery is not None
        cfg = self.config
        kind, left, side = self._recovery
        left -= dt
        self._recovery = None if left <= 1e-9 else (kind, left, side)
        if self._recovery is None:
            self._blocked = 0.0  # then plan again; blocked still, the robot waits and tries the next manoeuvre
        if kind == "face":
            bearing = 0.0 if estimate is None else estimate.bearing
            if abs(bearing) <= math.radians(cfg.turn_stop_deg):
                self._recovery = None
            return 0.0, math.copysign(cfg.omega_max, bearing if bearing else side), "recovering"
        if kind == "back_off":
            return -cfg.backoff_speed, 0.0, "recovering"
        if kind == "evade_forward":  # away from a body beside or behind: toward the opposite bearing
            away = math.atan2(-math.sin(self.crowded), -math.cos(self.crowded)) if self.crowded is not None \
                else side * math.pi / 4
            return 2.0 * cfg.backoff_speed * max(0.0, math.cos(away)), self._steer(away), "recovering"
        if kind == "evade_back":
            return -cfg.backoff_speed, 0.0, "recovering"
        if kind == "evade_turn":  # a body ahead, nothing known behind: turn away (then drive away)
            return 0.0, side * cfg.omega_max, "recovering"
        return 2.0 * cfg.backoff_speed, side * _SIDE_TURN * cfg.omega_max, "recovering"

    def _steer(self, angle: float) -> float:
        """The turn rate toward ``angle`` (radians, robot frame): ``steer_gain`` x it, within ``omega_max``
        and slow enough to stop turning there within ``alpha_max`` (else the robot overshoots and swings)."""
        cfg = self.config
        rate = min(cfg.omega_max, cfg.steer_gain * abs(angle), math.sqrt(2.0 * cfg.alpha_max * abs(angle)))
        return math.copysign(rate, angle)

    def _turn(self, angle: float) -> float:
        """Turning in place toward ``angle``: ``omega_max``, braking within ``alpha_max`` to stop there."""
        cfg = self.config
        return math.copysign(min(cfg.omega_max, math.sqrt(2.0 * cfg.alpha_max * abs(angle))), angle)

    def _target(self, estimate: Estimate | None, heading: float | None,
                ever_seen: bool) -> tuple[float, float, str]:
        cfg = self.config
        if estimate is None:
            self._turning = False
            return 0.0, 0.0, "lost" if ever_seen else "no_target"
        bearing = estimate.bearing
        if estimate.seen:
            # seen behind or beside: turn in place to face them (hysteresis as for an unseen person)
            limit = cfg.turn_stop_deg if self._turning else cfg.face_start_deg
            self._turning = abs(bearing) > math.radians(limit)
        elif estimate.age < cfg.turn_delay:
            # only just out of view (the robot itself may have turned away to follow its path:
            # the fresh estimate is good enough to drive on)
            self._turning = False
        elif self._turning:
            self._turning = abs(bearing) > math.radians(cfg.turn_stop_deg)
        else:
            self._turning = abs(bearing) > math.radians(cfg.turn_start_deg)
        if self._turning:
            return 0.0, self._turn(bearing), "turning"
        dist = estimate.distance
        if heading is None:  # no goal or no path: face the person if close, else blocked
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
