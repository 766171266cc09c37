#include "atstar/perception.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "atstar/detail/hypot_compare.hpp"
#include "atstar/detail/view_cone.hpp"
#include "atstar/frames.hpp"

namespace atstar {

ScanTally scan_points(const ScanView& scan, const double laser_pose[3], const Footprint* footprint,
                      std::vector<double>& xy, std::vector<std::int64_t>& beams) {
  ScanTally tally;
  for (std::size_t i = 0; i < scan.count; ++i) {
    const double r = scan.ranges[i];
    double dist;
    if (std::isfinite(r) && r >= scan.range_min && r <= scan.range_max) {
      dist = r;
    } else if (std::isinf(r) && r < 0) {  // too close to measure: an obstacle as near as can be
      dist = scan.range_min;
      ++tally.too_close;
    } else {
      if (std::isinf(r)) {
        ++tally.no_return;
      } else {
        ++tally.invalid;
      }
      continue;
    }
    const double a = scan.angle_min + scan.angle_increment * static_cast<double>(i) + laser_pose[2];
    const double x = laser_pose[0] + dist * std::cos(a), y = laser_pose[1] + dist * std::sin(a);
    if (footprint != nullptr && footprint->contains(x, y)) {
      ++tally.footprint;
      continue;
    }
    xy.push_back(x);
    xy.push_back(y);
    beams.push_back(static_cast<std::int64_t>(i));
    ++tally.points;
  }
  return tally;
}

std::size_t scan_points(const ScanView& scan, const double laser_pose[3], std::vector<double>& xy,
                        std::vector<std::int64_t>& beams) {
  return scan_points(scan, laser_pose, nullptr, xy, beams).points;
}

void check_perception_options(const PerceptionOptions& o) {
  check_window_options(o.window);
  check_finite_positive(o.memory, "memory");
  check_finite_positive(o.static_after, "static_after");
  if (!std::isfinite(o.person_clear_radius) || o.person_clear_radius < 0.0) {
    throw std::invalid_argument("person_clear_radius: " + std::to_string(o.person_clear_radius) +
                                " must be a finite number >= 0");
  }
}

void check_laser_view(const LaserView& v) {
  for (double x : {v.x, v.y, v.yaw, v.fov_low, v.fov_high}) {
    if (!std::isfinite(x)) throw std::invalid_argument("laser view: mount (x, y, yaw) and field of view must be finite");
  }
}

Perception::Perception(const PerceptionOptions& options) : options_(options) {
  check_perception_options(options_);
  keep_ = std::max(options_.memory, options_.static_after) + 1e-6;
}

void Perception::reset() {
  pts_.clear();
  age_.clear();
  person_.clear();
}

void Perception::carry(double dx, double dy, double dyaw, double dt) {
  const double c = std::cos(dyaw), s = std::sin(dyaw);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < age_.size(); ++i) {
    const double age = age_[i] + dt;
    if (!(age <= keep_)) continue;
    const double x = pts_[2 * i] - dx, y = pts_[2 * i + 1] - dy;  // into the new frame: translate, then rotate
    pts_[2 * kept] = c * x + s * y;
    pts_[2 * kept + 1] = -s * x + c * y;
    age_[kept] = age;
    person_[kept] = person_[i];
    ++kept;
  }
  pts_.resize(2 * kept);
  age_.resize(kept);
  person_.resize(kept);
}

std::size_t Perception::old_points(double age, std::vector<double>& out) const {
  std::size_t n = 0;
  for (std::size_t i = 0; i < age_.size(); ++i) {
    if (age_[i] >= age - 1e-9) {
      out.push_back(pts_[2 * i]);
      out.push_back(pts_[2 * i + 1]);
      ++n;
    }
  }
  return n;
}

double Perception::build(const double* xy, std::size_t count, const PersonView* person, const LaserView* views,
                         std::size_t view_count, Eigen::Ref<GridU8, 0, Eigen::OuterStride<>> out,
                         std::vector<double>& obstacles) {
  const PerceptionOptions& o = options_;
  for (std::size_t v = 0; v < view_count; ++v) check_laser_view(views[v]);
  mine_.assign(count, 0);
  const detail::RadiusTest clear(o.person_clear_radius);
  if (person != nullptr) {
    for (std::size_t k = 0; k < person->count; ++k) {
      std::int64_t i = person->points[k];
      const auto n = static_cast<std::int64_t>(count);
      if (i < -n || i >= n) {
        throw std::out_of_range("person points: index " + std::to_string(i) + " is outside the scan's " +
                                std::to_string(count) + " points");
      }
      mine_[static_cast<std::size_t>(i < 0 ? i + n : i)] = 1;
    }
    for (std::size_t i = 0; i < count; ++i) {
      if (clear.within(xy[2 * i] - person->x, xy[2 * i + 1] - person->y)) mine_[i] = 1;
    }
  }
  obstacles.clear();
  for (std::size_t i = 0; i < count; ++i) {
    if (mine_[i]) continue;
    obstacles.push_back(xy[2 * i]);
    obstacles.push_back(xy[2 * i + 1]);
  }
  // Remembered points no laser can see now (outside every field of view: beside and behind the robot).
  // (each view as a cone: the same answer as the bearing test, detail::in_view_by_bearing, without
  // its atan2 for the points clearly inside or outside)
  thread_local std::vector<detail::ViewCone> cones;  // scratch: its buffer is kept from call to call
  cones.clear();
  for (std::size_t v = 0; v < view_count; ++v) cones.emplace_back(views[v]);
  auto in_view = [&](double x, double y) {
    for (const detail::ViewCone& cone : cones) {
      if (cone.contains(x, y)) return true;
    }
    return false;
  };
  for (std::size_t i = 0; i < age_.size(); ++i) {
    if (!(age_[i] <= o.memory) || person_[i]) continue;
    const double x = pts_[2 * i], y = pts_[2 * i + 1];
    if (in_view(x, y)) continue;
    if (person != nullptr && !clear.beyond(x - person->x, y - person->y)) continue;
    obstacles.push_back(x);
    obstacles.push_back(y);
  }
  const double nearest = rasterize_window(obstacles.data(), obstacles.size() / 2, o.window, out);
  pts_.insert(pts_.end(), xy, xy + 2 * count);
  age_.insert(age_.end(), count, 0.0);
  person_.insert(person_.end(), mine_.begin(), mine_.end());
  return nearest;
}

}  // namespace atstar
