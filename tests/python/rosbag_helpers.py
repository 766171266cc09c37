"""Bags for the replay tests, written with rosbags' own writers and message
classes from simulator runs (``simulate(..., record_inputs=True)``)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from atstar import sim

#: Receive time of the first cycle (ns): a realistic epoch, so that stamps have seconds and nanoseconds.
T0_NS = 1_700_000_000 * 10**9
PERIOD_NS = 100_000_000  # 10 Hz, the simulator's cycle


def sim_inputs(scenario: str = "moving", seconds: float = 6.0, seed: int = 0) -> list[dict]:
    spec = sim.scenario(scenario)
    spec["duration"] = seconds
    return sim.simulate(spec, "atstar", seed=seed, record_inputs=True).inputs


def typestore(ros1: bool):
    from rosbags.typesys import Stores, get_typestore

    return get_typestore(Stores.ROS1_NOETIC if ros1 else Stores.ROS2_HUMBLE)


class Messages:
    """Message constructors of one typestore (ROS 1 headers carry a seq)."""

    def __init__(self, ros1: bool) -> None:
        self.ros1 = ros1
        self.ts = typestore(ros1)
        self.T = self.ts.types

    def header(self, t_ns: int, frame: str):
        stamp = self.T["builtin_interfaces/msg/Time"](sec=t_ns // 10**9, nanosec=t_ns % 10**9)
        Header = self.T["std_msgs/msg/Header"]
        return Header(seq=0, stamp=stamp, frame_id=frame) if self.ros1 else Header(stamp=stamp, frame_id=frame)

    def quaternion(self, yaw: float):
        return self.T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2))

    def pose(self, x: float, y: float, yaw: float):
        point = self.T["geometry_msgs/msg/Point"](x=x, y=y, z=0.0)
        return self.T["geometry_msgs/msg/Pose"](position=point, orientation=self.quaternion(yaw))

    def scan(self, t_ns: int, scan):
        return self.T["sensor_msgs/msg/LaserScan"](
            header=self.header(t_ns, "laser"), angle_min=scan.angle_min,
            angle_max=scan.angle_min + scan.angle_increment * (len(scan.ranges) - 1),
            angle_increment=scan.angle_increment, time_increment=0.0, scan_time=0.1, range_min=scan.range_min,
            range_max=scan.range_max, ranges=np.asarray(scan.ranges, dtype=np.float32),
            intensities=np.zeros(0, dtype=np.float32))

    def float64(self, value: float):
        return self.T["std_msgs/msg/Float64"](data=float(value))

    def imu(self, t_ns: int, yaw: float):
        zero3 = self.T["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0)
        cov = np.zeros(9, dtype=np.float64)
        return self.T["sensor_msgs/msg/Imu"](header=self.header(t_ns, "imu"), orientation=self.quaternion(yaw),
                                             orientation_covariance=cov, angular_velocity=zero3,
                                             angular_velocity_covariance=cov, linear_acceleration=zero3,
                                             linear_acceleration_covariance=cov)

    def odometry(self, t_ns: int, x: float, y: float, yaw: float):
        cov = np.zeros(36, dtype=np.float64)
        zero3 = self.T["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0)
        pose = self.T["geometry_msgs/msg/PoseWithCovariance"](pose=self.pose(x, y, yaw), covariance=cov)
        twist = self.T["geometry_msgs/msg/TwistWithCovariance"](
            twist=self.T["geometry_msgs/msg/Twist"](linear=zero3, angular=zero3), covariance=cov)
        return self.T["nav_msgs/msg/Odometry"](header=self.header(t_ns, "odom"), child_frame_id="base_link",
                                               pose=pose, twist=twist)

    def point(self, t_ns: int, x: float, y: float, frame: str = "base_link"):
        point = self.T["geometry_msgs/msg/Point"](x=float(x), y=float(y), z=0.0)
        return self.T["geometry_msgs/msg/PointStamped"](header=self.header(t_ns, frame), point=point)

    def pose_stamped(self, t_ns: int, x: float, y: float, frame: str = "base_link"):
        return self.T["geometry_msgs/msg/PoseStamped"](header=self.header(t_ns, frame),
                                                       pose=self.pose(float(x), float(y), 0.0))


class BagWriter:
    """A ROS 1 .bag or a ROS 2 bag (sqlite3 or mcap), messages added by topic and receive time."""

    def __init__(self, path: Path, kind: str) -> None:
        from rosbags.rosbag1 import Writer as Writer1
        from rosbags.rosbag2 import StoragePlugin
        from rosbags.rosbag2 import Writer as Writer2

        self.kind = kind
        self.msgs = Messages(kind == "ros1")
        if kind == "ros1":
            self.writer = Writer1(path)
        else:
            plugin = StoragePlugin.MCAP if kind == "mcap" else StoragePlugin.SQLITE3
            self.writer = Writer2(path, version=9, storage_plugin=plugin)
        self.writer.open()
        self.connections: dict[str, object] = {}

    def add(self, topic: str, t_ns: int, msg, *, cut: int | None = None) -> None:
        """Write ``msg``; ``cut`` keeps only its first bytes (a message that does not deserialize)."""
        ts = self.msgs.ts
        if topic not in self.connections:
            self.connections[topic] = self.writer.add_connection(topic, msg.__msgtype__, typestore=ts)
        data = ts.serialize_ros1(msg, msg.__msgtype__) if self.kind == "ros1" else ts.serialize_cdr(msg, msg.__msgtype__)
        self.writer.write(self.connections[topic], t_ns, bytes(data)[:cut])

    def close(self) -> None:
        self.writer.close()


def compose(pose, step):
    """Pose (x, y, yaw) moved by ``step`` = (dx, dy, dyaw) in its own frame."""
    x, y, yaw = pose
    dx, dy, dyaw = step
    return (x + math.cos(yaw) * dx - math.sin(yaw) * dy, y + math.sin(yaw) * dx + math.cos(yaw) * dy, yaw + dyaw)


def write_sim_bag(path: Path, inputs: list[dict], kind: str = "ros1", *, heading: str = "float64",
                  target: str = "point", odom: bool = True, bearing: bool = True,
                  frame: str = "base_link") -> Path:
    """A simulator run as a bag: /scan at each cycle's receive time; /heading at the same instant; /target
    (when the camera saw the person) 20 ms before, /bearing 10 ms before and /odom 5 ms before it."""
    bag = BagWriter(path, kind)
    m = bag.msgs
    pose = (0.0, 0.0, 0.0)
    for k, inp in enumerate(inputs):
        t = T0_NS + k * PERIOD_NS
        if inp["odometry"] is not None:
            pose = compose(pose, inp["odometry"])
        if odom:
            bag.add("/odom", t - 5_000_000, m.odometry(t - 5_000_000, *pose))
        if inp["target"] is not None:
            tx, ty = inp["target"]
            make = m.point if target == "point" else m.pose_stamped
            msg = make(t - 20_000_000, tx, ty, frame)
            bag.add("/target", t - 20_000_000, msg)
        if bearing and inp["bearing"] is not None:
            bag.add("/bearing", t - 10_000_000, m.float64(inp["bearing"]))
        bag.add("/scan", t, m.scan(t, inp["scan"]))
        h = inp["heading"]
        bag.add("/heading", t, m.float64(h) if heading == "float64" else m.imu(t, h) if heading == "imu"
                else m.odometry(t, 0.0, 0.0, h))
    bag.close()
    return path


def read_bag(path: Path) -> list[tuple[str, int, object]]:
    """Every message of a bag: (topic, receive time, message), in receive-time order."""
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    with AnyReader([path], default_typestore=get_typestore(Stores.ROS2_HUMBLE)) as reader:
        return [(c.topic, t, reader.deserialize(raw, c.msgtype)) for c, t, raw in reader.messages()]


def jitter_bag(src: Path, dst: Path, max_ms: float = 40.0, seed: int = 0) -> Path:
    """``src`` (a ROS 2 bag) rewritten to ``dst`` with every message's receive time delayed by a seeded uniform
    0..``max_ms`` ms, as a real recording has them; the messages (and so their stamps) are the same bytes."""
    from rosbags.highlevel import AnyReader
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import Stores, get_typestore

    rng = np.random.default_rng(seed)
    store = get_typestore(Stores.ROS2_HUMBLE)
    with AnyReader([src], default_typestore=store) as reader:
        conns = {c.id: c for c in reader.connections}
        items = [(t + int(rng.uniform(0.0, max_ms * 1e6)), i, c.id, bytes(raw))
                 for i, (c, t, raw) in enumerate(reader.messages())]
    plugin = StoragePlugin.MCAP if any(src.glob("*.mcap")) else StoragePlugin.SQLITE3
    writer = Writer(dst, version=9, storage_plugin=plugin)
    writer.open()
    out = {cid: writer.add_connection(c.topic, c.msgtype, typestore=store) for cid, c in conns.items()}
    for t, _, cid, raw in sorted(items):
        writer.write(out[cid], t, raw)
    writer.close()
    return dst
