"""``atstar_follower``: the follower as a ROS 2 lifecycle node (rclpy).

Started by ``atstar ros2 follow [--ros-args ...]`` or ``python -m
atstar.ros.node``, which configure and activate it unless ``--no-autostart``
(as Nav2's lifecycle manager's ``autostart``). What it does with each message
is [`atstar.ros.inputs.FollowerInputs`][atstar.ros.inputs.FollowerInputs] (the same code that
``atstar run --as-messages`` runs in process); this module is the ROS side:
parameters ([`atstar.ros.params`][atstar.ros.params]), QoS, subscriptions, publishers, the
lifecycle, the clock and the watchdog.

- Subscriptions (created on activate, so a publisher that sees them matched
  talks to an active node): one ``sensor_msgs/LaserScan`` per ``scan_topics``
  entry (created last, so that in one executor wake-up the other inputs of a
  cycle are taken first), ``imu``, ``odom``, ``person``, ``person_bearing``,
  ``people`` and ``people_similarity``.
- Publishers: ``cmd_vel`` first (Twist, or TwistStamped with
  ``enable_stamped_cmd_vel``), then ``~/state`` (diagnostic_msgs, reliable and
  transient local: a late subscriber gets the last state), ``~/path``,
  ``~/window`` and ``~/markers`` (built and published only in a cycle in which
  they have a subscriber). The messages are filled in place
  ([`atstar.ros.outputs.NodeOutputs`][atstar.ros.outputs.NodeOutputs]).
- The watchdog runs every 0.05 s on the steady clock (on ``/clock`` under
  ``use_sim_time``): no scan for ``stale_timeout`` or a heading that old
  publishes a zero command and state "stale". Deactivation and shutdown
  publish a zero command.
- No callback lets an exception out (one would end the node): a cycle that
  raises, in the step or anywhere in a callback, publishes a zero command and
  state "error" (level ERROR, the exception named in the status message and in
  ``last_error``, counted in ``errors``), and the next message is taken as usual.
"""

from __future__ import annotations

import math
import signal
import sys
import time
from functools import partial
from typing import Any

import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PointStamped, PoseArray, PoseStamped, Twist, TwistStamped
from nav_msgs.msg import OccupancyGrid, Odometry, Path
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, SetParametersResult
from rclpy.clock import Clock, ClockType
from rclpy.executors import ExternalShutdownException
from rclpy.lifecycle import LifecycleNode, LifecycleState, TransitionCallbackReturn
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from rclpy.signals import SignalHandlerOptions
from sensor_msgs.msg import Imu, LaserScan
from std_msgs.msg import Float32MultiArray, Float64, Int32
from std_srvs.srv import Trigger
from visualization_msgs.msg import MarkerArray

from ..follow import Follower
from ..sim import Cycle
from . import messages as m
from .inputs import FollowerInputs, choose_nearest_ahead, choose_track, describe
from .outputs import NodeOutputs
from .params import follower_config, mounts, parameters

__all__ = ["NODE_NAME", "FollowerNode", "main", "sensor_qos"]

NODE_NAME = "atstar_follower"
#: The watchdog's period (s): a stream stopped for stale_timeout (0.5 s) is answered within 0.55 s.
WATCHDOG_S = 0.05


def sensor_qos(kind: str) -> QoSProfile:
    """The sensors' QoS: ROS 2's sensor-data profile (best effort, the last 5), or reliable (the last 10)."""
    if kind == "sensor_data":
        return qos_profile_sensor_data
    return QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)


def _descriptor(p: Any) -> ParameterDescriptor:
    d = ParameterDescriptor(description=p.description + (f" ({p.range_text})" if p.choices else ""))
    if p.low is not None and isinstance(p.default, float):
        d.floating_point_range = [FloatingPointRange(from_value=float(p.low), to_value=float(p.high), step=0.0)]
    elif p.low is not None and isinstance(p.default, int) and not isinstance(p.default, bool):
        d.integer_range = [IntegerRange(from_value=int(p.low), to_value=int(p.high), step=1)]
    if not p.runtime:
        d.additional_constraints = "applied at the next configure"
    return d


