"""atstar on ROS: the messages, bags, and the nodes.

- [`atstar.ros.messages`][atstar.ros.messages]: ROS messages in and out by their fields (duck
  typed), without a ROS installation; its functions are here too
  (``atstar.ros.scan_from_msg``, ...). It gathers
  [`atstar.ros.reading`][atstar.ros.reading] (messages in and their checks),
  [`atstar.ros.writing`][atstar.ros.writing] (messages out: sensors, commands, markers, diagnostics),
  [`atstar.ros.odometry`][atstar.ros.odometry] (the odometry buffer, poses in time) and
  [`atstar.ros.fields`][atstar.ros.fields] (fields, numbers, quaternions, stamps).
- [`atstar.ros.inputs`][atstar.ros.inputs]: what a follower node does with its messages
  (stamps, odometry, the person, staleness), without ROS.
- [`atstar.ros.bag`][atstar.ros.bag]: replaying a recorded bag (what ``atstar replay``
  does) and writing a simulator run as a bag (needs ``rosbags``).
- [`atstar.ros.node`][atstar.ros.node]: the follower as a ROS 2 lifecycle node (needs rclpy).
- [`atstar.ros.simnode`][atstar.ros.simnode]: the simulator as a ROS 2 node (needs rclpy).
"""

from . import messages
from .messages import *  # noqa: F403
from .messages import __all__ as _messages_all

__all__ = ["messages", *_messages_all]
