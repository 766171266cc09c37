#pragma once
/// \file planner.hpp
/// The AT* re-planner (ALGORITHM.md sections 6 and 8) and plain A*
/// re-planning, the paper's baseline, behind one interface.
///
/// Each call plans on one rolling window from the robot's cell to the goal
/// cell. Plain A*: the A* path, smoothed, and its LOS heading. AT*: the same,
/// accepted when its heading is within `heading_threshold` of the previous
/// heading (or there is none); otherwise the walkable area is thinned with
/// robot and goal kept, the skeleton's crossings of the lookahead circle are
/// the connection candidates, and the candidate whose heading is closest to
/// the previous one (and closer than the A* path's) that A* can reach, and
/// reach the goal from, gives the new path robot -> candidate -> goal. If its
/// LOS heading is not closer to the previous heading than the A* path's, the
/// next candidate is tried; when none qualifies, the A* path is kept
/// ("fallback").

#include <cstdint>
#include <optional>
#include <vector>

#include "atstar/astar.hpp"
#include "atstar/frames.hpp"
#include "atstar/smoothing.hpp"
#include "atstar/thinning.hpp"
#include "atstar/types.hpp"

namespace atstar {

struct PlannerOptions {
  /// Lookahead distance Delta in cells (ALGORITHM.md section 5).
  double lookahead = 4.0;
  /// Heading threshold l in radians (section 6); AT* only.
  double heading_threshold = 30.0 * kPi / 180.0;
  /// AT* (true) or plain A* re-planning (false).
  bool thinning = true;
  /// A* neighbourhood and corner rule (section 3).
  bool diagonal = true;
  bool corner_cutting = false;
  /// Grid mode: fall back to the raw polyline where a smoothed segment touches an
  /// obstacle (pulled mode always checks, with the clearance).
  bool smoothing_checks_obstacles = true;
  /// How the cell path becomes the curve the heading is taken on (smoothing.hpp):
  /// string pulling (the default) or the paper's grid path.
  PathMode path_mode = PathMode::kPulled;
  /// String pulling's clearance in cells (pulling.hpp), on the inflated window.
  double clearance = 1.0;
  /// Radii (cells) of the circles the connection candidates are taken on;
  /// empty: the paper's one circle, of radius `lookahead`. Candidates of all
  /// radii are ranked together by heading closeness to the previous heading.
  std::vector<double> candidate_radii;
  /// Commitment: once a connection point was taken, prefer candidates on the
  /// same side of the robot -> goal line as it, until the plain A* path's
  /// heading is within the threshold again (no odometry needed: the side is
  /// judged anew against each window's robot -> goal line).
  bool commit_side = false;
};

/// Which way a plan was made.
enum class Branch : int {
  kAStar = 0,       ///< the A* path was accepted
  kConnection = 1,  ///< AT* re-planned through a connection point
  kFallback = 2,    ///< AT* wanted to re-plan but no candidate qualified: the A* path
  kNoPath = 3,      ///< the goal is unreachable
};

/// Stage times of the last plan, microseconds.
struct PlanTimings {
  double astar = 0, smoothing = 0, thinning = 0, candidates = 0, connection = 0, total = 0;
};

/// Throws std::invalid_argument for a lookahead, threshold or clearance that
/// is not finite and > 0 (>= 0 for the threshold and the clearance).
void check_planner_options(const PlannerOptions& options);

class Replanner {
 public:
  explicit Replanner(const PlannerOptions& options = {});

  /// Plan from `start` to `goal` on `free`. `prev_heading` is the heading
  /// accepted in the previous cycle, already in this window's frame.
  /// \throws as AStar::search for bad grids or endpoints;
  ///         std::invalid_argument for a non-finite prev_heading.
  Branch plan(FreeRef free, Cell start, Cell goal, std::optional<double> prev_heading = std::nullopt);
  /// As above, every A* search (the plain path and both legs of a connection path)
  /// with per-cell cost multipliers (same shape as `free`, finite, >= 1; see
  /// AStar::search): a history cost, for instance. Same exceptions, and those of a bad cost grid.
  Branch plan(FreeRef free, CostRef cost, Cell start, Cell goal, std::optional<double> prev_heading = std::nullopt);

  const PlannerOptions& options() const { return options_; }
  Branch branch() const { return branch_; }
  /// The plan's cell path (empty for kNoPath), the control vertices of its
  /// curve (the pulled polyline, or the grid path's inflection points) and the
  /// smoothed curve the heading is taken on.
  const std::vector<Cell>& path() const { return path_; }
  const std::vector<Point>& vertices() const { return vertices_; }
  const std::vector<Point>& smoothed() const { return smoothed_; }
  /// LOS heading of the returned path, and of the plain A* path.
  std::optional<double> heading() const { return heading_; }
  std::optional<double> astar_heading() const { return astar_heading_; }
  /// The A* path (also when a connection path was returned).
  const std::vector<Cell>& astar_path() const { return astar_path_; }
  /// The side (+1 left, -1 right of the robot -> goal line) AT* is committed
  /// to, 0 for none (commit_side only).
  int committed_side() const { return committed_side_; }
  /// Forget the commitment (a new run).
  void reset() { committed_side_ = 0; }
  /// Connection candidates and the chosen one (AT* re-plans only).
  const std::vector<Cell>& candidates() const { return candidates_; }
  std::optional<Cell> connection_point() const { return connection_; }
  /// True when this plan thinned the window; skeleton() is then valid.
  bool thinned() const { return thinned_; }
  const GridU8& skeleton() const { return skeleton_; }
  const PlanTimings& timings() const { return timings_; }

 private:
  Branch run(FreeRef free, const CostRef* cost, Cell start, Cell goal, std::optional<double> prev_heading);
  void shape(const std::vector<Cell>& path, const FreeRef& free, std::size_t via, std::vector<Point>& vertices,
             std::vector<Point>& smoothed);

  PlannerOptions options_;
  AStar astar_;
  Thinning thinning_;
  StringPuller puller_;
  GridU8 skeleton_;
  std::vector<Cell> path_, astar_path_, leg_, candidates_;
  std::vector<Point> vertices_, trial_vertices_, smoothed_, trial_smoothed_;
  std::vector<Cell> ring_;
  std::vector<std::pair<std::pair<int, double>, std::size_t>> order_;
  int committed_side_ = 0;  // +1 left of the robot -> goal line, -1 right, 0 none
  std::optional<double> heading_, astar_heading_;
  std::optional<Cell> connection_;
  Branch branch_ = Branch::kNoPath;
  bool thinned_ = false;
  PlanTimings timings_;
};

}  // namespace atstar
