"""ROS messages in and out, without a ROS installation: the one import for all of them
(``from atstar.ros import messages``, or ``atstar.ros.*``), made of four modules:

- [`atstar.ros.reading`][atstar.ros.reading]: messages in and their checks (headings, positions,
  odometry poses, scans, grids, detections, mount poses; the checks a node drops a bad message by).
- [`atstar.ros.writing`][atstar.ros.writing]: messages out as dicts (sensors, commands, paths, grids,
  and what a node shows: the window, markers and its diagnostics).
- [`atstar.ros.odometry`][atstar.ros.odometry]: poses in time (the odometry buffer, the motion between
  two poses, a point carried from one pose to another).
- [`atstar.ros.fields`][atstar.ros.fields]: what every message is made of (fields by path, checked
  numbers, yaw and quaternions, stamps and headers).

Everything works on anything shaped like the messages (duck typing):
ROS 2 (rclpy) and ROS 1 (rospy) message objects, the message classes of the
``rosbags`` package, dicts and simple namespaces. Messages going out are
plain dicts with the fields of the ROS message, nested as in the message
(``{"linear": {"x": ...}, ...}``), which a ROS node copies into its message
type and ``atstar replay`` writes into bags. A GridMap's row 0 is the image's
top row and an OccupancyGrid's the bottom (at the origin), so the rows are
flipped both ways.
"""

from __future__ import annotations

from .fields import float32, quaternion_from_yaw, stamp_to_msg, yaw_from_quaternion
from .odometry import OdometryBuffer, carry_point, relative_pose
from .reading import (
    MAX_POSITION_M,
    check_imu,
    check_odometry,
    check_scan,
    grid_from_msg,
    laser_poses_from_tf,
    people_from_msg,
    point_from_msg,
    pose2d_from_msg,
    scan_from_msg,
    stamp_ns,
    state_values,
    yaw_from_msg,
)
from .writing import ERROR as ERROR  # the diagnostic levels: messages.OK ... (not in atstar.ros.*)
from .writing import OK as OK
from .writing import STALE as STALE
from .writing import WARN as WARN
from .writing import (
    clock_to_msg,
    grid_to_msg,
    imu_to_msg,
    markers_to_msg,
    odometry_to_msg,
    path_to_msg,
    people_to_msg,
    point_to_msg,
    scan_to_msg,
    state_to_msg,
    twist_stamped_to_msg,
    twist_to_msg,
    window_to_msg,
)

__all__ = [
    "MAX_POSITION_M",
    "OdometryBuffer",
    "carry_point",
    "check_imu",
    "check_odometry",
    "check_scan",
    "clock_to_msg",
    "float32",
    "grid_from_msg",
    "imu_to_msg",
    "laser_poses_from_tf",
    "markers_to_msg",
    "odometry_to_msg",
    "people_from_msg",
    "people_to_msg",
    "point_to_msg",
    "scan_to_msg",
    "stamp_ns",
    "state_to_msg",
    "state_values",
    "twist_stamped_to_msg",
    "window_to_msg",
    "grid_to_msg",
    "path_to_msg",
    "point_from_msg",
    "pose2d_from_msg",
    "quaternion_from_yaw",
    "relative_pose",
    "scan_from_msg",
    "stamp_to_msg",
    "twist_to_msg",
    "yaw_from_msg",
    "yaw_from_quaternion",
]
