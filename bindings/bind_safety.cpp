// Bindings of atstar/safety.hpp: arrays are viewed (no copy) and checked with
// the GIL held; the check and the monitor run with it released (they read only
// those views and this object's own state, which BusyGuard keeps to one thread).

#include <atomic>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "arrays.hpp"
#include "atstar/arc.hpp"
#include "atstar/safety.hpp"

namespace atstar_bind {

namespace {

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

  double clearance(double x, double y) const { return footprint_.distance(x, y); }

 private:
  atstar::Footprint footprint_;
  atstar::SafetyOptions options_;
  std::atomic<bool> busy_{false};
};

}  // namespace

void init_safety(py::module_& m) {
  m.def(
      "arc_pose",
      [](double v, double omega, double t) {
        double x, y, th;
        atstar::arc_pose(v, omega, t, x, y, th);
        return py::make_tuple(x, y, th);
      },
      py::arg("v"), py::arg("omega"), py::arg("t"),
      "The pose (x, y, theta) after t s of (v, omega) from the origin, heading 0: the core's arc (arc.hpp).");
  // The options as a struct with the core's defaults (as TrackerCore's and PerceptionCore's keyword
  // arguments fill theirs): atstar.follow.Safety sets the fields FollowerConfig owns, by name.
  py::class_<atstar::SafetyOptions>(m, "SafetyOptions")
      .def(py::init<>())
      .def_property(
          "mode", [](const atstar::SafetyOptions& o) { return static_cast<int>(o.mode); },
          [](atstar::SafetyOptions& o, int mode) {
            if (mode < 0 || mode > 2) throw py::value_error("mode: expected 0, 1 or 2, got " + std::to_string(mode));
            o.mode = static_cast<atstar::CheckMode>(mode);
          })
      .def_readwrite("horizon", &atstar::SafetyOptions::horizon)
      .def_readwrite("margin", &atstar::SafetyOptions::margin)
      .def_readwrite("people_margin", &atstar::SafetyOptions::people_margin)
      .def_readwrite("people_time", &atstar::SafetyOptions::people_time)
      .def_readwrite("reaction", &atstar::SafetyOptions::reaction)
      .def_readwrite("v_max", &atstar::SafetyOptions::v_max)
      .def_readwrite("omega_max", &atstar::SafetyOptions::omega_max)
      .def_readwrite("accel_max", &atstar::SafetyOptions::accel_max)
      .def_readwrite("decel_max", &atstar::SafetyOptions::decel_max)
      .def_readwrite("alpha_max", &atstar::SafetyOptions::alpha_max)
      .def_readwrite("emergency_decel", &atstar::SafetyOptions::emergency_decel)
      .def_readwrite("v_samples", &atstar::SafetyOptions::v_samples)
      .def_readwrite("omega_samples", &atstar::SafetyOptions::omega_samples)
      .def_readwrite("window_time", &atstar::SafetyOptions::window_time)
      .def_readwrite("vo_turn_time", &atstar::SafetyOptions::vo_turn_time)
      .def_readwrite("stop_margin", &atstar::SafetyOptions::stop_margin)
      .def_readwrite("slowdown_margin", &atstar::SafetyOptions::slowdown_margin)
      .def_readwrite("slowdown_ratio", &atstar::SafetyOptions::slowdown_ratio)
      .def_readwrite("time_before_collision", &atstar::SafetyOptions::time_before_collision);

  py::class_<PySafety>(m, "SafetyCore")
      .def(py::init<const atstar::Footprint&, const atstar::SafetyOptions&>(), py::arg("footprint"),
           py::arg("options"))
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