def _parameter_type(p: Any) -> Parameter.Type:
    return {"bool": Parameter.Type.BOOL, "int": Parameter.Type.INTEGER, "double": Parameter.Type.DOUBLE,
            "string": Parameter.Type.STRING, "string[]": Parameter.Type.STRING_ARRAY,
            "double[]": Parameter.Type.DOUBLE_ARRAY}[p.type_name]


class FollowerNode(LifecycleNode):
    """The follower node (see the module's docstring). ``kwargs`` go to rclpy's Node
    (``parameter_overrides``, ``namespace``, ...)."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(NODE_NAME, **kwargs)
        self._params = {p.name: p for p in parameters()}
        for p in self._params.values():
            self.declare_parameter(p.name, p.default, _descriptor(p))
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self.follower: Follower | None = None
        self.inputs: FollowerInputs | None = None
        self._pubs: dict[str, Any] = {}
        self._subs: list[Any] = []
        self._timer: Any = None
        self._wait_timer: Any = None  # a scan waits for its odometry until it fires
        self._service: Any = None
        self._active = False
        self._last: Any = None  # the last cycle's command
        self._cycles = 0
        self._rebuild = False
        self._changed: set[str] = set()
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)  # its now() is time.monotonic_ns() (CLOCK_MONOTONIC)
        self.outputs = NodeOutputs()
        self._name: str | None = None  # the fully qualified name, asked once

    # -- parameters ---------------------------------------------------------

    def values(self) -> dict[str, Any]:
        """Every parameter's current value."""
        return {name: self.get_parameter(name).value for name in self._params}

    def _check(self, values: dict[str, Any]) -> None:
        """Raise ValueError naming the parameter when ``values`` cannot run."""
        for name in ("planner", "heading_source", "qos", "laser_poses_from", "person_type"):
            p = self._params[name]
            if values[name] not in p.choices:
                raise ValueError(f"{name}: expected one of {', '.join(p.choices)}, got {values[name]!r}")
        for name in ("stale_timeout", "person_max_range"):
            v = values[name]
            if not (isinstance(v, float) and math.isfinite(v) and v > 0):
                raise ValueError(f"{name}: expected a number > 0, got {v!r}")
        wait = values["odom_wait"]
        if not (isinstance(wait, float) and math.isfinite(wait) and wait >= 0):
            raise ValueError(f"odom_wait: expected seconds >= 0, got {wait!r}")
        if not values["scan_topics"] or not all(isinstance(t, str) and t for t in values["scan_topics"]):
            raise ValueError(f"scan_topics: expected one or more topic names, got {values['scan_topics']!r}")
        mounts(values["laser_poses"], len(values["scan_topics"]))
        follower_config(values)

    def _on_set_parameters(self, changes: list[Parameter]) -> SetParametersResult:
        values = self.values()
        for change in changes:
            if change.name in self._params:
                values[change.name] = change.value
        try:
            self._check(values)
        except (TypeError, ValueError) as exc:
            return SetParametersResult(successful=False, reason=" ".join(str(exc).split()))
        runtime = {c.name for c in changes if c.name in self._params and self._params[c.name].runtime}
        if self.follower is not None and runtime:
            self._changed |= runtime
            self._rebuild = True  # applied at the next scan (the values are set once this callback returns)
        return SetParametersResult(successful=True)

    def _apply_changes(self) -> None:
        """The runtime parameters changed since the last scan: the limits in place; a follower parameter or the
        planner builds a new Follower (the tracked person is re-acquired)."""
        values = self.values()
        changed, self._changed, self._rebuild = self._changed, set(), False
        self._values.update({k: values[k] for k in changed})
        if changed - {"stale_timeout", "person_max_range", "odom_wait", "publish_window", "publish_markers"}:
            self._build(self._values)
            self.inputs.reset_clock(self._now())  # type: ignore[union-attr]
            self.get_logger().info(f"{', '.join(sorted(changed))} changed: a new follower")
        else:
            inputs = self.inputs
            assert inputs is not None
            inputs.stale_ns = int(self._values["stale_timeout"] * 1e9)
            inputs.odom_wait_ns = int(round(self._values["odom_wait"] * 1e9))
            inputs.person_max_range = self._values["person_max_range"]

    def _build(self, values: dict[str, Any]) -> None:
        config = follower_config(values)
        self.follower = Follower(values["planner"], config)
        inputs = FollowerInputs(self.follower, lasers=len(values["scan_topics"]), heading=values["heading_source"],
                                base_frame=values["base_frame"], odom_frame=values["odom_frame"],
                                stale_s=values["stale_timeout"], person_max_range=values["person_max_range"],
                                odom_wait_s=values["odom_wait"])
        if self.inputs is not None:
            inputs.dropped, inputs.received = self.inputs.dropped, self.inputs.received
            inputs.errors, inputs.last_error = self.inputs.errors, self.inputs.last_error
            inputs.odom_late = self.inputs.odom_late
        self.inputs = inputs
        self._rebuild = False

    # -- the lifecycle ------------------------------------------------------

    def on_configure(self, state: LifecycleState) -> TransitionCallbackReturn:
        values = self.values()
        try:
            self._check(values)
            if values["laser_poses_from"] == "tf_static":
                raise ValueError("laser_poses_from: tf_static needs tf2_msgs, which the ROS 2 wheels on PyPI do not "
                                 "have; in a sourced ROS 2 installation read the mounts with 'ros2 run "
                                 "tf2_ros tf2_echo' and set laser_poses")
        except ValueError as exc:
            self.get_logger().error(f"cannot configure: {exc}")
            return TransitionCallbackReturn.FAILURE
        self._values = values
        self._build(values)
        reliable = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        twist = TwistStamped if values["enable_stamped_cmd_vel"] else Twist
        self._pubs = {"cmd_vel": self.create_lifecycle_publisher(twist, values["cmd_vel_topic"], reliable),
                      "state": self.create_lifecycle_publisher(DiagnosticArray, "~/state", latched),
                      "path": self.create_lifecycle_publisher(Path, "~/path", reliable),
                      "window": self.create_lifecycle_publisher(OccupancyGrid, "~/window", reliable),
                      "markers": self.create_lifecycle_publisher(MarkerArray, "~/markers", reliable)}
        self._service = self.create_service(Trigger, "~/set_target", self._on_set_target)
        self.get_logger().info(f"configured: planner {values['planner']}, scans on {', '.join(values['scan_topics'])}, "
                               f"qos {values['qos']}")
        return TransitionCallbackReturn.SUCCESS

    def on_activate(self, state: LifecycleState) -> TransitionCallbackReturn:
        values = self._values
        qos = sensor_qos(values["qos"])
        inputs = self.inputs
        assert inputs is not None
        inputs.reset_clock(self._now())
        feed = self._feed
        self._subs = [
            self.create_subscription(Odometry, values["odom_topic"], feed("on_odom"), qos),
            self.create_subscription(Imu, values["imu_topic"], feed("on_imu"), qos),
            self.create_subscription(PointStamped if values["person_type"] == "point" else PoseStamped,
                                     values["person_topic"], feed("on_person"), qos),
            self.create_subscription(Float64, values["person_bearing_topic"], feed("on_bearing"), qos),
            self.create_subscription(Float32MultiArray, values["people_similarity_topic"], feed("on_similarities"),
                                     qos),
            self.create_subscription(PoseArray, values["people_topic"], feed("on_people"), qos),
            self.create_subscription(Int32, "~/target_id", self._guarded(self._on_target_id), 10),
        ]
        for i, topic in enumerate(values["scan_topics"]):  # last: see the module's docstring
            self._subs.append(self.create_subscription(LaserScan, topic,
                                                       self._guarded(partial(self._on_scan, laser=i)), qos))
        clock = self.get_clock() if self._sim_time() else self._steady
        self._timer = self.create_timer(WATCHDOG_S, self._guarded(self._watchdog), clock=clock)
        result = super().on_activate(state)
        self._active = True
        self._publish_state(self._stamp_now(), "stale", "activated: no scan yet", m.STALE)
        return result

    def on_deactivate(self, state: LifecycleState) -> TransitionCallbackReturn:
        self._stop("deactivated")
        self._teardown_inputs()
        return super().on_deactivate(state)

    def on_cleanup(self, state: LifecycleState) -> TransitionCallbackReturn:
        self._teardown_outputs()
        self.follower = self.inputs = None
        return super().on_cleanup(state)

    def on_shutdown(self, state: LifecycleState) -> TransitionCallbackReturn:
        if self._active:
            self._stop("shutdown")
            self._teardown_inputs()
        self._teardown_outputs()
        return TransitionCallbackReturn.SUCCESS

    def _teardown_inputs(self) -> None:
        self._active = False
        for sub in self._subs:
            self.destroy_subscription(sub)
        self._subs = []
        for timer in (self._timer, self._wait_timer):
            if timer is not None:
                self.destroy_timer(timer)
        self._timer = self._wait_timer = None

    def _teardown_outputs(self) -> None:
        for pub in self._pubs.values():
            self.destroy_lifecycle_publisher(pub)
        self._pubs = {}
        if self._service is not None:
            self.destroy_service(self._service)
            self._service = None

    # -- time ---------------------------------------------------------------

    def _sim_time(self) -> bool:
        return bool(self.get_parameter("use_sim_time").value)

    def _now(self) -> int:
        """Receive time (ns): the steady clock, or /clock under use_sim_time (the node's clock is on ROS time
        exactly then: rclpy's TimeSource switches it with the parameter). ``time.monotonic_ns()`` reads the
        steady clock's CLOCK_MONOTONIC without ``Clock.now()``'s Time object (~25 µs on a loaded machine)."""
        clock: Any = self.get_clock()  # a ROSClock
        if clock.ros_time_is_active:
            return clock.now().nanoseconds
        return time.monotonic_ns()

    def _stamp_now(self) -> int:
        clock: Any = self.get_clock()  # a ROSClock
        return clock.now().nanoseconds if clock.ros_time_is_active else time.time_ns()

    # -- the cycle ----------------------------------------------------------

    def _guarded(self, callback: Any) -> Any:
        """``callback`` that never raises into the executor: an exception is a failed cycle (see `_fail()`)."""
        def run(*args: Any) -> Any:
            try:
                return callback(*args)
            except Exception as exc:  # one bad cycle must not end the node
                name = getattr(callback, "__name__", None) or getattr(getattr(callback, "func", None), "__name__", "")
                self._fail(f"{name.lstrip('_') or 'a callback'} raised {describe(exc)}")
                return None

        return run

    def _feed(self, method: str) -> Any:
        """A subscription's callback: the message to the inputs' ``method`` (looked up at each message: a new
        follower has new inputs) with its receive time, guarded; a scan that waited for odometry and goes on
        now (``on_odom`` returns its cycle) is published."""
        def take(msg: Any) -> None:
            began = time.perf_counter()
            self._poll()
            inputs = self.inputs
            if inputs is None or not self._active:
                return
            cycle = getattr(inputs, method)(msg, self._now())
            if cycle is not None:
                self._answer(cycle, began)

        take.__name__ = method
        return self._guarded(take)

    def _poll(self) -> None:
        """A scan that has waited odom_wait for its odometry goes on now."""
        inputs = self.inputs
        if inputs is not None and inputs.held is not None and self._active:
            began = time.perf_counter()
            cycle = inputs.poll(self._now())
            if cycle is not None:
                self._answer(cycle, began)

    def _arm(self) -> None:
        """A one-shot timer at the waiting scan's deadline (the odometry may come first: then it finds none)."""
        inputs = self.inputs
        if inputs is None or inputs.deadline is None or self._wait_timer is not None:
            return
        clock = self.get_clock() if self._sim_time() else self._steady

        def fire() -> None:
            self.destroy_timer(self._wait_timer)
            self._wait_timer = None
            self._poll()
            self._arm()  # a newer scan may wait now

        delay = max(1e-4, (inputs.deadline - self._now()) / 1e9)
        self._wait_timer = self.create_timer(delay, self._guarded(fire), clock=clock)

    def _fail(self, reason: str, stamp_ns: int | None = None, counted: bool = False) -> None:
        """A zero command and state "error" (level ERROR, ``reason`` in the status message), counted in the
        inputs' ``errors`` unless they did (``counted``: a step that raised)."""
        try:  # it runs in the guard's except: nothing here may raise into the executor either
            inputs = self.inputs
            if inputs is not None:
                inputs.stop()
                if not counted:
                    inputs.errors += 1
                    inputs.last_error = reason
            self.get_logger().error(f"a cycle failed: {reason}; a zero command, the next cycle goes on",
                                    throttle_duration_sec=1.0)
            if not self._pubs:
                return
            stamp = self._stamp_now() if stamp_ns is None else stamp_ns
            try:
                self._publish_twist((0.0, 0.0), stamp)
            finally:
                self._publish_state(stamp, "error", reason, m.ERROR)
        except Exception as exc:
            try:
                self.get_logger().error(f"a cycle failed ({reason}) and so did its zero command: {describe(exc)}")
            except Exception:  # the logger itself: nothing more to do
                pass

    def _on_scan(self, msg: Any, laser: int) -> None:
        began = time.perf_counter()
        if self._rebuild:
            self._apply_changes()
        inputs = self.inputs
        if inputs is None or not self._active:
            return
        self._poll()
        cycle = inputs.on_scan(msg, self._now(), laser)
        if cycle is not None:
            self._answer(cycle, began)
        self._arm()

    def _answer(self, cycle: Any, began: float) -> None:
        """Publish a cycle's outcome: the command and what goes with it, or a stop (stale, error)."""
        stamp = self._stamp_now() if cycle.stamp_ns is None else cycle.stamp_ns
        if cycle.state == "error":
            self._fail(cycle.reason or "error", stamp, counted=True)
        elif cycle.command is None:
            self._stop(cycle.reason or cycle.state, stamp)
        else:
            self._publish(stamp, cycle.command, cycle.inputs, began)

    def _watchdog(self) -> None:
        if self.inputs is None or not self._active:
            return
        self._poll()
        reason = self.inputs.stale(self._now())
        if reason is not None:
            self._stop(reason)

    def _stop(self, reason: str, stamp_ns: int | None = None) -> None:
        """A zero command and state "stale" (the reason in the status message)."""
        if self.inputs is not None:
            self.inputs.stop()
        if not self._pubs:
            return
        stamp = self._stamp_now() if stamp_ns is None else stamp_ns
        self._publish_twist((0.0, 0.0), stamp)
        self._publish_state(stamp, "stale", reason, m.STALE)

    def _publish_twist(self, command: Any, stamp_ns: int) -> None:
        values = self._values
        self._pubs["cmd_vel"].publish(self.outputs.twist(command, stamped=values["enable_stamped_cmd_vel"],
                                                      frame_id=values["base_frame"], stamp_ns=stamp_ns))

    def _wanted(self, name: str) -> bool:
        """Whether output ``name`` (path, window, markers) has a subscriber: nobody sees it otherwise (they
        are volatile: a later subscriber gets the next cycle's), and building it costs the executor time
        that the next scan waits for."""
        return bool(self._pubs[name].get_subscription_count())

    def _publish(self, stamp_ns: int, cmd: Any, given: dict[str, Any], began: float) -> None:
        self._cycles += 1
        self._last = cmd
        self._publish_twist(cmd, stamp_ns)
        to_cmd_us = (time.perf_counter() - began) * 1e6
        values, window = self._values, self.follower.config.window  # type: ignore[union-attr]
        plan = cmd.plan
        report: dict[str, Any] = {
            "state": cmd.state, "planner": values["planner"], "branch": "none" if plan is None else plan.branch,
            "v": float(cmd.v),
            "omega": float(cmd.omega),
            "desired_heading": math.nan if cmd.desired_heading is None else float(cmd.desired_heading),
            "window_heading": math.nan if plan is None or plan.heading is None else float(plan.heading),
            "target_x": None if cmd.target is None else float(cmd.target[0]),
            "target_y": None if cmd.target is None else float(cmd.target[1]),
            "goal_row": None if cmd.goal is None else int(cmd.goal[0]),
            "goal_col": None if cmd.goal is None else int(cmd.goal[1]),
            "seen": bool(cmd.estimate is not None and cmd.estimate.seen),
            "target_id": -1 if cmd.estimate is None else int(getattr(cmd.estimate, "id", -1)),
            "people": len(getattr(cmd, "people", ())),
            "thinned": plan is not None and plan.skeleton is not None,
            "safety": "none" if cmd.safety is None else cmd.safety.action,
            **dict(zip(("safety_changed", "ttc"), Cycle.safety_of(cmd))),
            "planner_ms": cmd.timings["planning"] / 1e3 if plan is not None else math.nan,
            **{f"{k}_us": float(v) for k, v in cmd.timings.items()},
            "scan_to_cmd_us": to_cmd_us,
            "given_target": given.get("target") is not None, "given_bearing": given.get("bearing") is not None,
            "given_odometry": given.get("odometry") is not None, "dt": float(given.get("dt", math.nan)),
            "cycles": self._cycles,
            "dropped": sum(self.inputs.dropped.values()),  # type: ignore[union-attr]
        }
        level = m.OK if cmd.state in ("following", "close") else m.WARN
        self._publish_state(stamp_ns, cmd.state, cmd.state, level, report)
        frame, out = values["base_frame"], self.outputs
        if self._wanted("path"):
            self._pubs["path"].publish(out.path(plan, window, frame, stamp_ns))
        if values["publish_window"] and self._wanted("window"):
            self._pubs["window"].publish(out.window(cmd.window, window, frame, stamp_ns))
        if values["publish_markers"] and self._wanted("markers"):
            self._pubs["markers"].publish(out.markers(cmd, window, frame, stamp_ns))

    def _publish_state(self, stamp_ns: int, state: str, message: str, level: int,
                       report: dict[str, Any] | None = None) -> None:
        values = dict(report or {"state": state})
        inputs = self.inputs
        if inputs is not None:
            values.update({f"dropped_{k}": n for k, n in sorted(inputs.dropped.items())})
            if inputs.dropped:
                values["last_dropped"] = getattr(inputs, "last_drop", "")
            values["odom_late"] = inputs.odom_late
            values["errors"] = inputs.errors
            if inputs.errors:
                values["last_error"] = inputs.last_error
        if self._name is None:
            self._name = self.get_fully_qualified_name()
        self._pubs["state"].publish(self.outputs.state(values, stamp_ns, name=self._name, level=level, message=message))

    def _on_target_id(self, msg: Any) -> None:
        ok, text = choose_track(self.follower, int(msg.data))
        (self.get_logger().info if ok else self.get_logger().warning)(f"~/target_id: {text}")

    def _on_set_target(self, request: Any, response: Any) -> Any:
        try:
            ok, text = choose_nearest_ahead(self.follower, self._last)
        except Exception as exc:  # answered, never raised into the executor
            ok, text = False, f"set_target raised {describe(exc)}"
        response.success, response.message = ok, text
        return response


