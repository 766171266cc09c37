#pragma once
/// \file footprint.hpp
/// The robot's footprint (ALGORITHM.md section 11): the shape of its body in
/// the base frame (REP-103: x forward, y left, metres), a disc about the base
/// origin or a polygon. The follower drops the laser returns that lie inside it
/// (the robot's own body, as a real scanner sees a wheelchair's frame or a
/// neighbouring sensor), and the simulator counts contacts of this shape.

#include <cstddef>
#include <vector>

namespace atstar {

/// A footprint as it is given: a disc of `radius` (m) about the base origin, or,
/// with `vertex_count` > 0, the polygon of `vertex_count` (x, y) pairs at
/// `vertices` (m, in order round the boundary, either direction; `radius` is
/// then unused).
struct FootprintView {
  double radius = 0.0;
  const double* vertices = nullptr;
  std::size_t vertex_count = 0;
};

/// Throws std::invalid_argument naming what is wrong: a disc's radius must be
/// finite and > 0; a polygon needs at least 3 finite vertices, a nonzero area,
/// no two of its edges may cross or touch except neighbours at their shared
/// vertex (a simple polygon: inside and outside are then unambiguous), and the
/// base origin must lie strictly inside it (the robot turns about it). The one
/// check of a footprint: the safety layer, the scan reading and the simulator's
/// contacts all take a Footprint, so none sees a shape another would refuse.
void check_footprint(const FootprintView& footprint);

/// A checked footprint, ready for many distance tests: the one footprint type
/// of the library (the safety layer's checks ask only `distance` and `reach`).
class Footprint {
 public:
  /// \throws as check_footprint.
  explicit Footprint(const FootprintView& footprint);
  /// A disc of `radius` m. \throws as check_footprint.
  explicit Footprint(double radius) : Footprint(FootprintView{radius, nullptr, 0}) {}
  /// A polygon of `count` (x, y) vertices at `xy` (copied). \throws as check_footprint.
  Footprint(const double* xy, std::size_t count) : Footprint(FootprintView{0.0, xy, count}) {}

  /// Signed distance (m) from (x, y), base frame, to the footprint's boundary:
  /// negative inside, 0 on it. NaN coordinates give NaN.
  double distance(double x, double y) const;

  /// True when (x, y) lies strictly inside (distance < 0).
  bool contains(double x, double y) const { return distance(x, y) < 0.0; }

  /// The largest distance (m) of the boundary from the base origin: a disc
  /// about the origin of this radius holds the footprint.
  double reach() const { return reach_; }

  bool is_polygon() const { return !edges_.empty(); }
  bool is_disc() const { return edges_.empty(); }
  double radius() const { return radius_; }
  /// The polygon's edges (x0, y0, x1, y1), one after the other; empty for a disc.
  const std::vector<double>& edges() const { return edges_; }

 private:
  double radius_ = 0.0;
  double reach_ = 0.0;
  std::vector<double> edges_;
};

/// The boundary of "within `margin` of the footprint": each edge offset by `margin` to either
/// side, a circle of `margin` about each vertex (a disc: one circle of radius + margin), and the
/// footprint's box grown by the margin. Computed once for a margin, shared by every SweptFootprint.
/// A convex polygon's inner offsets that lie strictly inside it are left out (a point from outside
/// crosses the outer boundary first).
class MarginBoundary {
 public:
  /// `footprint` must outlive this. \throws std::invalid_argument for a margin not finite and >= 0.
  MarginBoundary(const Footprint& footprint, double margin);

  const Footprint& footprint() const { return *footprint_; }
  double margin() const { return margin_; }

 private:
  friend class SweptFootprint;
  const Footprint* footprint_;
  double margin_;
  double circle_radius_;          // the circles' radius: the margin (a disc footprint: its radius + margin)
  std::vector<double> segments_;  // (x0, y0, x1, y1) per boundary segment
  std::vector<double> circles_;   // (x, y) per circle
  double xlo_, xhi_, ylo_, yhi_;  // the footprint's box grown by the margin
};

/// The footprint driven at a constant (v, omega) from the base origin, heading 0 (an exact arc,
/// a line when omega is 0): when a point, fixed where the robot starts, first comes within the
/// boundary's margin of the footprint, in closed form. In the robot's frame every fixed point
/// turns about the instantaneous centre of rotation (0, v / omega) (or slides back along x), and
/// "within margin" is the union of the edges' capsules (an edge swept by a disc of the margin):
/// the first contact is the first crossing of the capsules' boundaries (MarginBoundary), a circle
/// (or line) against segments and circles. No sampling: the cost does not grow with the speed or
/// the horizon.
class SweptFootprint {
 public:
  /// `boundary` must outlive this.
  SweptFootprint(const MarginBoundary& boundary, double v, double omega);

  /// First time (s, in [0, limit]) at which the point (px, py) comes within the margin; +infinity
  /// when it does not within `limit`. The point must start at least the margin away (the caller
  /// decides what a point already within it means).
  double contact_time(double px, double py, double limit) const;

 private:
  double circle_time(double px, double py, double limit) const;
  double line_time(double px, double py, double limit) const;

  const MarginBoundary* b_;
  double v_, omega_;
  bool straight_;
  double cy_ = 0.0;                         // the centre of rotation (0, cy_)
  double ring_lo2_ = 0.0, ring_hi2_ = 0.0;  // a point comes within reach only at these squared radii about it
};

}  // namespace atstar
