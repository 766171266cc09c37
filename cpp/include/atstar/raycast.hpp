#pragma once
/// \file raycast.hpp
/// Exact ray casting for the simulator's laser (ALGORITHM.md section 10):
/// rays against line segments and discs, and rays against an occupancy grid
/// map whose cells are squares.
///
/// Rays start at a world point (x, y) in metres and run along world angles
/// (radians, counter-clockwise from +x). A result is the distance (m) along the
/// ray to its first hit, +infinity when there is none within `max_range`.

#include <cstddef>
#include <cstdint>

#include "atstar/types.hpp"

namespace atstar {

/// Distance along each ray to the first segment or circle it meets.
///
/// `segments` holds `segment_count` edges (x0, y0, x1, y1), row-major;
/// `circles` holds `circle_count` discs (x, y, r). A segment is hit where the
/// ray meets it (its end points included; a segment parallel to the ray is
/// never hit, its neighbours in a polygon are). A circle is hit where the ray
/// enters it; from inside a circle, where the ray leaves it. Distances above
/// `max_range` give +infinity, as do NaN geometry and NaN angles.
/// `out` receives `count` distances. The arithmetic is the same, operation for
/// operation, as the numpy reference in atstar.sim.sensors (same results).
void cast_rays(double origin_x, double origin_y, const double* angles, std::size_t count, const double* segments,
               std::size_t segment_count, const double* circles, std::size_t circle_count, double max_range,
               double* out);

/// How much of each body a camera at (origin_x, origin_y) sees: for body k (x, y, r at `bodies`
/// + 3k), rays from the origin through the points `offsets[j] * r` either side of its centre,
/// across the line of sight, each clear when nothing of `segments` and `circles` (as for
/// cast_rays; the bodies themselves may be among the circles) is met before the ray enters that
/// body; `out[k]` is the share of the `offset_count` rays that are clear (0..1). A body whose
/// centre is within its radius of the origin, or farther than `max_range`, gives 0. For the
/// simulator's detector (atstar.sim.detector): a person hidden behind another is not seen.
void visible_fraction(double origin_x, double origin_y, const double* bodies, std::size_t body_count,
                      const double* offsets, std::size_t offset_count, const double* segments,
                      std::size_t segment_count, const double* circles, std::size_t circle_count, double max_range,
                      double* out);

/// Where a grid map lies in the world (as atstar.maps.GridMap and ROS
/// map_server): cells of `resolution` metres; (x, y, yaw) is the world pose of
/// the lower-left corner of the lower-left cell. Row 0 is the map's top row, so
/// cell (row, col) covers map coordinates col <= mx / resolution <= col + 1 and
/// rows - 1 - row <= my / resolution <= rows - row.
struct MapPose {
  double resolution = 1.0;
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

/// Throws std::invalid_argument unless resolution is finite and > 0 and x, y,
/// yaw are finite.
void check_map_pose(const MapPose& pose);

/// Distance along each ray to the first obstacle cell (nonzero in
/// `obstacles`), the cells taken as closed squares: a ray that touches a
/// square's edge or corner hits it there, and a ray that starts in or on an
/// obstacle square gives 0. Nothing lies outside the grid. Distances above
/// `max_range` (which may be +infinity) give +infinity, as do NaN angles.
/// `out` receives `count` distances (m).
/// \throws std::invalid_argument for an empty grid, a bad pose, a non-finite
/// origin or a max_range that is NaN or < 0.
void cast_rays_grid(double origin_x, double origin_y, const double* angles, std::size_t count, FreeRef obstacles,
                    const MapPose& pose, double max_range, double* out);

/// Signed distance (m) from (x, y) to the nearest obstacle surface: the
/// polygons, whose edges are consecutive in `segments` (polygon i owns edges
/// [polygon_ends[i - 1], polygon_ends[i]), each (x0, y0, x1, y1)), negative
/// inside one (even-odd rule), and the circles (x, y, r), negative inside one.
/// +infinity when there is nothing.
double signed_clearance(double x, double y, const double* segments, const std::int32_t* polygon_ends,
                        std::size_t polygon_count, const double* circles, std::size_t circle_count);

/// The least signed distance (m) to the polygons (as signed_clearance) of a
/// point moving along the segment (x0, y0) -> (x1, y1): the exact minimum over
/// the segment, 0 where it crosses an edge, negative (the start's depth) when
/// it starts inside a polygon. +infinity when there is none. Circles are not
/// included (a moving disc's closest approach is the caller's).
double swept_polygon_clearance(double x0, double y0, double x1, double y1, const double* segments,
                               const std::int32_t* polygon_ends, std::size_t polygon_count);

/// The closest approach of the robot to moving bodies over linear pieces (the simulator's swept
/// contact count, atstar.sim.contacts). `robot` holds pieces + 1 points (x, y): piece p runs from
/// point p to point p + 1. `bodies` holds (pieces + 1) x `body_count` points (x, y), instant-major:
/// body j at instant p is at `bodies` + 2 (p body_count + j), moving linearly between instants.
/// `reach` holds one distance (m) per body. For each piece p and body j, `distance`[p body_count + j]
/// receives the least distance (m) between the two over the piece and `onset`[p body_count + j]
/// the first moment (0..1 of the piece) they come within `reach`[j] of each other (0 when already
/// within it at the start, 1 when they do not). The arithmetic is the same, operation for
/// operation, as the numpy reference `_closest` in atstar.sim.contacts (same results).
void closest_approach(const double* robot, std::size_t pieces, const double* bodies, std::size_t body_count,
                      const double* reach, double* distance, double* onset);

/// Distance (m) from (x, y) to the nearest obstacle cell of a grid map (the
/// cells as squares, `pose` as for cast_rays_grid), 0 in or on one, looked for
/// within `reach` m (`reach` when none is nearer).
/// \throws std::invalid_argument for an empty grid, a bad pose or reach.
double grid_clearance(double x, double y, FreeRef obstacles, const MapPose& pose, double reach);

}  // namespace atstar