def _executor() -> Any:
    """rclpy's EventsExecutor (Jazzy's, experimental; callbacks in the order their events arrived, without the
    per-wake-up wait-set rebuild that costs the default executor ~1 ms here), else the single-threaded one."""
    try:
        from rclpy.experimental import EventsExecutor
    except ImportError:
        from rclpy.executors import SingleThreadedExecutor

        return SingleThreadedExecutor()
    return EventsExecutor()


def run(autostart: bool = True, args: list[str] | None = None) -> int:
    """Run the node until Ctrl-C (or SIGTERM); ``args`` are ROS arguments (``--ros-args ...``).

    rclpy's own signal handlers are left out: they would shut the context down before the node
    could publish the zero command that shutdown owes the robot. Ctrl-C and SIGTERM set a flag
    that the spin loop reads (within 0.1 s), rather than raising inside a callback.
    """
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    stop: list[int] = []

    def on_signal(signum: int, frame: Any) -> None:
        stop.append(signum)

    previous = {sig: signal.signal(sig, on_signal) for sig in (signal.SIGINT, signal.SIGTERM)}
    node = FollowerNode()
    try:
        if autostart:
            if node.trigger_configure() != TransitionCallbackReturn.SUCCESS:
                node.get_logger().error("configure failed (see above); the node stays unconfigured")
            else:
                node.trigger_activate()
        executor = _executor()
        executor.add_node(node)
        while rclpy.ok() and not stop:  # not executor.spin(): the EventsExecutor's does not return at Ctrl-C
            executor.spin_once(timeout_sec=0.1)
    except ExternalShutdownException:
        pass
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        if node._active and rclpy.ok():
            node._stop("shutdown")
            node.trigger_shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


def main(argv: list[str] | None = None) -> int:
    """``python -m atstar.ros.node [--no-autostart] [--ros-args ...]`` (and ``ros2 run atstar follow``)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    autostart = "--no-autostart" not in argv
    argv = [a for a in argv if a != "--no-autostart"]
    return run(autostart, [sys.argv[0], *argv])


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

