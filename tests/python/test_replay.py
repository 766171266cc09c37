"""``atstar replay``: bags written with rosbags' writers (ROS 1, ROS 2 sqlite3 and mcap) from simulator runs,
replayed; the commands equal those of the follower node's inputs (FollowerInputs) given the same messages in
stamp order, and a bag's receive times (jittered as a real recording's are) change nothing."""

from __future__ import annotations

import csv
import json
import math
import sys

import numpy as np
import pytest

pytest.importorskip("rosbags", reason="rosbags (the atstar[ros] extra, Python >= 3.10) is not installed")

from rosbag_helpers import (  # noqa: E402
    PERIOD_NS,
    T0_NS,
    BagWriter,
    Messages,
    jitter_bag,
    read_bag,
    sim_inputs,
    write_sim_bag,
)

import atstar  # noqa: E402
from atstar import cli  # noqa: E402
from atstar.ros.bag import REORDER_S, BagReader, replay_cycles  # noqa: E402
from atstar.ros.inputs import FollowerInputs  # noqa: E402
from atstar.stats import heading_change_stats  # noqa: E402

TOPICS = ["--scan", "/scan", "--heading", "/heading", "--target", "/target"]


@pytest.fixture(scope="module")
def inputs():
    return sim_inputs("moving", 6.0, seed=1)


def read_csv(path):
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    for row in rows:
        for key in ("t", "v", "omega", "heading", "target_x", "target_y"):
            row[key] = float(row[key])
    return rows


#: Where each replay topic goes in the node's FollowerInputs, and the order of a cycle's messages at one stamp.
FEED = {"/odom": "on_odom", "/heading": "on_heading", "/imu": "on_heading", "/target": "on_person",
        "/person": "on_person", "/bearing": "on_bearing", "/person_bearing": "on_bearing", "/people": "on_people",
        "/scan": "on_scan"}
ORDER = ["on_odom", "on_heading", "on_person", "on_bearing", "on_people", "on_scan"]


def reference(bag, topics, *, planner="atstar", laser_pose=(0.0, 0.0, 0.0), frame="base_link"):
    """The follower node's inputs given the bag's messages in stamp order, each at its stamp (a Float64 at its
    receive time; at one stamp the scan last), polled with every message as the node polls: the rows of
    commands.csv."""
    msgs = []
    for i, (topic, received, msg) in enumerate(read_bag(bag)):
        if topic in topics:
            header = getattr(msg, "header", None)
            t = received if header is None else header.stamp.sec * 10**9 + header.stamp.nanosec
            msgs.append((t, ORDER.index(FEED[topic]), i, FEED[topic], msg))
    follower = atstar.Follower(planner, atstar.FollowerConfig(laser_pose=laser_pose))
    inputs = FollowerInputs(follower, base_frame=frame, still_without_odometry="/odom" not in topics)
    cycles = []
    for t, _, _, method, msg in sorted(msgs, key=lambda m: m[:3]):
        cycles += [inputs.poll(t), getattr(inputs, method)(msg, t)]
    if inputs.deadline is not None:
        cycles.append(inputs.poll(inputs.deadline))
    cycles = [c for c in cycles if c is not None]
    first = cycles[0].stamp_ns
    rows = []
    for c in cycles:
        if c.reason == "no heading yet":
            continue
        tx, ty = c.target if c.target is not None else (math.nan, math.nan)
        rows.append({"t": (c.stamp_ns - first) / 1e9, "v": c.v, "omega": c.omega, "state": c.state,
                     "branch": c.branch, "heading": c.desired_heading, "target_x": tx, "target_y": ty})
    return rows


def assert_same_rows(got, want):
    assert len(got) == len(want) > 0
    for g, w in zip(got, want):
        for key in ("state", "branch"):
            assert g[key] == w[key], (g, w)
        for key in ("t", "v", "omega", "heading", "target_x", "target_y"):
            assert g[key] == w[key] or (math.isnan(g[key]) and math.isnan(w[key])), (key, g, w)


