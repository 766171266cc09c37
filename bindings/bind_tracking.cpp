// Bindings of atstar/tracking.hpp: arrays are viewed (no copy) and checked with
// the GIL held; clustering and the tracker's step run with it released.

#include <array>
#include <cmath>
#include <string>
#include <vector>
#include <atomic>
#include <optional>

#include <pybind11/stl.h>

#include "arrays.hpp"
#include "atstar/tracking.hpp"

namespace atstar_bind {

namespace {

py::tuple clusters_tuple(const atstar::Clusters& c) {
  return py::make_tuple(vector_array(c.start), vector_array(c.stop), pairs_array(c.centre), vector_array(c.width),
                        pairs_array(c.span), flags_array(c.is_static), flags_array(c.foreground), flags_array(c.continues));
}

// (k, 3) rows of (begin, origin_x, origin_y) as ScanSegments; `begin` must be a whole number >= 0.
void read_segments(const py::array& segments, std::vector<atstar::ScanSegment>& out) {
  std::size_t k = 0;
  const double* s = f64_rows(segments, 3, "segments", k);
  out.resize(k);
  for (std::size_t i = 0; i < k; ++i) {
    const double b = s[3 * i];
    if (!(b >= 0 && b < 9.0e15 && b == std::floor(b))) {
      throw py::value_error("segments: row " + std::to_string(i) + " begins at " + std::to_string(b) +
                            ", not a point index");
    }
    out[i].begin = static_cast<std::size_t>(b);
    out[i].origin_x = s[3 * i + 1];
    out[i].origin_y = s[3 * i + 2];
  }
}

class PyTracker {
 public:
  explicit PyTracker(const atstar::TrackerOptions& o) : tracker_(o) {}

  py::object update(const py::array& points, const py::array& segments, double pose_x, double pose_y,
                    double pose_yaw, double dt, std::optional<double> bearing,
                    std::optional<std::array<double, 2>> detection, const py::array& old,
                    const py::array& others) {
    BusyGuard guard(busy_, "this tracker");
    std::size_t n = 0, m = 0, k = 0;
    const double* xy = f64_rows(points, 2, "points", n);
    const double* o = f64_rows(old, 2, "old", m);
    const double* det = f64_rows(others, 2, "detections", k);
    read_segments(segments, segments_);
    const double pose[3] = {pose_x, pose_y, pose_yaw};
    std::optional<atstar::TrackEstimate> e;
    {
      py::gil_scoped_release release;
      e = tracker_.update(xy, n, segments_.data(), segments_.size(), pose, dt, bearing,
                          detection ? detection->data() : nullptr, o, m, det, k);
    }
    if (!e) return py::none();
    return py::make_tuple(e->x, e->y, e->vx, e->vy, e->seen, e->age, e->first, e->last, e->id, e->gap_first,
                          e->gap_last);
  }

  atstar::Tracker& tracker() { return tracker_; }

  // Every track (robot frame): ids, xy (k, 2), velocity (k, 2), covariance (k, 3: xx, xy, yy),
  // confirmed, followed, seen (k,), age (k,), points (k, 2: first, last), still (k,).
  py::tuple people() const {
    const auto& p = tracker_.people();
    const auto k = static_cast<py::ssize_t>(p.size());
    py::array_t<std::int64_t> ids(k), pts({k, py::ssize_t{2}});
    py::array_t<double> xy({k, py::ssize_t{2}}), vel({k, py::ssize_t{2}}), cov({k, py::ssize_t{3}}), age(k);
    py::array_t<bool> confirmed(k), followed(k), seen(k), still(k);
    auto* pi = ids.mutable_data();
    auto* pp = pts.mutable_data();
    auto* px = xy.mutable_data();
    auto* pv = vel.mutable_data();
    auto* pc = cov.mutable_data();
    auto* pa = age.mutable_data();
    auto* fc = confirmed.mutable_data();
    auto* ff = followed.mutable_data();
    auto* fs = seen.mutable_data();
    auto* ft = still.mutable_data();
    for (std::size_t i = 0; i < p.size(); ++i) {
      const auto& e = p[i];
      pi[i] = e.id;
      pp[2 * i] = e.first;
      pp[2 * i + 1] = e.last;
      px[2 * i] = e.x;
      px[2 * i + 1] = e.y;
      pv[2 * i] = e.vx;
      pv[2 * i + 1] = e.vy;
      pc[3 * i] = e.cxx;
      pc[3 * i + 1] = e.cxy;
      pc[3 * i + 2] = e.cyy;
      pa[i] = e.age;
      fc[i] = e.confirmed;
      ff[i] = e.followed;
      fs[i] = e.seen;
      ft[i] = e.still;
    }
    return py::make_tuple(ids, xy, vel, cov, confirmed, followed, seen, age, pts, still);
  }

