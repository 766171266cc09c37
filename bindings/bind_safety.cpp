// Bindings of atstar/safety.hpp: arrays are viewed (no copy) and checked with
// the GIL held; the check and the monitor run with it released (they read only
// those views and this object's own state, which BusyGuard keeps to one thread).

#include <atomic>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "arrays.hpp"
#include "atstar/safety.hpp"

namespace atstar_bind {

namespace {

atstar::Footprint make_footprint(double radius, const std::optional<py::array>& polygon) {
  if (!polygon) return atstar::Footprint(radius);
  std::size_t n = 0;
  const double* xy = f64_rows(*polygon, 2, "polygon", n);
  return atstar::Footprint(xy, n);
}

// The predicted people: (n, K, 2) positions, (n, K) radii, (n,) followed flags, all C-contiguous.
atstar::PeopleView people_view(const py::array& xy, const py::array& radius, const py::array& followed, double step) {
  atstar::PeopleView p;
  const py::dtype fd = xy.dtype(), rd = radius.dtype(), bd = followed.dtype();
  if (!(fd.kind() == 'f' && fd.itemsize() == 8) || xy.ndim() != 3 || xy.shape(2) != 2 ||
      !(xy.flags() & py::array::c_style)) {
    throw py::type_error("people_xy: expected a C-contiguous (n, K, 2) float64 array, got shape " + shape_of(xy));
  }
  if (!(rd.kind() == 'f' && rd.itemsize() == 8) || radius.ndim() != 2 || radius.shape(0) != xy.shape(0) ||
      radius.shape(1) != xy.shape(1) || !(radius.flags() & py::array::c_style)) {
    throw py::type_error("people_radius: expected a C-contiguous (n, K) float64 array matching people_xy " +
                         shape_of(xy) + ", got shape " + shape_of(radius));
  }
  if (!(bd.kind() == 'b' && bd.itemsize() == 1) || followed.ndim() != 1 || followed.shape(0) != xy.shape(0) ||
      !(followed.flags() & py::array::c_style)) {
    throw py::type_error("people_followed: expected a C-contiguous (n,) bool array matching people_xy " +
                         shape_of(xy) + ", got shape " + shape_of(followed));
  }
  p.tracks = static_cast<std::size_t>(xy.shape(0));
  p.steps = static_cast<std::size_t>(xy.shape(1));
  p.xy = static_cast<const double*>(xy.data());
  p.radius = static_cast<const double*>(radius.data());
  p.followed = static_cast<const std::uint8_t*>(followed.data());
  p.step = step;
  atstar::check_people(p);
  return p;
}

class PySafety {
 public:
  PySafety(const atstar::Footprint& fp, const atstar::SafetyOptions& o) : footprint_(fp), options_(o) {
    atstar::check_safety_options(o);
  }

  // The check, then the monitor on its result: (v, omega, passed, feasible, evaluated, action, time_to_collision).
  py::tuple step(double v, double omega, double v0, double omega0, double dt, double v_min, const py::array& points,
                 const py::array& people_xy, const py::array& people_radius, const py::array& people_followed,
                 double people_step) {
    BusyGuard guard(busy_, "this safety layer");
    std::size_t n = 0;
    const double* xy = f64_rows(points, 2, "points", n);
    const atstar::PeopleView people = people_view(people_xy, people_radius, people_followed, people_step);
    atstar::CheckResult c;
    atstar::MonitorResult m;
    {
      py::gil_scoped_release release;
      c = atstar::check_command(footprint_, options_, v, omega, v0, omega0, dt, v_min, {xy, n}, people);
      m = atstar::monitor_command(footprint_, options_, c.v, c.omega, v0, dt, {xy, n}, people);
    }
    return py::make_tuple(m.v, m.omega, c.passed, c.feasible, c.evaluated, static_cast<int>(m.action),
                          m.time_to_collision);
  }

