#pragma once
/// \file arc.hpp
/// The unicycle's exact arc, the core's one copy (atstar.frames.arc_pose is the Python one, and
/// tests/python/test_kinematics.py holds them to each other): a command (v, omega) held for t
/// seconds from the origin, heading 0, in the frame the robot starts in (REP-103: x forward,
/// y left, metres, radians).

#include <cmath>

namespace atstar {

/// Below this turn rate (rad/s) the arc is the straight line (its limit as omega -> 0).
constexpr double kStraightOmega = 1e-9;
/// A turning radius above this (m) is taken as a straight line by the closed-form checks (over 3 m
/// of travel a radius of 1e6 m strays 5 µm from the line).
constexpr double kStraightRadius = 1e6;

/// The pose (x, y, th) after t s of (v, omega) from the origin, heading 0.
inline void arc_pose(double v, double omega, double t, double& x, double& y, double& th) {
  th = omega * t;
  if (std::fabs(omega) > kStraightOmega) {
    x = v / omega * std::sin(th);
    y = v / omega * (1.0 - std::cos(th));
  } else {
    x = v * t;
    y = 0.0;
  }
}

}  // namespace atstar
