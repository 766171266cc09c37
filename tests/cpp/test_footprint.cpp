// Unit tests of the robot's footprint (footprint.hpp) and of the scan's
// self-returns it drops (perception.hpp's scan_points with a footprint).

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "atstar/footprint.hpp"
#include "atstar/perception.hpp"
#include "check.hpp"

using namespace atstar;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

FootprintView polygon(const std::vector<double>& xy) {
  FootprintView f;
  f.vertices = xy.data();
  f.vertex_count = xy.size() / 2;
  return f;
}

}  // namespace

TEST(a_disc_footprint_is_a_radius_about_the_origin) {
  FootprintView v;
  v.radius = 0.25;
  const Footprint f(v);
  CHECK(!f.is_polygon());
  CHECK_NEAR(f.distance(0.0, 0.0), -0.25, 1e-15);
  CHECK_NEAR(f.distance(0.3, 0.4), 0.25, 1e-15);
  CHECK(f.contains(0.1, -0.2));
  CHECK(!f.contains(0.25, 0.0));  // on the boundary: not inside
  CHECK_NEAR(f.reach(), 0.25, 0.0);
}

TEST(a_polygon_footprint_gives_signed_distances) {
  // a 1.0 x 0.6 box from x = -0.2 to 0.8 (a wheelchair-like base ahead of the origin), clockwise
  const std::vector<double> box = {-0.2, -0.3, -0.2, 0.3, 0.8, 0.3, 0.8, -0.3};
  const Footprint f(polygon(box));
  CHECK(f.is_polygon());
  CHECK_NEAR(f.distance(0.0, 0.0), -0.2, 1e-12);   // 0.2 m from the rear edge
  CHECK_NEAR(f.distance(0.7, 0.1), -0.1, 1e-12);   // 0.1 m from the front edge
  CHECK_NEAR(f.distance(1.1, 0.7), 0.5, 1e-12);    // 0.3, 0.4 off the front-left corner
  CHECK_NEAR(f.distance(0.3, -0.5), 0.2, 1e-12);   // beside the right edge
  CHECK_NEAR(f.distance(0.8, 0.0), 0.0, 1e-12);    // on the boundary
  CHECK(!f.contains(0.8, 0.0));
  CHECK(f.contains(0.79, 0.0));
  CHECK_NEAR(f.reach(), std::hypot(0.8, 0.3), 1e-12);
  CHECK(std::isnan(f.distance(NAN, 0.0)));
  // the same box counter-clockwise gives the same distances
  const std::vector<double> ccw = {-0.2, -0.3, 0.8, -0.3, 0.8, 0.3, -0.2, 0.3};
  const Footprint g(polygon(ccw));
  for (double x : {-0.5, 0.0, 0.4, 0.9}) {
    for (double y : {-0.4, 0.0, 0.25}) CHECK_NEAR(f.distance(x, y), g.distance(x, y), 1e-15);
  }
}

TEST(a_concave_footprint_is_inside_only_where_its_body_is) {
  // an L about the base origin: the notch at the top right is outside
  const std::vector<double> l = {-0.5, -0.5, 1.5, -0.5, 1.5, 0.5, 0.5, 0.5, 0.5, 1.5, -0.5, 1.5};
  const Footprint f(polygon(l));
  CHECK(f.contains(0.0, 1.0));
  CHECK(f.contains(1.0, 0.0));
  CHECK(!f.contains(1.0, 1.0));
  CHECK_NEAR(f.distance(1.0, 1.0), 0.5, 1e-12);
}

