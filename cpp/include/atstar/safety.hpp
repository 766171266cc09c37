#pragma once
/// \file safety.hpp
/// The follower's safety layer (docs/algorithm.md section 11): the command is
/// checked in space and time against the obstacle points and the predicted
/// people before it is sent (a time-indexed check of the rolled-out command
/// over a dynamic window, or velocity obstacles), and a collision monitor in
/// the style of Nav2's collision_monitor (stop and slow-down zones, an
/// "approach" check of the time before collision) is the last layer.
///
/// Everything is in the robot frame at the current time (REP-103: x forward,
/// y left, metres; radians; seconds). The robot is a unicycle: a command
/// (v, omega) held for t seconds moves it along an exact arc.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "atstar/footprint.hpp"

namespace atstar {

/// Obstacle points in the robot frame: `count` (x, y) pairs at `xy` (m).
struct PointsView {
  const double* xy = nullptr;
  std::size_t count = 0;
};

/// Predicted people in the robot frame: `tracks` people, each at `steps` times
/// 0, step, 2 step, ... s. `xy` holds tracks x steps x 2 values (m), `radius`
/// tracks x steps (the body's radius plus the prediction's uncertainty, m),
/// `followed` one flag per track: the followed person is to be followed at the
/// following distance, not avoided: the robot only has to be able to stop
/// before touching them. A person is taken to stand at their last prediction
/// beyond it.
struct PeopleView {
  const double* xy = nullptr;
  const double* radius = nullptr;
  const std::uint8_t* followed = nullptr;
  std::size_t tracks = 0;
  std::size_t steps = 0;
  double step = 0.1;
};

/// \throws std::invalid_argument naming the field: null arrays with tracks,
/// steps 0 with tracks, step not finite and > 0, a non-finite value.
void check_people(const PeopleView& people);

/// How a candidate command is checked against what is around.
enum class CheckMode : std::uint8_t {
  /// The command held over the horizon on its exact arc, against the points
  /// and every person at their predicted position at each moment (a
  /// time-indexed DWA over predicted positions).
  rollout = 0,
  /// Velocity obstacles for agents that do not cooperate: the robot moves
  /// straight with the command's velocity after `vo_turn_time` s of turning,
  /// every person keeps the velocity of their first prediction step, points
  /// stand still; times to collision in closed form.
  velocity_obstacle = 1,
  /// No check: the desired command (within the limits) goes to the monitor.
  none = 2,
};

/// Parameters of the check and the monitor (the safety fields of
/// atstar.FollowerConfig).
struct SafetyOptions {
  CheckMode mode = CheckMode::rollout;
  /// Look-ahead of the check and the approach (s).
  double horizon = 2.0;
  /// Kept beyond the footprint from obstacle points and the followed person (m).
  double margin = 0.05;
  /// Kept beyond the footprint from other people (m).
  double people_margin = 0.15;
  /// A command that meets another person sooner than this (s) is unsafe.
  double people_time = 2.0;
  /// A command holds this long (s) before braking can begin: one control
  /// cycle plus the actuation latency.
  double reaction = 0.1;
  /// Vehicle limits: speeds (m/s, rad/s) and accelerations (m/s², rad/s²).
  double v_max = 1.5;
  double omega_max = 1.5;
  double accel_max = 1.5;
  double decel_max = 3.0;
  double alpha_max = 6.0;
  /// The emergency stop's deceleration (m/s²), above decel_max.
  double emergency_decel = 6.0;
  /// Samples of the window of target commands (speeds x turn rates) when the
  /// desired command is unsafe; a target is what the limits reach within
  /// window_time s, reached at the limits and then held (the command sent is
  /// the first cycle toward it).
  int v_samples = 7;
  int omega_samples = 9;
  double window_time = 0.5;
  /// Velocity obstacles: the command turns this long (s) before going straight.
  double vo_turn_time = 0.5;
  /// Monitor: a body within stop_margin of the footprint in the direction of
  /// motion stops the robot; within slowdown_margin caps |v| at
  /// slowdown_ratio x v_max (m, m, ratio).
  double stop_margin = 0.03;
  double slowdown_margin = 0.10;
  double slowdown_ratio = 0.5;
  /// Monitor's approach: the robot slows so that a collision of the current
  /// command with a point or another person lies at least this far ahead (s).
  double time_before_collision = 1.0;
};

/// \throws std::invalid_argument naming the first bad field.
void check_safety_options(const SafetyOptions& options);

/// Times (s) before a command's motion comes within the margins: of the
/// points and the followed person (`stop`), of the other people (`people`).
/// +infinity when not within the horizon. A body already within its margin
/// counts at 0 only if the motion brings the robot closer to it.
struct CollisionTimes {
  double stop = std::numeric_limits<double>::infinity();
  double people = std::numeric_limits<double>::infinity();
  /// The least predicted surface gap (m) to another person over the horizon (rollout only).
  double gap = std::numeric_limits<double>::infinity();
};

/// The times before collision of the command (v, omega), computed as
/// `options.mode` says (rollout for `none`).
CollisionTimes collision_times(const Footprint& footprint, const SafetyOptions& options, double v, double omega,
                               const PointsView& points, const PeopleView& people);

/// The command within the limits: v toward `v` within [v0 - decel_max dt, v0 + accel_max dt]
/// (braking when the sign changes), omega toward `omega` within alpha_max dt
/// of omega0, both within [v_min, v_max] and +-omega_max.
void limit_command(const SafetyOptions& options, double v, double omega, double v0, double omega0, double dt,
                   double v_min, double& v_out, double& omega_out);

/// What the check did.
struct CheckResult {
  double v = 0.0;
  double omega = 0.0;
  /// The desired command (within the limits) passed unchanged.
  bool passed = true;
  /// Some candidate met every requirement (false: the least unsafe was taken).
  bool feasible = true;
  CollisionTimes times;
  /// Candidates checked, the desired one included (1 when it passed): check_command tries the
  /// window's targets cheapest first and stops at the first safe one; check_command_exhaustive
  /// checks all of them.
  int evaluated = 0;
};

/// The check: the desired command (v, omega), within the limits from the
/// current (v0, omega0), if it is safe; else the first cycle toward the safe
/// target of the window nearest to it (speed and turn-rate differences, each
/// over its maximum, squared); when none is safe, toward the least unsafe (the
/// latest collision, then the widest predicted gap to other people, then the
/// nearest to the desired command). A target is checked as the motion that
/// ramps to it at the limits (a step at the ramp's middle) after the latency
/// (reaction - dt) and holds it. Safe: the robot
/// can stop (reaction, then decel_max) before the points and the followed
/// person (`stop` time), and meets no other person within people_time.
/// `v_min` (<= 0, m/s) is how fast the robot may reverse now (0: not at all).
/// \throws std::invalid_argument for a non-finite argument or dt <= 0.
CheckResult check_command(const Footprint& footprint, const SafetyOptions& options, double v, double omega, double v0,
                          double omega0, double dt, double v_min, const PointsView& points, const PeopleView& people);

/// check_command's plain form, the reference its tests hold it to: every target of the window checked
/// in full, in the grid's order (speeds outer, turn rates inner), each against the best so far. The
/// same v, omega, passed, feasible and times as check_command, bit for bit; only `evaluated` differs
/// (all of the window). check_command gets there by checking the targets cheapest first, up to the
/// first safe one, and by stopping a target's rollout as soon as the contacts found show it unsafe
/// or, when none is safe, ranked after the best so far.
CheckResult check_command_exhaustive(const Footprint& footprint, const SafetyOptions& options, double v,
                                     double omega, double v0, double omega0, double dt, double v_min,
                                     const PointsView& points, const PeopleView& people);

/// The monitor's action, from none to the hardest.
enum class MonitorAction : std::uint8_t { none = 0, slowdown = 1, approach = 2, stop = 3, emergency = 4 };

/// What the monitor sends.
struct MonitorResult {
  double v = 0.0;
  double omega = 0.0;
  MonitorAction action = MonitorAction::none;
  /// The time before collision of the command it was given (s, +infinity: none within the horizon).
  double time_to_collision = std::numeric_limits<double>::infinity();
};

/// The collision monitor on the command (v, omega) about to be sent, the robot
/// moving at v0 now: stop and slow-down zones around the footprint in the
/// direction of motion, and the approach check (the time before collision of
/// the command against the points and every person where they are now, as
/// Nav2's monitor takes its sources; where people go is the check's). It only slows the
/// robot, within decel_max; where decel_max cannot stop the robot before the
/// collision, it brakes at emergency_decel (action `emergency`).
/// \throws std::invalid_argument for a non-finite argument or dt <= 0.
MonitorResult monitor_command(const Footprint& footprint, const SafetyOptions& options, double v, double omega,
                              double v0, double dt, const PointsView& points, const PeopleView& people);

}  // namespace atstar
