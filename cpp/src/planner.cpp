#include "atstar/planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "atstar/los.hpp"

namespace atstar {

namespace {

using Clock = std::chrono::steady_clock;

// A candidate or a connection path must beat the A* path's heading change by
// more than rounding noise.
constexpr double kBetter = 1e-9;

double micros(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

}  // namespace

void check_planner_options(const PlannerOptions& options) {
  check_lookahead(options.lookahead);
  if (!std::isfinite(options.heading_threshold) || options.heading_threshold < 0.0) {
    throw std::invalid_argument("heading_threshold: " + std::to_string(options.heading_threshold) +
                                " must be a finite angle >= 0 (radians)");
  }
  check_clearance(options.clearance);
  for (const double r : options.candidate_radii) {
    if (!std::isfinite(r) || !(r > 0.0)) {
      throw std::invalid_argument("candidate_radii: " + std::to_string(r) + " must be a finite number of cells > 0");
    }
  }
  if (options.path_mode != PathMode::kPulled && options.path_mode != PathMode::kGrid) {
    throw std::invalid_argument("path_mode: " + std::to_string(static_cast<int>(options.path_mode)) +
                                " is neither pulled (0) nor grid (1)");
  }
}

void Replanner::shape(const std::vector<Cell>& path, const FreeRef& free, std::size_t via,
                      std::vector<Point>& vertices, std::vector<Point>& smoothed) {
  const FreeRef* check = options_.smoothing_checks_obstacles || options_.path_mode == PathMode::kPulled ? &free : nullptr;
  shape_path(path.data(), path.size(), check, options_.path_mode, options_.clearance, via, vertices, smoothed,
             &puller_);
}

Replanner::Replanner(const PlannerOptions& options) : options_(options) { check_planner_options(options_); }

Branch Replanner::plan(FreeRef free, Cell start, Cell goal, std::optional<double> prev_heading) {
  return run(free, nullptr, start, goal, prev_heading);
}

Branch Replanner::plan(FreeRef free, CostRef cost, Cell start, Cell goal, std::optional<double> prev_heading) {
  return run(free, &cost, start, goal, prev_heading);
}

Branch Replanner::run(FreeRef free, const CostRef* cost, Cell start, Cell goal, std::optional<double> prev_heading) {
  if (prev_heading && !std::isfinite(*prev_heading)) {
    throw std::invalid_argument("prev_heading: " + std::to_string(*prev_heading) + " is not a finite angle");
  }
  const Clock::time_point t0 = Clock::now();
  timings_ = PlanTimings{};
  path_.clear();
  astar_path_.clear();
  vertices_.clear();
  smoothed_.clear();
  candidates_.clear();
  heading_.reset();
  astar_heading_.reset();
  connection_.reset();
  thinned_ = false;

  AStarOptions search;
  search.diagonal = options_.diagonal;
  search.corner_cutting = options_.corner_cutting;
  const Point origin = to_point(start);
  const auto find = [&](Cell from, Cell to) {
    return cost ? astar_.search(free, *cost, from, to, search) : astar_.search(free, from, to, search);
  };

  // 1. Plain A* (with the cost grid, if any), smoothed, and its LOS heading.
  const SearchStats first = find(start, goal);
  const Clock::time_point t1 = Clock::now();
  timings_.astar = micros(t0, t1);
  if (first.status != SearchStatus::kFound) {
    branch_ = Branch::kNoPath;
    timings_.total = micros(t0, Clock::now());
    return branch_;
  }
  astar_path_.assign(astar_.path().begin(), astar_.path().end());
  shape(astar_path_, free, 0, vertices_, smoothed_);
  astar_heading_ = los_heading(smoothed_.data(), smoothed_.size(), origin, options_.lookahead);
  const Clock::time_point t2 = Clock::now();
  timings_.smoothing = micros(t1, t2);
  path_ = astar_path_;
  heading_ = astar_heading_;
  branch_ = Branch::kAStar;

  // 2. The heading test (section 6).
  if (!options_.thinning || !prev_heading ||
      heading_change(*astar_heading_, *prev_heading) <= options_.heading_threshold) {
    committed_side_ = 0;  // the plain path agrees again: no side to keep
    timings_.total = micros(t0, Clock::now());
    return branch_;
  }
  const double astar_change = heading_change(*astar_heading_, *prev_heading);

  // 3. Thin with robot and goal kept; candidates on the lookahead circle.
  skeleton_.resize(free.rows(), free.cols());
  const Cell keep[2] = {start, goal};
  thinning_.thin(free, skeleton_, keep, start == goal ? 1 : 2);
  thinned_ = true;
  const Clock::time_point t3 = Clock::now();
  timings_.thinning = micros(t2, t3);
  if (options_.candidate_radii.empty()) {
    connection_candidates(skeleton_, start, options_.lookahead, candidates_);
  } else {
    candidates_.clear();
    for (const double radius : options_.candidate_radii) {
      connection_candidates(skeleton_, start, radius, ring_);
      for (const Cell& c : ring_)
        if (std::find(candidates_.begin(), candidates_.end(), c) == candidates_.end()) candidates_.push_back(c);
    }
  }
  // The side of the robot -> goal line a cell lies on: +1 left, -1 right, 0 on it.
  const auto side = [&](Cell c) {
    const long cross = static_cast<long>(goal.col - start.col) * (c.row - start.row) -
                       static_cast<long>(goal.row - start.row) * (c.col - start.col);
    return cross > 0 ? 1 : (cross < 0 ? -1 : 0);
  };
  order_.clear();
  for (std::size_t i = 0; i < candidates_.size(); ++i) {
    const double change = heading_change(heading_between(origin, to_point(candidates_[i])), *prev_heading);
    if (change >= astar_change - kBetter) continue;
    const int off_side = options_.commit_side && committed_side_ != 0 && side(candidates_[i]) != committed_side_;
    order_.push_back({{off_side, change}, i});
  }
  std::sort(order_.begin(), order_.end());  // committed side first, then heading change, then index (no allocation)
  const Clock::time_point t4 = Clock::now();
  timings_.candidates = micros(t3, t4);

  // 4. A* through the best reachable candidate (section 8.3-8.4).
  branch_ = Branch::kFallback;
  for (const auto& [key, i] : order_) {
    (void)key;
    const Cell r = candidates_[i];
    if (!free(r.row, r.col)) continue;  // the kept cells' modification can open cells A* cannot use
    if (find(start, r).status != SearchStatus::kFound) continue;
    leg_.assign(astar_.path().begin(), astar_.path().end());
    if (find(r, goal).status != SearchStatus::kFound) continue;
    const std::size_t via = leg_.size() - 1;  // the connection point: a vertex of the pulled path
    leg_.insert(leg_.end(), astar_.path().begin() + 1, astar_.path().end());
    shape(leg_, free, via, trial_vertices_, trial_smoothed_);
    const double h = los_heading(trial_smoothed_.data(), trial_smoothed_.size(), origin, options_.lookahead);
    if (heading_change(h, *prev_heading) >= astar_change - kBetter) continue;  // no better than plain A*
    path_.swap(leg_);
    vertices_.assign(trial_vertices_.begin(), trial_vertices_.end());  // keeps both capacities
    smoothed_.swap(trial_smoothed_);
    heading_ = h;
    connection_ = r;
    branch_ = Branch::kConnection;
    if (options_.commit_side && side(r) != 0) committed_side_ = side(r);
    break;
  }
  const Clock::time_point t5 = Clock::now();
  timings_.connection = micros(t4, t5);
  timings_.total = micros(t0, t5);
  return branch_;
}

}  // namespace atstar