TEST(bad_footprints_are_refused_with_what_is_wrong) {
  FootprintView v;
  v.radius = 0.0;
  CHECK_THROWS(Footprint{v}, std::invalid_argument, "footprint radius");
  v.radius = NAN;
  CHECK_THROWS(Footprint{v}, std::invalid_argument, "footprint radius");
  const std::vector<double> two = {0, 0, 1, 0};
  CHECK_THROWS(Footprint{polygon(two)}, std::invalid_argument, "at least 3 vertices");
  const std::vector<double> flat = {0, 0, 1, 0, 2, 0};
  CHECK_THROWS(Footprint{polygon(flat)}, std::invalid_argument, "area is zero");
  const std::vector<double> bowtie = {0, 0, 2, 2, 2, 0, 0, 1};
  CHECK_THROWS(Footprint{polygon(bowtie)}, std::invalid_argument, "must be simple");
  const std::vector<double> nan = {0, 0, 1, NAN, 1, 1};
  CHECK_THROWS(Footprint{polygon(nan)}, std::invalid_argument, "vertex 1 is not finite");
  const std::vector<double> beside = {0.1, -1, 1, -1, 1, 1, 0.1, 1};  // the base origin outside
  CHECK_THROWS(Footprint{polygon(beside)}, std::invalid_argument, "base origin (0, 0) must lie inside");
  const std::vector<double> corner = {0, 0, 1, 0, 0, 1};  // on a vertex: not strictly inside
  CHECK_THROWS(Footprint{polygon(corner)}, std::invalid_argument, "base origin (0, 0) must lie inside");
}

TEST(scan_points_drop_the_robots_own_returns_and_count_every_reading) {
  // a laser at the front-right corner of the box, looking ahead; beams every 45 degrees from -180
  const std::vector<double> box = {-0.2, -0.3, -0.2, 0.3, 0.8, 0.3, 0.8, -0.3};
  const Footprint f(polygon(box));
  const std::vector<double> ranges = {0.16, kInf, 0.0, NAN, 2.0, -kInf, 0.01, 9.0};
  ScanView s;
  s.ranges = ranges.data();
  s.count = ranges.size();
  s.angle_min = -kPi;
  s.angle_increment = kPi / 4;
  s.range_min = 0.03;
  s.range_max = 8.0;
  const double pose[3] = {0.75, -0.25, 0.0};
  std::vector<double> xy;
  std::vector<std::int64_t> beams;
  const ScanTally t = scan_points(s, pose, &f, xy, beams);
  // beam 0 looks back into the box (the robot), beam 5 (too close, at 0.03 m, pointing 45 deg left) is
  // inside too; beam 4 (2 m straight ahead) is a point
  CHECK(beams == (std::vector<std::int64_t>{4}));
  CHECK_EQ(t.points, std::size_t{1});
  CHECK_EQ(t.footprint, std::size_t{2});
  CHECK_EQ(t.too_close, std::size_t{1});
  CHECK_EQ(t.no_return, std::size_t{1});
  CHECK_EQ(t.invalid, std::size_t{4});  // 0.0, NaN, 0.01 below range_min, 9.0 beyond range_max
  CHECK(!t.blind());
  // without the footprint the robot's own returns are points
  xy.clear();
  beams.clear();
  const ScanTally u = scan_points(s, pose, nullptr, xy, beams);
  CHECK(beams == (std::vector<std::int64_t>{0, 4, 5}));
  CHECK_EQ(u.footprint, std::size_t{0});
}

TEST(a_scan_is_blind_when_no_reading_tells_of_the_world) {
  ScanView s;
  s.angle_min = 0.0;
  s.angle_increment = 0.1;
  s.range_min = 0.05;
  s.range_max = 8.0;
  const double pose[3] = {0.0, 0.0, 0.0};
  std::vector<double> xy;
  std::vector<std::int64_t> beams;
  auto tally = [&](const std::vector<double>& r, const Footprint* f) {
    s.ranges = r.data();
    s.count = r.size();
    return scan_points(s, pose, f, xy, beams);
  };
  CHECK(tally({NAN, NAN, NAN}, nullptr).blind());
  CHECK(tally({NAN, 0.0, 0.01, 20.0}, nullptr).blind());  // error codes and out-of-range values only
  CHECK(!tally({kInf, kInf, kInf}, nullptr).blind());     // nothing within range: valid (REP-117)
  CHECK(!tally({NAN, -kInf}, nullptr).blind());           // something too close to measure
  CHECK(!tally({NAN, 3.0}, nullptr).blind());
  FootprintView v;
  v.radius = 0.3;
  const Footprint f(v);
  CHECK(tally({-kInf, 0.1, NAN}, &f).blind());  // only the robot itself
  CHECK(tally({}, nullptr).blind());
}

ATSTAR_TEST_MAIN