  py::tuple times(double v, double omega, const py::array& points, const py::array& people_xy,
                  const py::array& people_radius, const py::array& people_followed, double people_step) {
    std::size_t n = 0;
    const double* xy = f64_rows(points, 2, "points", n);
    const atstar::PeopleView people = people_view(people_xy, people_radius, people_followed, people_step);
    if (!std::isfinite(v) || !std::isfinite(omega)) throw py::value_error("v, omega: expected finite numbers");
    const atstar::CollisionTimes t = atstar::collision_times(footprint_, options_, v, omega, {xy, n}, people);
    return py::make_tuple(t.stop, t.people);
  }

  py::tuple limit(double v, double omega, double v0, double omega0, double dt, double v_min) const {
    for (double x : {v, omega, v0, omega0, v_min}) {
      if (!std::isfinite(x)) throw py::value_error("limit: expected finite speeds, got " + std::to_string(x));
    }
    if (!(std::isfinite(dt) && dt > 0)) throw py::value_error("dt: expected a time step > 0, got " + std::to_string(dt));
    double vo, wo;
    atstar::limit_command(options_, v, omega, v0, omega0, dt, v_min, vo, wo);
    return py::make_tuple(vo, wo);
  }

  double clearance(double x, double y) const { return footprint_.clearance(x, y); }

 private:
  atstar::Footprint footprint_;
  atstar::SafetyOptions options_;
  std::atomic<bool> busy_{false};
};

}  // namespace

void init_safety(py::module_& m) {
  py::class_<PySafety>(m, "SafetyCore")
      .def(py::init([](double radius, std::optional<py::array> polygon, int mode, double horizon, double margin,
                       double people_margin, double people_time, double reaction, double v_max, double omega_max,
                       double accel_max, double decel_max, double alpha_max, double emergency_decel, int v_samples,
                       int omega_samples, double vo_turn_time, double stop_margin, double slowdown_margin,
                       double slowdown_ratio, double time_before_collision) {
             if (mode < 0 || mode > 2) throw py::value_error("mode: expected 0, 1 or 2, got " + std::to_string(mode));
             atstar::SafetyOptions o;
             o.mode = static_cast<atstar::CheckMode>(mode);
             o.horizon = horizon;
             o.margin = margin;
             o.people_margin = people_margin;
             o.people_time = people_time;
             o.reaction = reaction;
             o.v_max = v_max;
             o.omega_max = omega_max;
             o.accel_max = accel_max;
             o.decel_max = decel_max;
             o.alpha_max = alpha_max;
             o.emergency_decel = emergency_decel;
             o.v_samples = v_samples;
             o.omega_samples = omega_samples;
             o.vo_turn_time = vo_turn_time;
             o.stop_margin = stop_margin;
             o.slowdown_margin = slowdown_margin;
             o.slowdown_ratio = slowdown_ratio;
             o.time_before_collision = time_before_collision;
             return new PySafety(make_footprint(radius, polygon), o);
           }),
           py::arg("radius"), py::arg("polygon"), py::arg("mode"), py::arg("horizon"), py::arg("margin"),
           py::arg("people_margin"), py::arg("people_time"), py::arg("reaction"), py::arg("v_max"),
           py::arg("omega_max"), py::arg("accel_max"), py::arg("decel_max"), py::arg("alpha_max"),
           py::arg("emergency_decel"), py::arg("v_samples"), py::arg("omega_samples"), py::arg("vo_turn_time"),
           py::arg("stop_margin"), py::arg("slowdown_margin"), py::arg("slowdown_ratio"),
           py::arg("time_before_collision"))
      .def("step", &PySafety::step, py::arg("v"), py::arg("omega"), py::arg("v0"), py::arg("omega0"), py::arg("dt"),
           py::arg("v_min"), py::arg("points"), py::arg("people_xy"), py::arg("people_radius"),
           py::arg("people_followed"), py::arg("people_step"))
      .def("times", &PySafety::times, py::arg("v"), py::arg("omega"), py::arg("points"), py::arg("people_xy"),
           py::arg("people_radius"), py::arg("people_followed"), py::arg("people_step"))
      .def("limit", &PySafety::limit, py::arg("v"), py::arg("omega"), py::arg("v0"), py::arg("omega0"), py::arg("dt"),
           py::arg("v_min"))
      .def("clearance", &PySafety::clearance, py::arg("x"), py::arg("y"));
}

}  // namespace atstar_bind