@pytest.mark.parametrize(("kind", "heading", "target", "frame"), [("ros1", "float64", "point", "base_link"),
                                                                  ("sqlite3", "imu", "pose", "base_footprint"),
                                                                  ("mcap", "odometry", "point", "base_link")])
def test_replay_equals_stepping_the_follower_on_the_same_messages(tmp_path, capsys, inputs, kind, heading, target,
                                                                  frame):
    bag = write_sim_bag(tmp_path / ("sim.bag" if kind == "ros1" else "sim"), inputs, kind, heading=heading,
                        target=target, frame=frame)
    out = tmp_path / "out"
    args = [str(bag), *TOPICS, "--bearing", "/bearing", "--odom", "/odom", "--out", str(out), "--json", "--no-gif"]
    assert cli.main(["replay", *args]) == 0
    summary = json.loads(capsys.readouterr().out)
    rows = read_csv(out / "commands.csv")
    want = reference(bag, {"/scan", "/heading", "/target", "/bearing", "/odom"}, frame=frame)
    assert_same_rows(rows, want)
    assert len(rows) == len(inputs) == summary["scans"] == summary["scans_in_bag"]
    assert rows[0]["t"] == 0.0 and rows[-1]["t"] == pytest.approx((len(inputs) - 1) * 0.1)
    assert summary["format"] == {"ros1": "ros1", "sqlite3": "ros2-sqlite3", "mcap": "ros2-mcap"}[kind]
    assert summary["seconds"] == pytest.approx((len(inputs) - 1) * 0.1)
    assert sum(summary["states"].values()) == sum(summary["branches"].values()) == len(rows)
    assert summary["states"] == {s: sum(r["state"] == s for r in rows) for s in {r["state"] for r in rows}}
    stats = heading_change_stats([r["heading"] for r in rows], 30.0)
    assert {k: summary[k] for k in stats} == stats and summary["max_heading_change_deg"] > 0
    # a detection 20 ms before its scan goes to that scan only, never again to a later one
    assert summary["scans_with_target"] == sum(inp["target"] is not None for inp in inputs) > 0
    assert summary["scans_with_bearing"] == sum(inp["bearing"] is not None for inp in inputs) > 0
    assert summary["messages"] == {"/scan": len(inputs), "/heading": len(inputs), "/odom": len(inputs),
                                   "/target": sum(inp["target"] is not None for inp in inputs),
                                   "/bearing": sum(inp["bearing"] is not None for inp in inputs)}
    assert json.loads((out / "metrics.json").read_text()) == summary
    assert (out / "headings.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # the commands bag: the input's format, one /cmd_vel and one /atstar/path per scan
    out_bag = out / ("commands.bag" if kind == "ros1" else "commands")
    assert out_bag.is_file() == (kind == "ros1")
    if kind != "ros1":
        assert (out_bag / "metadata.yaml").is_file() and list(out_bag.glob("*.db3"))
    written = read_bag(out_bag)
    twists = [(t, m) for topic, t, m in written if topic == "/cmd_vel"]
    paths = [(t, m) for topic, t, m in written if topic == "/atstar/path"]
    assert [t for t, _ in twists] == [t for t, _ in paths] == [T0_NS + k * PERIOD_NS for k in range(len(rows))]
    assert [(m.linear.x, m.angular.z) for _, m in twists] == [(r["v"], r["omega"]) for r in rows]
    assert all(m.header.frame_id == frame for _, m in paths)  # the base frame, named by the target's header
    assert summary["outputs"]["path_frame"] == frame
    assert paths[5][1].header.stamp.sec == (T0_NS + 5 * PERIOD_NS) // 10**9  # the scan's own stamp
    with_plan = [m for (_, m), r in zip(paths, rows) if r["branch"] not in ("none", "vfh")]
    assert with_plan and all(len(m.poses) > 1 for m in with_plan)
    start = with_plan[0].poses[0].pose.position
    assert (start.x, start.y) == (0.0, 0.0)  # the path starts at the robot, in the base frame


def test_replay_without_odometry_assumes_no_translation(tmp_path, capsys, inputs):
    bag = write_sim_bag(tmp_path / "sim.bag", inputs, "ros1", odom=False, bearing=False)
    out = tmp_path / "out"
    pose = ["--laser-pose", "-0.05,0.02,-0.01"]  # negative values need no "="
    assert cli.main(["replay", str(bag), *TOPICS, *pose, "--planner", "astar", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert f"{len(inputs)} scans over 5.9 s" in printed and "windows.gif" in printed
    topics = {"/scan", "/heading", "/target"}
    want = reference(bag, topics, planner="astar", laser_pose=(-0.05, 0.02, -0.01))
    assert_same_rows(read_csv(out / "commands.csv"), want)
    centred = reference(bag, topics, planner="astar")
    assert [r["omega"] for r in want] != [r["omega"] for r in centred]  # the laser's pose counts
    assert (out / "windows.gif").read_bytes()[:6] == b"GIF89a"
    with BagReader(bag, {"scan": "/scan", "heading": "/heading", "target": "/target"}) as reader:
        inputs = FollowerInputs(atstar.Follower("astar"), still_without_odometry=True)
        stepped = [c for c in replay_cycles(reader, inputs) if c.command is not None]
    assert len(stepped) == len(want) and {c.inputs["odometry"] for c in stepped} == {(0.0, 0.0, 0.0)}
    # replaying again into the same folder replaces the commands bag
    assert cli.main(["replay", str(bag), *TOPICS, "--out", str(out), "--no-gif", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["planner"] == "atstar"


def test_messages_go_in_by_stamp_not_by_receive_time(tmp_path):
    """The order the replay gives the node: header stamps; a Float64 (no header) by its receive time; at one stamp
    the odometry, heading, target and bearing before the scan; then as received; a message received more than
    REORDER_S after its stamp where it was received."""
    w = BagWriter(tmp_path / "m.bag", "ros1")
    m = w.msgs
    scan = atstar.Scan(np.full(181, 4.0), -math.pi / 2, math.pi / 180, 0.0, 8.0)
    ms = 1_000_000
    late = int(REORDER_S * 1000) + 1
    w.add("/scan", T0_NS + 10 * ms, m.scan(T0_NS + 100 * ms, scan))  # received first, stamped last of its cycle
    w.add("/odom", T0_NS + 20 * ms, m.odometry(T0_NS + 100 * ms, 1.0, 0.0, 0.0))
    w.add("/target", T0_NS + 30 * ms, m.point(T0_NS + 50 * ms, 2.0, 0.0))
    w.add("/heading", T0_NS + 40 * ms, m.float64(0.1))  # no header: at its receive time
    w.add("/scan", T0_NS + 200 * ms, m.scan(T0_NS + 200 * ms, scan))
    w.add("/target", T0_NS + (200 + late) * ms, m.point(T0_NS + 150 * ms, 3.0, 0.0))  # too late to reorder
    w.add("/scan", T0_NS + (300 + late) * ms, m.scan(T0_NS + (300 + late) * ms, scan))
    w.close()
    topics = {"scan": "/scan", "heading": "/heading", "target": "/target", "odom": "/odom"}
    with BagReader(tmp_path / "m.bag", topics) as reader:
        order = [((t - T0_NS) // ms, role) for t, role, _ in reader.in_stamp_order()]
    assert order == [(40, "heading"), (50, "target"), (100, "odom"), (100, "scan"), (200, "scan"),
                     (150, "target"), (300 + late, "scan")]


def test_a_target_slower_than_the_scans_goes_to_one_scan_each(tmp_path, capsys, inputs):
    """The recordings' finding: a 5 Hz detector and a 10 Hz laser on a moving robot. Each detection goes to one
    scan; the scans between see none (they were re-fed as fresh detections in the base frame before)."""
    w = BagWriter(tmp_path / "slow", "sqlite3")
    m = w.msgs
    for k, inp in enumerate(inputs):
        t = T0_NS + k * PERIOD_NS
        w.add("/heading", t, m.float64(inp["heading"]))
        if k % 2 == 0 and inp["target"] is not None:
            w.add("/target", t - 30_000_000, m.point(t, *inp["target"]))
        w.add("/scan", t, m.scan(t, inp["scan"]))
    w.close()
    out = tmp_path / "out"
    assert cli.main(["replay", str(tmp_path / "slow"), *TOPICS, "--out", str(out), "--no-gif", "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["scans_with_target"] == summary["messages"]["/target"] < summary["scans"] // 2 + 1


def test_replay_without_a_target_topic(tmp_path, capsys, inputs):
    bag = write_sim_bag(tmp_path / "sim", inputs[:20], "mcap")
    out = tmp_path / "out"
    assert cli.main(["replay", str(bag), "--scan", "/scan", "--heading", "/heading", "--bearing", "/bearing",
                     "--out", str(out), "--no-gif", "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["scans"] == 20 and summary["scans_with_target"] == 0 and "target" not in summary["topics"]
    assert summary["scans_with_bearing"] == sum(inp["bearing"] is not None for inp in inputs[:20]) > 0
    assert summary["outputs"]["path_frame"] == "base_link"


def test_a_failed_replay_leaves_no_out_folder(tmp_path, capsys, inputs):
    bag = write_sim_bag(tmp_path / "sim.bag", inputs[:5], "ros1")
    out = tmp_path / "new_out"
    one_line_error(capsys, [str(bag), "--scan", "/laser", "--heading", "/heading", "--out", str(out)])
    assert not out.exists()
    out.mkdir()  # a folder the user made stays
    one_line_error(capsys, [str(bag), "--scan", "/laser", "--heading", "/heading", "--out", str(out)])
    assert out.is_dir() and not any(out.iterdir())


def test_replay_as_a_library_call(tmp_path, inputs):
    from atstar.ros import bag as rosbag

    bag = write_sim_bag(tmp_path / "sim.bag", inputs[:15], "ros1")
    calls = []
    summary = rosbag.replay(bag, scan="/scan", heading="/heading", target="/target", out=tmp_path / "lib", gif=False,
                            progress=lambda what, done, total: calls.append((what, done, total)))
    assert summary["scans"] == 15 and (tmp_path / "lib" / "commands.csv").is_file()
    assert calls[-1] == ("replaying", 15, 15) and [c[1] for c in calls] == sorted(c[1] for c in calls)
    with pytest.raises(rosbag.BagError, match="--heading /nope: no such topic"):
        rosbag.replay(bag, scan="/scan", heading="/nope", out=tmp_path / "lib2", gif=False)


def write_bag(path, kind, messages):
    w = BagWriter(path, kind)
    for topic, t, msg in messages:
        w.add(topic, t, msg)
    w.close()
    return path


def one_line_error(capsys, argv):
    assert cli.main(["replay", *argv, "--no-gif", "--json"]) == 2  # --json: no progress lines
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("atstar replay: error: ")
    return err


def test_bad_bags_are_one_line_errors(tmp_path, capsys, inputs):
    bag = write_sim_bag(tmp_path / "sim.bag", inputs[:5], "ros1")
    out = ["--out", str(tmp_path / "out")]
    err = one_line_error(capsys, [str(bag), "--scan", "/laser", "--heading", "/heading", "--target", "/target", *out])
    assert "--scan /laser: no such topic in" in err and "/scan (sensor_msgs/LaserScan)" in err
    err = one_line_error(capsys, [str(bag), "--scan", "/scan", "--heading", "/target", "--target", "/target", *out])
    assert ("--heading /target: expected sensor_msgs/Imu or nav_msgs/Odometry or std_msgs/Float64, the bag has "
            "geometry_msgs/PointStamped") in err
    err = one_line_error(capsys, [str(bag), "--scan", "/odom", "--heading", "/heading", "--target", "/target", *out])
    assert "--scan /odom: expected sensor_msgs/LaserScan, the bag has nav_msgs/Odometry" in err
    m = Messages(ros1=True)
    empty = write_bag(tmp_path / "empty.bag", "ros1", [("/heading", T0_NS, m.float64(0.0)),
                                                       ("/target", T0_NS, m.point(T0_NS, 1.0, 0.0))])
    err = one_line_error(capsys, [str(empty), "--scan", "/heading", "--heading", "/heading", "--target", "/target",
                                  *out])
    assert "--scan /heading: expected sensor_msgs/LaserScan" in err
    scan = m.scan(T0_NS, inputs[0]["scan"])
    late = write_bag(tmp_path / "late.bag", "ros1", [("/scan", T0_NS, scan), ("/heading", T0_NS + 1, m.float64(0.0)),
                                                     ("/target", T0_NS, m.point(T0_NS, 1.0, 0.0))])
    err = one_line_error(capsys, [str(late), *TOPICS, *out])
    assert "--heading /heading: no heading was received at or before any of the 1 scans" in err
    err = one_line_error(capsys, [str(tmp_path / "nosuch.bag"), *TOPICS, *out])
    assert "nosuch.bag: no such bag" in err
    (tmp_path / "notes.txt").write_text("hello")
    err = one_line_error(capsys, [str(tmp_path / "notes.txt"), *TOPICS, *out])
    assert "notes.txt: not a bag" in err
    (tmp_path / "folder").mkdir()
    err = one_line_error(capsys, [str(tmp_path / "folder"), *TOPICS, *out])
    assert "folder: not a ROS 2 bag folder (it has no metadata.yaml)" in err
    err = one_line_error(capsys, [str(bag), *TOPICS, "--laser-pose", "0.1,0", *out])
    assert "--laser-pose: expected three numbers X,Y,YAW" in err


@pytest.mark.parametrize("kind", ["ros1", "sqlite3", "mcap"])
def test_truncated_bags(tmp_path, capsys, inputs, kind):
    bag = write_sim_bag(tmp_path / ("sim.bag" if kind == "ros1" else "sim"), inputs[:20], kind)
    data_file = bag if kind == "ros1" else next(p for p in bag.iterdir() if p.suffix in (".db3", ".mcap"))
    raw = data_file.read_bytes()
    data_file.write_bytes(raw[: len(raw) // 2])
    err = one_line_error(capsys, [str(bag), *TOPICS, "--out", str(tmp_path / "out")])
    assert f"{bag}: cannot read the bag" in err
    assert not (tmp_path / "out" / "commands.csv").exists()


@pytest.mark.parametrize("kind", ["ros1", "sqlite3"])
def test_a_message_that_does_not_deserialize_mid_bag(tmp_path, capsys, inputs, kind):
    w = BagWriter(tmp_path / ("bad.bag" if kind == "ros1" else "bad"), kind)
    m = w.msgs
    for k, inp in enumerate(inputs[:12]):
        t = T0_NS + k * PERIOD_NS
        w.add("/heading", t, m.float64(inp["heading"]))
        w.add("/target", t, m.point(t, 2.0, 0.0))
        w.add("/scan", t, m.scan(t, inp["scan"]), cut=40 if k == 8 else None)  # the 9th cut short
    w.close()
    out = tmp_path / "out"
    err = one_line_error(capsys, [str(w.writer.path), *TOPICS, "--out", str(out)])
    assert f"{w.writer.path}: cannot read the bag, truncated or damaged?" in err
    # nothing half-written is left behind, nor the folder the replay made
    assert not out.exists()


def test_a_folder_that_is_not_our_bag_is_not_replaced(tmp_path, capsys, inputs):
    bag = write_sim_bag(tmp_path / "sim", inputs[:5], "sqlite3")
    out = tmp_path / "out"
    (out / "commands").mkdir(parents=True)
    (out / "commands" / "precious.txt").write_text("keep me")
    err = one_line_error(capsys, [str(bag), *TOPICS, "--out", str(out)])
    assert "is not a bag written by atstar replay" in err
    assert (out / "commands" / "precious.txt").read_text() == "keep me"


def test_a_ros2_storage_file_replays_like_its_folder(tmp_path, capsys, inputs):
    bag = write_sim_bag(tmp_path / "sim", inputs[:10], "mcap")
    mcap = next(bag.glob("*.mcap"))
    for path, out in ((bag, "a"), (mcap, "b")):
        assert cli.main(["replay", str(path), *TOPICS, "--out", str(tmp_path / out), "--no-gif", "--json"]) == 0
        capsys.readouterr()
    assert (tmp_path / "a" / "commands.csv").read_text() == (tmp_path / "b" / "commands.csv").read_text()


def test_missing_rosbags_names_the_extra(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "rosbags", None)  # import rosbags now raises ImportError
    err = one_line_error(capsys, [str(tmp_path / "any.bag"), *TOPICS])
    assert "needs the rosbags package: python -m pip install 'atstar[ros]'" in err


def test_heading_statistics_are_the_simulators():
    from atstar import sim

    config = sim.SimConfig(follower=atstar.FollowerConfig(heading_threshold_deg=10.0))  # A* ignores it
    run = sim.simulate("moving", "astar", seed=2, config=config)
    stats = heading_change_stats(run.log["desired_heading"], 10.0)
    assert stats == {k: run.metrics[k] for k in stats}
    assert stats["heading_changes_over_threshold"] >= 1  # not a trivial series
    assert heading_change_stats(np.array([np.nan, 0.2]), 30.0)["max_heading_change_deg"] is None


def test_a_jittered_bag_replays_to_the_clean_ones_commands_bit_for_bit(tmp_path, capsys):
    """A simulated bag (atstar run --as-messages --bag) and the same bag with every receive time delayed by a seeded
    0-40 ms, stamps and messages unchanged, as a real recording has them: the same commands, bit for bit, equal to
    the node's inputs given the messages in stamp order and to the run's own commands."""
    spec = atstar.sim.scenario("moving")
    spec["duration"] = 8.0
    scen = tmp_path / "short.json"
    scen.write_text(json.dumps(spec))
    assert cli.main(["run", "--scenario", str(scen), "--as-messages", "--bag", str(tmp_path / "clean"), "--out",
                     str(tmp_path / "run"), "--json"]) == 0
    capsys.readouterr()
    log = np.load(tmp_path / "run" / "log_moving_atstar.npz")
    jitter_bag(tmp_path / "clean", tmp_path / "jittered", max_ms=40.0, seed=7)
    got = {}
    for name in ("clean", "jittered"):
        assert cli.main(["replay", str(tmp_path / name), "--scan", "/scan", "--heading", "/imu", "--target",
                         "/person", "--odom", "/odom", "--people", "/people", "--out", str(tmp_path / f"out_{name}"),
                         "--no-gif", "--json"]) == 0
        got[name] = json.loads(capsys.readouterr().out), read_csv(tmp_path / f"out_{name}" / "commands.csv")
    received = [(t, topic) for topic, t, _ in read_bag(tmp_path / "jittered")]
    assert received != sorted(received, key=lambda r: (r[0] // PERIOD_NS, r[1]))  # the jitter reorders topics
    (clean_summary, clean), (jittered_summary, jittered) = got["clean"], got["jittered"]
    assert_same_rows(jittered, clean)
    assert [r["v"] for r in clean] == log["v"].tolist() and [r["omega"] for r in clean] == log["omega"].tolist()
    node = reference(tmp_path / "jittered", {"/scan", "/imu", "/person", "/odom", "/people"})
    assert_same_rows(node, clean)
    for key in ("scans", "scans_with_target", "states", "odom_late", "dropped_messages"):
        assert jittered_summary[key] == clean_summary[key], key
    assert clean_summary["scans_with_target"] > 0 and clean_summary["odom_late"] == 0
