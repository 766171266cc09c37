"""Simulator speed: the loop as issue 31 times it (AT*, legs, the detector model, the tracker and
swept contacts on) on "moving" and BIWI eth scenes, in simulated seconds per wall second, against
the simulator's per-cycle Python it replaced in the same run; per built-in scene, what a cycle
costs (the laser's scan and its C++ ray casting against the former numpy caster, the camera, the
world's clearance, Follower.step) and simulated seconds per wall second for every scene and
planner; the grid-map ray caster on the shipped office map; and the paper's claims over seeds 0-9
on static and moving.

    python benchmarks/sim.py [--quick] [--eth N] [--loop]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

import atstar.sim as sim
from atstar import data, maps

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "python"))
from raycast_reference import numpy_cast_rays  # noqa: E402  (the former numpy caster, the peer here)


def median_us(fn, n=300):
    """Median of n timed calls (after one warm-up), in µs."""
    fn()
    times = []
    for _ in range(n):
        t0 = time.perf_counter_ns()
        fn()
        times.append(time.perf_counter_ns() - t0)
    return statistics.median(times) / 1e3


def realtime(name, planner, seed=0):
    """(simulated seconds per wall second, wall µs per cycle) of one run."""
    t0 = time.perf_counter()
    run = sim.simulate(name, planner, seed=seed)
    wall = time.perf_counter() - t0
    cycles = run.metrics["cycles"]
    return cycles * 0.1 / wall, wall / cycles * 1e6


def scene_costs(names):
    laser, camera, rng = sim.Laser(), sim.Camera(), np.random.default_rng(0)
    print(f"{'scene':<16}{'edges':>6}{'discs':>6}{'scan µs':>9}{'cast µs':>9}{'numpy µs':>10}{'ratio':>7}"
          f"{'camera µs':>11}{'clearance µs':>14}{'step µs':>9}{'cycle µs':>10}{'x real':>8}")
    for name in names:
        world = sim.build_world(sim.scenario(name))
        pose = (0.0, 0.0, 0.0)
        circles = np.vstack([world.circles(), [[world.person.x, world.person.y, world.person.radius]]])
        segments, angles = world.segments(), laser.angles
        scan = median_us(lambda: laser.scan(world, pose, rng))
        cast = median_us(lambda: sim.cast_rays(pose[:2], angles, segments, circles, 8.0))
        peer = median_us(lambda: numpy_cast_rays(pose[:2], angles, segments, circles, 8.0))
        cam = median_us(lambda: camera.observe(world, pose, rng))
        clear = median_us(lambda: world.clearance(0.1, 0.05))
        run = sim.simulate(name, "atstar", seed=0, record_inputs=True)
        f = sim.runner.Follower("atstar")
        steps = []
        for i in run.inputs:
            t0 = time.perf_counter_ns()
            f.step(i["scan"], i["heading"], i["target"], bearing=i["bearing"], odometry=i["odometry"], dt=i["dt"])
            steps.append(time.perf_counter_ns() - t0)
        speed, cycle = max((realtime(name, "atstar") for _ in range(3)), key=lambda r: r[0])
        print(f"{name:<16}{len(segments):>6}{len(world.discs):>6}{scan:>9.1f}{cast:>9.1f}{peer:>10.1f}{peer / cast:>7.1f}"
              f"{cam:>11.1f}{clear:>14.1f}{statistics.median(steps) / 1e3:>9.1f}{cycle:>10.0f}{speed:>7.0f}x")


def realtime_table(names, measure=realtime):
    """Simulated seconds per wall second, best of 3 runs of ``measure(scene, planner)``, per scene and planner;
    every column as wide as its name (heading_penalty does not run into astar_paper)."""
    print("\nsimulated seconds per wall second (seed 0, best of 3 runs):")
    rows = [[name, *(f"{max(measure(name, p)[0] for _ in range(3)):.0f}x" for p in sim.PLANNERS)] for name in names]
    table = [["scene", *sim.PLANNERS], *rows]
    widths = [max(len(r[i]) for r in table) + 2 for i in range(len(table[0]))]
    for r in table:
        print(f"{r[0]:<{widths[0]}}" + "".join(f"{c:>{w}}" for c, w in zip(r[1:], widths[1:])))


def loop_speed(eth: int, repeats: int = 3) -> None:
    """The loop as issue 31 times it: AT*, legs, the detector model, the tracker and swept contacts on
    (the defaults), on "moving" and the first ``eth`` followable BIWI eth tracks, best of ``repeats``;
    beside it in the same run, interleaved, the simulator's per-cycle Python it replaced
    (tests/python/sim_reference.py: bb3a44f's contact count and tracking frames), the results
    checked equal."""
    import os
    import platform

    from shared_data import PEDESTRIANS
    from sim_reference import NumpyContacts, note_people

    import atstar.sim.runner as runner
    from atstar.sim.pedestrians import default_step, followable, pedestrian_scenario, pedestrian_tracks

    path = PEDESTRIANS / "biwi_eth.txt"
    scenes: list[tuple[str, object]] = [("moving", "moving")]
    if eth and path.is_file():
        ids = followable(pedestrian_tracks(path, default_step(path)))[:eth]
        scenes += [(f"biwi_eth:{pid}", pedestrian_scenario(path, pid)) for pid in ids]
    elif eth:
        print(f"(no {path}: set ATSTAR_PEDESTRIANS for the BIWI eth scenes)")
    ours_contacts, ours_note = runner.Contacts, runner.Simulation._note_people

    def timed(spec, oracle: bool):
        runner.Contacts = NumpyContacts if oracle else ours_contacts
        runner.Simulation._note_people = note_people if oracle else ours_note
        try:
            w0, c0 = time.perf_counter(), time.process_time()
            run = sim.simulate(spec, "atstar", seed=0)
            return run, time.perf_counter() - w0, time.process_time() - c0
        finally:
            runner.Contacts, runner.Simulation._note_people = ours_contacts, ours_note

    model = next((line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo") if line.startswith("model name")),
                 platform.processor()) if os.path.exists("/proc/cpuinfo") else platform.processor()
    print(f"\nthe loop, AT*, seed 0, best of {repeats} (wall and CPU time; the CPU: {model}, {os.cpu_count()} "
          f"cores; load average {os.getloadavg()[0]:.2f} at the start)")
    print("x real: simulated seconds per wall second; CPU: per CPU second (the process's, less the load's noise);\n"
          "bb3a44f: the same with bb3a44f's contact count and tracking frames swapped back in; ratio: of the CPU times")
    print(f"{'scene':<18}{'cycles':>7}{'x real':>9}{'CPU':>8}{'bb3a44f x real':>16}{'CPU':>8}{'ratio':>8}")
    eth_totals = np.zeros(5)  # simulated s, best wall, best CPU, the oracle's best wall, best CPU
    for name, spec in scenes:
        best = [np.inf] * 4
        runs = {}
        for _ in range(repeats):
            for oracle in (False, True):
                runs[oracle], wall, cpu = timed(spec, oracle)
                k = 2 * oracle
                best[k], best[k + 1] = min(best[k], wall), min(best[k + 1], cpu)
            assert runs[True].contacts == runs[False].contacts, name  # the same results
            assert runs[True].truth_frames == runs[False].truth_frames, name
        mine = runs[False]
        simulated = mine.metrics["cycles"] * 0.1
        if name != "moving":
            eth_totals += np.array([simulated, *best])
        print(f"{name:<18}{mine.metrics['cycles']:>7}{simulated / best[0]:>8.0f}x{simulated / best[1]:>7.0f}x"
              f"{simulated / best[2]:>15.0f}x{simulated / best[3]:>7.0f}x{best[3] / best[1]:>7.2f}x")
    if eth_totals[0]:
        s, w, c, ow, oc = eth_totals
        print(f"{'BIWI eth, all':<18}{int(round(s / 0.1)):>7}{s / w:>8.0f}x{s / c:>7.0f}x{s / ow:>15.0f}x"
              f"{s / oc:>7.0f}x{oc / c:>7.2f}x")
    print(f"load average {os.getloadavg()[0]:.2f} at the end")


def grid_casting():
    office = maps.load_map(data.path("office.yaml"))
    angles = sim.Laser().angles
    obstacles = ~office.free
    us = median_us(lambda: sim.cast_rays_grid((-1.0, 0.5), angles, obstacles, office.resolution, office.origin, 8.0))
    r = sim.cast_rays_grid((-1.0, 0.5), angles, obstacles, office.resolution, office.origin, 8.0)
    print(f"\ncast_rays_grid, office map ({office.shape[0]}x{office.shape[1]} cells of {office.resolution} m), "
          f"{len(angles)} beams, 8 m: {us:.1f} µs per scan ({np.isfinite(r).sum()} returns, mean range "
          f"{np.mean(r[np.isfinite(r)]):.2f} m)")


def claims():
    print("\nclaims over seeds 0-9 (max |Δγ| deg, changes over 30°, collisions):")
    for name in ("static", "moving"):
        for planner in ("atstar", "astar", "vfh"):
            ms = [sim.simulate(name, planner, seed=s).metrics for s in range(10)]
            mh = [m["max_heading_change_deg"] or 0 for m in ms]
            print(f"  {name:<7}{planner:<7} max |Δγ| median {statistics.median(mh):6.1f} (range {min(mh):.1f}-{max(mh):.1f})"
                  f"  over 30°: {sum(m['heading_changes_over_threshold'] or 0 for m in ms):3d}"
                  f"  collisions: {sum(m['collisions'] for m in ms)}  runs with a collision: "
                  f"{sum(m['collisions'] > 0 for m in ms)}/10")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="moving and static only, no claims")
    ap.add_argument("--eth", type=int, default=10, help="BIWI eth tracks in the loop's timing (default 10; 0: none)")
    ap.add_argument("--loop", action="store_true", help="the loop's timing alone (moving and BIWI eth)")
    args = ap.parse_args()
    if args.eth < 0:
        raise SystemExit(f"--eth: expected a count >= 0, got {args.eth}")
    loop_speed(args.eth)
    if args.loop:
        return
    names = ["moving", "static"] if args.quick else sorted(sim.SCENARIOS)
    scene_costs(names)
    realtime_table(names)
    grid_casting()
    if not args.quick:
        claims()


if __name__ == "__main__":
    main()
