"""The figure of docs/sensors.md: a simulated scan of people as legs (the laser model) beside a real
Hokuyo scan of a person's legs (leg_tracker's positive_1.bag, read from ATSTAR_REALSCANS or
../shared/realscans), each with its points, and the simulated legs and bodies drawn in.

    python benchmarks/scan_figure.py [--out docs/figures/scan_legs.png]
"""

from __future__ import annotations

import argparse
import math
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import atstar.sim as sim  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
REALSCANS = Path(os.environ.get("ATSTAR_REALSCANS", REPO.parent / "shared" / "realscans"))
# The wheelchair (leg_tracker's urdf/FRMI_model.urdf.xacro), as in tests/python/test_realscans.py.
RIGHT_LASER = (0.862, -0.232019, -0.785398)
CHAIR = np.array([[-0.25, -0.325], [0.912, -0.325], [0.912, 0.325], [-0.25, 0.325]])


def simulated(ax) -> None:
    spec = {"name": "legs", "duration": 5.0, "robot": {"x": 0.0, "y": 0.0, "theta": 0.0},
            "person": {"kind": "line", "x": 2.6, "y": -1.2, "velocity": [0.2, 1.2]},
            "obstacles": [{"type": "disc", "r": 0.3, "x": 3.6, "y": 1.1, "person": True},
                          {"type": "disc", "r": 0.3, "x": 4.4, "y": -1.6, "vx": -0.3, "vy": 1.1},
                          {"type": "box", "x": 5.6, "y": 0.0, "width": 0.3, "height": 4.0}]}
    world = sim.build_world(spec)
    world.gait.reset(np.random.default_rng([1, 20]), world)
    for _ in range(8):
        world.step(0.1)
    laser = sim.Laser(resolution_deg=0.5)
    r = laser.scan(world, (0.0, 0.0, 0.0), np.random.default_rng(0))
    a = laser.angles
    ok = np.isfinite(r)
    xy, _ = world.disc_states(world.t)
    bodies = [(world.person.x, world.person.y)] + [(x, y) for x, y in xy]
    for x, y in bodies:
        ax.add_patch(plt.Circle((x, y), 0.3, fill=False, ls="--", color="0.6", lw=1))
    for k, c in enumerate(world.laser_circles()):
        ax.add_patch(plt.Circle(c[:2], c[2], color="tab:orange", alpha=0.5, lw=0,
                                label="legs (radius 0.07 m)" if k == 0 else None))
    ax.plot(r[ok] * np.cos(a[ok]), r[ok] * np.sin(a[ok]), ".", ms=3, color="tab:blue", label="laser returns")
    ax.plot([0], [0], marker=(3, 0, -90), ms=12, color="k", ls="none", label="laser (0.5°, σ 1 cm)")
    speeds = world.gait.speed.round(1)
    ax.annotate(f"walking {speeds[0]:.1f} m/s", (world.person.x + 0.35, world.person.y - 0.1), fontsize=8)
    ax.annotate("standing: legs together", (3.95, 1.05), fontsize=8)
    ax.annotate(f"walking {speeds[2]:.1f} m/s", (world.discs[1].center(world.t)[0] - 0.4,
                                                 world.discs[1].center(world.t)[1] - 0.5), fontsize=8)
    ax.plot([], [], ls="--", color="0.6", label="bodies (contacts, camera)")
    ax.set_xlim(1.5, 6.0)
    ax.set_ylim(-2.3, 2.0)
    ax.set_title("simulated: people as two legs for the laser")
    ax.legend(loc="lower left", fontsize=7)


def real(ax) -> bool:
    path = REALSCANS / "positive_1.bag"
    if not path.is_file():
        ax.text(0.5, 0.5, f"{path} not found", ha="center", transform=ax.transAxes)
        return False
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    with AnyReader([path], default_typestore=get_typestore(Stores.ROS1_NOETIC)) as reader:
        msgs = [reader.deserialize(raw, c.msgtype) for c, _, raw in reader.messages()]
    m = msgs[150]
    r = np.asarray(m.ranges, dtype=float)
    a = m.angle_min + m.angle_increment * np.arange(len(r))
    ok = np.isfinite(r) & (r >= m.range_min) & (r <= m.range_max)
    ax.plot(r[ok] * np.cos(a[ok]), r[ok] * np.sin(a[ok]), ".", ms=3, color="tab:blue", label="returns")
    c, s = math.cos(RIGHT_LASER[2]), math.sin(RIGHT_LASER[2])
    rel = CHAIR - np.asarray(RIGHT_LASER[:2])
    chair = np.stack([c * rel[:, 0] + s * rel[:, 1], -s * rel[:, 0] + c * rel[:, 1]], axis=1)
    ax.add_patch(plt.Polygon(chair, fill=False, ls="--", color="tab:green", lw=1.2,
                             label="footprint: returns inside are the chair, dropped"))
    ax.plot([0], [0], marker=(3, 0, -90), ms=12, color="k", ls="none", label="Hokuyo (0.35°), the chair's right laser")
    ax.annotate("legs", (1.55, -0.15), fontsize=8)
    arrow = {"arrowstyle": "->", "color": "0.3", "lw": 0.8}
    ax.annotate("the chair's frame\n(0.16 m, beams 0-2)", xy=(-0.12, -0.12), xytext=(-1.45, -1.15), fontsize=8,
                arrowprops=arrow)
    ax.annotate("the other laser", xy=(-0.3, 0.32), xytext=(-1.2, 0.75), fontsize=8, arrowprops=arrow)
    ax.set_xlim(-1.5, 2.5)
    ax.set_ylim(-2.3, 2.0)
    ax.set_title(f"real: positive_1.bag, scan 150 ({len(r)} beams, frame {m.header.frame_id})")
    ax.legend(loc="lower left", fontsize=7)
    return True


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="docs/figures/scan_legs.png")
    args = ap.parse_args()
    fig, axes = plt.subplots(1, 2, figsize=(12, 5.2))
    simulated(axes[0])
    real(axes[1])
    for ax in axes:
        ax.set_aspect("equal")
        ax.grid(alpha=0.3)
        ax.set_xlabel("x (m, forward)")
    axes[0].set_ylabel("y (m, left)")
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