 private:
  atstar::Tracker tracker_;
  std::vector<atstar::ScanSegment> segments_;
  std::atomic<bool> busy_{false};
};

}  // namespace

void init_tracking(py::module_& m) {
  m.def(
      "cluster_points",
      [](const py::array& points, double gap, double body_radius, const py::array& segments, const py::array& old,
         const py::array& previous) {
        std::size_t n = 0, k = 0, p = 0;
        const double* xy = f64_rows(points, 2, "points", n);
        const double* o = f64_rows(old, 2, "old", k);
        const double* q = f64_rows(previous, 2, "previous", p);
        std::vector<atstar::ScanSegment> segs;
        read_segments(segments, segs);
        atstar::Clusters c;
        {
          py::gil_scoped_release release;
          c = atstar::cluster_segments(xy, n, gap, body_radius, segs.data(), segs.size(), o, k, q, p);
        }
        return clusters_tuple(c);
      },
      py::arg("points"), py::arg("gap"), py::arg("body_radius"), py::arg("segments"), py::arg("old"),
      py::arg("previous"));

  m.def(
      "predict_bodies",
      [](const py::array_t<double, py::array::c_style | py::array::forcecast>& xy,
         const py::array_t<double, py::array::c_style | py::array::forcecast>& velocity,
         const py::array_t<bool, py::array::c_style | py::array::forcecast>& confirmed,
         const py::array_t<bool, py::array::c_style | py::array::forcecast>& seen,
         const py::array_t<bool, py::array::c_style | py::array::forcecast>& still,
         const py::array_t<bool, py::array::c_style | py::array::forcecast>& followed,
         std::optional<std::array<double, 4>> first,
         const py::array_t<double, py::array::c_style | py::array::forcecast>& times) -> py::object {
        std::size_t k = 0, kv = 0, steps = 0;
        const double* p = f64_rows(xy, 2, "xy", k);
        const double* v = f64_rows(velocity, 2, "velocity", kv);
        const double* t = f64_rows(times, 0, "times", steps);
        if (kv != k) {
          throw py::value_error("velocity: expected " + std::to_string(k) + " rows (one per track), got " +
                                std::to_string(kv));
        }
        const std::pair<const char*, const py::array_t<bool, py::array::c_style | py::array::forcecast>*> flags[] = {
            {"confirmed", &confirmed}, {"seen", &seen}, {"still", &still}, {"followed", &followed}};
        for (const auto& [name, a] : flags) {
          if (a->ndim() != 1 || static_cast<std::size_t>(a->shape(0)) != k) {
            throw py::value_error(std::string(name) + ": expected " + std::to_string(k) +
                                  " flags (one per track), got shape " + shape_of(*a));
          }
        }
        if (steps == 0) throw py::value_error("times: expected at least one prediction time, got none");
        auto flag = [](const py::array_t<bool, py::array::c_style | py::array::forcecast>& a) {
          return reinterpret_cast<const std::uint8_t*>(a.data());
        };
        thread_local std::vector<double> out;  // scratch: its buffer is kept from call to call
        const std::size_t rows = atstar::predict_bodies(p, v, flag(confirmed), flag(seen), flag(still), flag(followed), k,
                                                        first ? first->data() : nullptr, t, steps, out);
        if (rows == 0) return py::none();
        py::array_t<double> a({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(steps), py::ssize_t{2}});
        std::memcpy(a.mutable_data(), out.data(), out.size() * sizeof(double));
        return std::move(a);
      },
      py::arg("xy"), py::arg("velocity"), py::arg("confirmed"), py::arg("seen"), py::arg("still"), py::arg("followed"),
      py::arg("first"), py::arg("times"));

  py::class_<PyTracker>(m, "TrackerCore")
      .def(py::init([](double cluster_gap, double person_radius, double person_max_width, double detector_gate,
                       double gate_min, double gate_growth, double gate_max, double accel_noise, double coast_time,
                       double lost_timeout, double people_timeout, double tentative_timeout, double leg_width,
                       double leg_pair_distance, double legs_width, double leg_radius, double mahalanobis_gate,
                       int confirm_hits, double confirm_travel) {
             atstar::TrackerOptions o;
             o.people_timeout = people_timeout;
             o.tentative_timeout = tentative_timeout;
             o.leg_width = leg_width;
             o.leg_pair_distance = leg_pair_distance;
             o.legs_width = legs_width;
             o.leg_radius = leg_radius;
             o.mahalanobis_gate = mahalanobis_gate;
             o.confirm_hits = confirm_hits;
             o.confirm_travel = confirm_travel;
             o.cluster_gap = cluster_gap;
             o.person_radius = person_radius;
             o.person_max_width = person_max_width;
             o.detector_gate = detector_gate;
             o.gate_min = gate_min;
             o.gate_growth = gate_growth;
             o.gate_max = gate_max;
             o.accel_noise = accel_noise;
             o.coast_time = coast_time;
             o.lost_timeout = lost_timeout;
             return new PyTracker(o);
           }),
           py::arg("cluster_gap"), py::arg("person_radius"), py::arg("person_max_width"), py::arg("detector_gate"),
           py::arg("gate_min"), py::arg("gate_growth"), py::arg("gate_max"), py::arg("accel_noise"),
           py::arg("coast_time"), py::arg("lost_timeout"), py::arg("people_timeout") = 2.0,
           py::arg("tentative_timeout") = 0.3, py::arg("leg_width") = 0.25, py::arg("leg_pair_distance") = 0.55,
           py::arg("legs_width") = 0.40, py::arg("leg_radius") = 0.07, py::arg("mahalanobis_gate") = 9.21,
           py::arg("confirm_hits") = 3, py::arg("confirm_travel") = 0.5)
      .def("update", &PyTracker::update, py::arg("points"), py::arg("segments"), py::arg("pose_x"),
           py::arg("pose_y"), py::arg("pose_yaw"), py::arg("dt"), py::arg("bearing"), py::arg("detection"),
           py::arg("old"), py::arg("others"))
      .def("reset", [](PyTracker& self) { self.tracker().reset(); })
      .def("people", &PyTracker::people)
      .def("follow", [](PyTracker& self, std::int64_t id) { return self.tracker().follow(id); }, py::arg("id"))
      .def("unfollow", [](PyTracker& self) { self.tracker().unfollow(); })
      .def_property_readonly("has_track", [](PyTracker& self) { return self.tracker().has_track(); })
      .def_property_readonly("ever_seen", [](PyTracker& self) { return self.tracker().ever_seen(); })
      .def_property_readonly("state",
                             [](PyTracker& self) {
                               py::array_t<double> out(4);
                               std::memcpy(out.mutable_data(), self.tracker().state(), 4 * sizeof(double));
                               return out;
                             })
      .def_property_readonly("covariance", [](PyTracker& self) {
        py::array_t<double> out({4, 4});
        std::memcpy(out.mutable_data(), self.tracker().covariance(), 16 * sizeof(double));
        return out;
      });
}

}  // namespace atstar_bind
