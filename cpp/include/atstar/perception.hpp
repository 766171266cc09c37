#pragma once
/// \file perception.hpp
/// The follower's perception (ALGORITHM.md sections 1 and 11): a laser scan's
/// hit points (ROS REP-117), and the rolling window built from them with the
/// person's returns cleared and a short memory of the obstacles the laser no
/// longer sees.
///
/// Points are (x, y) metres in the robot frame (REP-103: x forward, y left),
/// packed as pairs. The window's geometry and inflation are window.hpp's.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "atstar/footprint.hpp"
#include "atstar/types.hpp"
#include "atstar/window.hpp"

namespace atstar {

/// A planar laser scan as sensor_msgs/LaserScan holds it: `ranges[i]` (m) along
/// `angle_min + i * angle_increment` (radians, the laser's frame).
struct ScanView {
  const double* ranges = nullptr;
  std::size_t count = 0;
  double angle_min = 0.0;
  double angle_increment = 0.0;
  double range_min = 0.0;
  double range_max = 0.0;
};

/// What a scan's readings were (ROS REP-117), counted by scan_points.
struct ScanTally {
  /// Points given: valid returns and too-close readings outside the footprint.
  std::size_t points = 0;
  /// Valid returns and too-close readings inside the footprint (the robot itself), dropped.
  std::size_t footprint = 0;
  /// -infinity readings (too close to measure), each a point at range_min unless inside the footprint.
  std::size_t too_close = 0;
  /// +infinity readings: nothing within range along the beam (no point, but valid).
  std::size_t no_return = 0;
  /// NaN and finite ranges outside [range_min, range_max] (Hokuyo drivers' 0.0 error code among them): no point.
  std::size_t invalid = 0;

  /// No reading says anything about the world around the robot: no point outside the footprint
  /// and no +infinity. A sensor fault (an all-NaN scan, a blinded or disconnected scanner), not
  /// free space; an all-+infinity scan is valid ("nothing within range").
  bool blind() const { return points == 0 && no_return == 0; }
};

/// The scan's obstacle points in the robot frame, and each one's beam index
/// (REP-117): a finite range within [range_min, range_max] gives a point,
/// -infinity (too close to measure) a point at range_min; +infinity, NaN and
/// finite ranges outside the limits give none (so does 0.0, the error code
/// Hokuyo drivers write, below any range_min > 0; a scan that says range_min
/// = 0 makes 0.0 a return at the laser: contact, the safe reading). `laser_pose` is the scanner's (x, y, yaw) in the robot
/// frame. Points strictly inside `footprint` (robot frame; nullptr: none) are
/// the robot's own body and are dropped. Appends to `xy` (pairs) and `beams`;
/// returns what the readings were. The arithmetic is numpy's (same results as
/// atstar.follow.scan_points had in numpy).
ScanTally scan_points(const ScanView& scan, const double laser_pose[3], const Footprint* footprint,
                      std::vector<double>& xy, std::vector<std::int64_t>& beams);

/// As above without a footprint; returns the number of points.
std::size_t scan_points(const ScanView& scan, const double laser_pose[3], std::vector<double>& xy,
                        std::vector<std::int64_t>& beams);

/// Parameters of the Perception (the perception fields of atstar.FollowerConfig).
struct PerceptionOptions {
  /// The window and its inflation rules.
  WindowOptions window;
  /// Obstacles outside the laser's field of view are remembered this long (s).
  double memory = 1.0;
  /// The tracker asks where obstacles were this long ago (s); points are kept
  /// for max(memory, static_after).
  double static_after = 0.5;
  /// The person's returns are cleared within this distance (m) of a fresh
  /// estimate: person radius plus person_clear.
  double person_clear_radius = 0.45;
};

/// Throws std::invalid_argument naming the first bad field (window: as
/// check_window_options; memory, static_after finite and > 0;
/// person_clear_radius finite and >= 0).
void check_perception_options(const PerceptionOptions& options);

/// What one laser sees this step: its mount (x, y, yaw) in the robot frame (m, m, radians) and
/// the bearing interval [fov_low, fov_high] of its beams (radians, in the laser's frame).
struct LaserView {
  double x = 0.0, y = 0.0, yaw = 0.0;
  double fov_low = 0.0, fov_high = 0.0;
};

/// Throws std::invalid_argument when a view's numbers are not finite.
void check_laser_view(const LaserView& view);

/// The person whose returns are cleared from the window: a fresh estimate.
struct PersonView {
  /// Position (m, robot frame).
  double x = 0.0, y = 0.0;
  /// Indices of this scan's points that are the person's (numpy-style: negative counts from the end).
  const std::int64_t* points = nullptr;
  std::size_t count = 0;
};

/// Builds the rolling window each step and keeps the obstacle memory.
class Perception {
 public:
  /// \throws as check_perception_options.
  explicit Perception(const PerceptionOptions& options = PerceptionOptions());

  /// Forget the memory.
  void reset();

  /// Move the memory by the robot's motion since the last step (dx, dy in the
  /// previous robot frame, m; dyaw radians) and age it by dt (s); points older
  /// than max(memory, static_after) are dropped.
  void carry(double dx, double dy, double dyaw, double dt);

  /// The remembered points seen at least `age` seconds ago (the person's
  /// included), appended to `out` as pairs; returns how many.
  std::size_t old_points(double age, std::vector<double>& out) const;

  /// The window from this step's points (`xy`, `count`, robot frame; every
  /// laser's, one after the other): the person's returns (their points and
  /// any point within person_clear_radius of them) removed, the remembered
  /// points of the last `memory` seconds that no laser can see now (outside
  /// the field of view of each of the `view_count` `views`) added, rasterised
  /// as rasterize_window does into `out`. The obstacle points rasterised go
  /// to `obstacles` (pairs, replaced). Then these points are remembered.
  /// Returns the distance (m) from the robot's centre to the nearest
  /// obstacle point (+infinity without one).
  /// \throws std::out_of_range for a person point index outside the points;
  /// std::invalid_argument when `out` is not N x N or a view is not finite.
  double build(const double* xy, std::size_t count, const PersonView* person, const LaserView* views,
               std::size_t view_count, Eigen::Ref<GridU8, 0, Eigen::OuterStride<>> out,
               std::vector<double>& obstacles);

  /// Remembered points (pairs), their ages (s) and whether each was the person's.
  const std::vector<double>& points() const { return pts_; }
  const std::vector<double>& ages() const { return age_; }
  const std::vector<std::uint8_t>& person_flags() const { return person_; }

 private:
  PerceptionOptions options_;
  double keep_;
  std::vector<double> pts_;
  std::vector<double> age_;
  std::vector<std::uint8_t> person_;
  std::vector<std::uint8_t> mine_;
};

}  // namespace atstar
