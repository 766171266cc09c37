"""The simulated world's configuration around the follower: [`SimConfig`][SimConfig] (the control
period, the sensors, the odometry's noise, the wheels' latency); the follower's own parameters are
its [`FollowerConfig`][atstar.follow.FollowerConfig]."""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

from ..follow import FollowerConfig
from .detector import Detector
from .sensors import REAR_MOUNT, Camera, Compass, Laser

__all__ = ["SimConfig"]


@dataclass(frozen=True)
class SimConfig:
    """The simulated world around the follower (defaults: ALGORITHM.md §10).

    ``follower`` owns every parameter of the robot's loop (radius, speeds,
    margins, tracker, planner, the lasers' mounts); the rest is the world's:
    the control period ``dt``, the sensors, and the wheel odometry's noise
    (relative noise on the distance travelled, and rad per sqrt(s) on the
    turn) that the follower receives. Each laser casts from its mount:
    ``laser`` from the follower's first mount (``laser_pose``), ``rear_laser``
    (None: no rear laser) from its second; a follower with one mount is given
    `REAR_MOUNT` as the second when a rear laser is
    set. ``detector``: a [`Detector`][atstar.sim.detector.Detector] (the default:
    misses, false positives, noise growing with range, latency, an appearance
    score) or ``"ideal"``, the oracle ``camera`` (the followed person alone,
    their bearing and a coarse range from their apparent size, at once).
    ``camera_range`` gives the follower the detection's range (its ``target``);
    without it only the bearing goes in (the paper's method: the range comes
    from the laser). ``latency``: the wheels apply each command this many
    cycles late (0: in the cycle it is sent); the odometry measures the motion
    applied. ``detector_once``: the detector's detections reach the follower
    until the first cycle that has one of the followed person (the adapter's
    target), and none after it: the person kept from the laser alone after one
    detection (issue 30 §3).
    """

    dt: float = 0.1
    follower: FollowerConfig = field(default_factory=FollowerConfig)
    laser: Laser = field(default_factory=Laser)
    rear_laser: Laser | None = None
    compass: Compass = field(default_factory=Compass)
    camera: Camera = field(default_factory=Camera)
    camera_range: bool = True
    detector: Detector | str = field(default_factory=Detector)
    odometry_noise: float = 0.02
    odometry_turn_noise: float = 0.02
    latency: int = 0
    detector_once: bool = False

    def __post_init__(self) -> None:
        if not isinstance(self.detector_once, bool):
            raise TypeError(f"detector_once: expected True or False, got {self.detector_once!r}")
        if isinstance(self.latency, bool) or not isinstance(self.latency, int) or self.latency < 0:
            raise ValueError(f"latency: expected a whole number of cycles >= 0, got {self.latency!r}")
        if not (isinstance(self.dt, (int, float)) and math.isfinite(self.dt) and self.dt > 0):
            raise ValueError(f"dt: expected a finite value > 0, got {self.dt!r}")
        for name in ("odometry_noise", "odometry_turn_noise"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                raise ValueError(f"{name}: expected a finite value >= 0, got {v!r}")
        if not isinstance(self.follower, FollowerConfig):
            raise TypeError(f"follower: expected a FollowerConfig, got {type(self.follower).__name__}")
        if not (isinstance(self.detector, Detector) or self.detector == "ideal"):
            raise ValueError(f"detector: expected a Detector or 'ideal', got {self.detector!r}")
        if self.rear_laser is not None and not isinstance(self.rear_laser, Laser):
            raise TypeError(f"rear_laser: expected a Laser or None, got {type(self.rear_laser).__name__}")
        mounts = self.follower.mounts
        if self.rear_laser is not None and len(mounts) == 1:
            object.__setattr__(self, "follower", replace(self.follower, lasers=(mounts[0], REAR_MOUNT)))
        if len(self.follower.mounts) != len(self.lasers):
            raise ValueError(f"follower.lasers: {len(self.follower.mounts)} mounts for {len(self.lasers)} simulated "
                             "lasers (laser, rear_laser)")

    @property
    def lasers(self) -> tuple[Laser, ...]:
        """The simulated lasers, in the order of the follower's mounts."""
        return (self.laser,) if self.rear_laser is None else (self.laser, self.rear_laser)
