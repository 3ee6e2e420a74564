// Controllers written in Python, behind the engine's Controller interface: at each decision the adapter takes
// the GIL, hands the robot's readings and its own seeded generator to the Python object, and turns the answer
// back into a Command. The commands are the C++ controllers' own builders (track_from, turn_on_spot) and the
// generator is the robot's Rng, so a Python controller doing the same arithmetic gets the same bits.
#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>

#include "bindings.hpp"
#include "stigmergy/controller.hpp"

namespace stigmergy::python {

namespace {

// A generator for Python: its own (stigmergy.Rng(seed)), or a robot's, lent for the length of one decide()
// call and refused after it, so that a kept reference can never reach a world that has moved on or gone.
struct PyRng {
  Rng owned;
  Rng* lent = nullptr;
  bool borrowed = false;
  Rng& get() {
    if (!borrowed) return owned;
    if (!lent)
      throw std::runtime_error(
          "this generator is a robot's, lent to decide() only for the length of the call; draw from it there");
    return *lent;
  }
};

// What decide() receives: the robot's readings at this decision and the command it is following now.
struct DecisionReadings {
  Readings in;
  Command command;
  int robot = 0;
};

// A batched decision: one row per robot that decides now (robots backing up after a drop do not).
struct ReadingsBatch {
  double time_s = 0.0;
  py::array_t<int> robot;
  py::array_t<double> pose;
  py::array_t<bool> obstacle;
  py::array_t<double> concentration;
  py::array_t<bool> holding;
  py::array_t<bool> backup_ended;
  py::list commands;
};

// An answer that is not a command.
struct BadAnswer {
  std::string message;
};

py::handle controller_error_type;  // stigmergy.ControllerError, made at import

std::string describe(const py::handle& o) {
  std::string r = py::repr(o).cast<std::string>();
  if (r.size() > 80) r = r.substr(0, 77) + "...";
  return fmt::format("{} ({})", r, py::str(py::type::of(o).attr("__name__")).cast<std::string>());
}

}  // namespace

struct PythonHost {
  World* world = nullptr;
  py::object batch;                // the batched controller, or none
  std::vector<py::object> robots;  // one object per robot, or empty when batched
  std::vector<py::object> rngs;    // each robot's lent generator, as Python sees it
  std::vector<PyRng*> rng_of;
  std::optional<PendingError> error;
  // The batched call's answers for the robots that decide at batch_step, in robot order.
  std::int64_t batch_step = -1;
  std::vector<int> batch_robots;
  std::vector<std::optional<Command>> batch_answers;
  std::size_t batch_next = 0;

  void make_rngs(int count) {
    for (int i = 0; i < count; ++i) {
      auto* r = new PyRng;
      r->borrowed = true;
      rngs.push_back(py::cast(r, py::return_value_policy::take_ownership));
      rng_of.push_back(r);
    }
  }
};

namespace {

bool uses_concentration(const py::handle& o) {
  return !py::hasattr(o, "uses_concentration") || py::bool_(o.attr("uses_concentration"));
}

std::optional<Command> answer(const py::handle& a) {
  if (a.is_none()) return std::nullopt;  // keep the command
  if (!py::isinstance<Command>(a))
    throw BadAnswer{fmt::format("returned {}, not a stigmergy.Command or None", describe(a))};
  return a.cast<Command>();
}

class PythonController final : public Controller {
 public:
  PythonController(std::shared_ptr<PythonHost> host, int robot, bool concentration)
      : host_(std::move(host)), robot_(robot), concentration_(concentration) {}

  bool uses_concentration() const override { return concentration_; }

  void decide(const Readings& in, Rng& rng, Command& command) override {
    PythonHost& h = *host_;
    if (h.error) return;  // a controller failed earlier in this step: the step ends as it is, then raises
    py::gil_scoped_acquire gil;
    try {
      const std::optional<Command> c = h.batch ? batched(h, command) : one(h, in, rng, command);
      if (c) command = *c;
    } catch (py::error_already_set& e) {
      const std::string type = py::str(e.type().attr("__name__")).cast<std::string>();
      const std::string text = py::str(e.value()).cast<std::string>();
      h.error = PendingError{robot_, in.time_s,
                             fmt::format("raised {}{}{}", type, text.empty() ? "" : ": ", text), e,
                             !e.matches(PyExc_Exception)};
    } catch (const BadAnswer& b) {
      h.error = PendingError{robot_, in.time_s, b.message, std::nullopt, false};
    } catch (const std::exception& x) {
      h.error = PendingError{robot_, in.time_s, x.what(), std::nullopt, false};
    }
  }

  ControllerState state() const override {
    ControllerState st;
    st.behaviour = "python";
    return st;
  }

  // The host is shared: copy_python_host points a copied world's adapters at a new one.
  std::unique_ptr<Controller> clone() const override { return std::make_unique<PythonController>(*this); }
  // The Python objects are pickled by the Simulation; the adapter has no state of its own.
  void save(ArchiveWriter&) const override {}
  void restore(ArchiveReader&) override {}

  void rebind(std::shared_ptr<PythonHost> host) { host_ = std::move(host); }

 private:
  std::optional<Command> one(PythonHost& h, const Readings& in, Rng& rng, const Command& command) {
    PyRng& lent = *h.rng_of[robot_];
    lent.lent = &rng;
    struct Return {
      PyRng& r;
      ~Return() { r.lent = nullptr; }
    } give_back{lent};
    const py::object a = h.robots[robot_].attr("decide")(DecisionReadings{in, command, robot_}, h.rngs[robot_]);
    return answer(a);
  }

  // The first robot to decide at a step asks for every deciding robot at once; the others take their answer.
  // Which robots decide is step()'s rule (not while backing up), read from the world as step() left it after
  // sensing; the order is checked, so that a change in step() cannot hand a robot another's command.
  std::optional<Command> batched(PythonHost& h, const Command& /*command*/) {
    World& w = *h.world;
    if (h.batch_step != w.step) {
      h.batch_step = w.step;
      h.batch_robots.clear();
      h.batch_answers.clear();
      h.batch_next = 0;
      const int m = static_cast<int>(w.robots.size());
      for (int j = 0; j < m; ++j)
        if (w.robots[j].backup_steps_left == 0) h.batch_robots.push_back(j);
      const auto k = static_cast<py::ssize_t>(h.batch_robots.size());
      ReadingsBatch b;
      b.time_s = w.controls[robot_].readings.time_s;
      b.robot = py::array_t<int>(k);
      b.pose = py::array_t<double>({k, py::ssize_t{3}});
      b.obstacle = py::array_t<bool>({k, py::ssize_t{kSectors}});
      b.concentration = py::array_t<double>({k, py::ssize_t{kSectors}});
      b.holding = py::array_t<bool>(k);
      b.backup_ended = py::array_t<bool>(k);
      auto robot = b.robot.mutable_unchecked<1>();
      auto pose = b.pose.mutable_unchecked<2>();
      auto obstacle = b.obstacle.mutable_unchecked<2>();
      auto concentration = b.concentration.mutable_unchecked<2>();
      auto holding = b.holding.mutable_unchecked<1>();
      auto backup_ended = b.backup_ended.mutable_unchecked<1>();
      py::list rngs;
      for (py::ssize_t r = 0; r < k; ++r) {
        const Robot& x = w.robots[h.batch_robots[r]];
        const Readings& in = w.controls[h.batch_robots[r]].readings;
        robot(r) = h.batch_robots[r];
        pose(r, 0) = in.pose.x_m;
        pose(r, 1) = in.pose.y_m;
        pose(r, 2) = in.pose.theta_rad;
        for (int s = 0; s < kSectors; ++s) {
          obstacle(r, s) = in.obstacle[s];
          concentration(r, s) = in.concentration[s];
        }
        holding(r) = in.holding;
        backup_ended(r) = in.backup_ended;
        b.commands.append(py::cast(x.command));
        rngs.append(h.rngs[h.batch_robots[r]]);
        h.rng_of[h.batch_robots[r]]->lent = &w.controls[h.batch_robots[r]].rng;
      }
      struct Return {
        PythonHost& h;
        ~Return() {
          for (PyRng* r : h.rng_of) r->lent = nullptr;
        }
      } give_back{h};
      const py::object answers = h.batch.attr("decide_batch")(std::move(b), rngs);
      if (!py::isinstance<py::sequence>(answers) || py::isinstance<py::str>(answers))
        throw BadAnswer{fmt::format("decide_batch returned {}, not a sequence of {} stigmergy.Command or None",
                                    describe(answers), k)};
      const py::sequence seq = py::reinterpret_borrow<py::sequence>(answers);
      if (static_cast<py::ssize_t>(seq.size()) != k)
        throw BadAnswer{fmt::format("decide_batch returned {} answers for {} deciding robots", seq.size(), k)};
      for (py::ssize_t r = 0; r < k; ++r) {
        try {
          h.batch_answers.push_back(answer(seq[r]));
        } catch (const BadAnswer& bad) {
          throw BadAnswer{fmt::format("decide_batch's answer {} (robot {}) {}", r, h.batch_robots[r], bad.message)};
        }
      }
    }
    if (h.batch_next >= h.batch_robots.size() || h.batch_robots[h.batch_next] != robot_)
      throw std::logic_error(fmt::format("a batched controller was asked for robot {} out of the order step() decides in",
                                         robot_));
    return h.batch_answers[h.batch_next++];
  }

  std::shared_ptr<PythonHost> host_;
  int robot_;
  bool concentration_;
};

// Builds the host for `objects` (("batch", obj) or ("robots", [obj, ...])) and one adapter factory.
std::shared_ptr<PythonHost> host_for(const py::object& kind_and_objects, int robots) {
  auto host = std::make_shared<PythonHost>();
  const py::tuple t = kind_and_objects.cast<py::tuple>();
  const std::string kind = t[0].cast<std::string>();
  if (kind == "batch") {
    host->batch = t[1];
  } else {
    for (const py::handle o : t[1].cast<py::list>()) host->robots.push_back(py::reinterpret_borrow<py::object>(o));
    if (static_cast<int>(host->robots.size()) != robots)
      throw std::runtime_error("a pickled simulation's Python controllers do not match its robots");
  }
  host->make_rngs(robots);
  return host;
}

std::unique_ptr<Controller> adapter_for(const std::shared_ptr<PythonHost>& host, int robot) {
  const py::handle o = host->batch ? host->batch : host->robots[robot];
  return std::make_unique<PythonController>(host, robot, uses_concentration(o));
}

void install(Simulation& sim, std::shared_ptr<PythonHost> host) {
  host->world = sim.world.get();
  const int m = static_cast<int>(sim.world->robots.size());
  for (int i = 0; i < m; ++i) sim.world->controls[i].controller = adapter_for(host, i);
  sim.host = std::move(host);
  sim.controller_name = "python";
}

}  // namespace

void attach_python_controller(Simulation& sim, py::object controller) {
  const int m = static_cast<int>(sim.world->robots.size());
  const bool is_class = PyType_Check(controller.ptr()) != 0;
  py::tuple objects;
  if (!is_class && py::hasattr(controller, "decide_batch")) {
    objects = py::make_tuple("batch", controller);
  } else if (is_class && py::hasattr(controller, "decide_batch") && !py::hasattr(controller, "decide")) {
    objects = py::make_tuple("batch", controller(sim.scenario));  // a batched controller's class: one instance
  } else if (PyCallable_Check(controller.ptr()) != 0) {
    py::list made;
    for (int i = 0; i < m; ++i) {
      py::object o = controller(sim.scenario);
      if (!py::hasattr(o, "decide"))
        throw py::type_error(fmt::format("the controller factory {} made {} for robot {}, which has no "
                                         "decide(readings, rng)",
                                         describe(controller), describe(o), i));
      made.append(o);
    }
    objects = py::make_tuple("robots", made);
  } else {
    throw py::type_error(fmt::format(
        "controller = {}: must be a C++ controller's name ({}), an object with decide_batch(batch, rngs), or a "
        "factory called once per robot with the scenario (such as a class) whose objects have decide(readings, rng)",
        describe(controller), fmt::join(controller_names(), ", ")));
  }
  install(sim, host_for(objects, m));
}

void copy_python_host(const Simulation& from, Simulation& to) {
  const py::object objects = py::module_::import("copy").attr("deepcopy")(python_controller_objects(from));
  auto host = host_for(objects, static_cast<int>(to.world->robots.size()));
  host->world = to.world.get();
  for (RobotControl& c : to.world->controls) static_cast<PythonController&>(*c.controller).rebind(host);
  to.host = std::move(host);
  to.controller_name = from.controller_name;
}

py::object python_controller_objects(const Simulation& sim) {
  const PythonHost& h = *sim.host;
  if (h.batch) return py::make_tuple("batch", h.batch);
  py::list l;
  for (const py::object& o : h.robots) l.append(o);
  return py::make_tuple("robots", l);
}

RobotControllerFactory python_controller_factory(Simulation& sim, const py::object& objects) {
  auto host = host_for(objects, sim.scenario.robots.count);
  sim.host = host;
  sim.controller_name = "python";
  return [host](int robot) { return adapter_for(host, robot); };
}

void attach_restored_host(Simulation& sim) { sim.host->world = sim.world.get(); }

bool has_pending_error(const Simulation& sim) { return sim.host && sim.host->error.has_value(); }

void raise_pending_error(Simulation& sim) {
  if (!has_pending_error(sim)) return;
  PendingError e = std::move(*sim.host->error);
  sim.host->error.reset();
  if (e.passthrough && e.cause) {
    e.cause->restore();
    throw py::error_already_set();
  }
  const py::handle type = controller_error_type;
  const std::string message =
      fmt::format("the Python controller of robot {} at t = {:.2f} s {}", e.robot, e.time_s, e.message);
  if (e.cause) py::raise_from(*e.cause, type.ptr(), message.c_str());
  else PyErr_SetString(type.ptr(), message.c_str());
  // The robot and the time as attributes too.
  PyObject *t = nullptr, *v = nullptr, *tb = nullptr;
  PyErr_Fetch(&t, &v, &tb);
  PyErr_NormalizeException(&t, &v, &tb);
  if (v) {
    PyObject_SetAttrString(v, "robot", py::int_(e.robot).ptr());
    PyObject_SetAttrString(v, "time_s", py::float_(e.time_s).ptr());
  }
  PyErr_Restore(t, v, tb);
  throw py::error_already_set();
}

ControllerState controller_state(const Simulation& sim, int robot) {
  return sim.world->controls[robot].controller->state();
}

void bind_controllers(py::module_& m) {
  py::object controller_error = py::reinterpret_steal<py::object>(PyErr_NewExceptionWithDoc(
      "stigmergy.ControllerError",
      "A Python controller raised, or answered with something that is not a command. The message names the "
      "robot and the simulated time (also the attributes robot and time_s); the controller's own exception is "
      "its __cause__. The step in which it happened is complete: the failing robot kept its command.",
      PyExc_RuntimeError, nullptr));
  m.attr("ControllerError") = controller_error;
  controller_error_type = controller_error.release();  // kept for the module's life

  py::class_<Pose>(m, "Pose", "A pose: x_m, y_m (metres, from the arena's lower left corner) and theta_rad.")
      .def(py::init([](double x, double y, double theta) { return Pose{x, y, theta}; }), py::arg("x_m"),
           py::arg("y_m"), py::arg("theta_rad"))
      .def_readonly("x_m", &Pose::x_m, "metres")
      .def_readonly("y_m", &Pose::y_m, "metres")
      .def_readonly("theta_rad", &Pose::theta_rad, "heading, counter-clockwise from +x")
      .def("__iter__", [](const Pose& p) { return py::iter(py::make_tuple(p.x_m, p.y_m, p.theta_rad)); })
      .def("__repr__", [](const Pose& p) { return fmt::format("Pose({}, {}, {})", p.x_m, p.y_m, p.theta_rad); });

  py::enum_<Motion>(m, "Motion", "What a command makes the robot do.")
      .value("TRACK", Motion::kTrack, "follow a straight reference line at the nominal speed (Kanayama tracking)")
      .value("TURN", Motion::kTurn, "turn on the spot")
      .value("REVERSE", Motion::kReverse, "Rule 2's back-up (set by the gripper, never by a controller)")
      .value("STOP", Motion::kStop, "stand still");

  py::class_<Command>(m, "Command", R"doc(
The reference a robot's low-level controller follows until the next decision: the C++ controllers'
vocabulary. Made by track_from(), turn_on_spot() and stop(), or taken from readings.command (the command
being followed, with the turn left updated by the motion stage); with_drop_allowed() gives a copy with the
microswitch's permission set. Immutable.
)doc")
      .def_readonly("motion", &Command::motion, "TRACK, TURN, REVERSE or STOP")
      .def_readonly("x0_m", &Command::x0_m, "TRACK: where the reference line starts")
      .def_readonly("y0_m", &Command::y0_m, "TRACK: where the reference line starts")
      .def_readonly("t0_s", &Command::t0_s, "TRACK: when the reference cart left (x0, y0)")
      .def_readonly("heading_rad", &Command::heading_rad, "TRACK: the line's heading")
      .def_readonly("turn_rate_radps", &Command::turn_rate_radps, "TURN: signed, counter-clockwise positive")
      .def_readonly("turn_left_rad", &Command::turn_left_rad, "TURN: the angle still to turn (inf: until changed)")
      .def_readonly("drop_allowed", &Command::drop_allowed,
                    "Rule 5 outranks Rule 2: the microswitch may drop the held puck only when this is True")
      .def(
          "with_drop_allowed",
          [](const Command& c, bool allowed) {
            Command d = c;
            d.drop_allowed = allowed;
            return d;
          },
          py::arg("allowed"), "A copy with drop_allowed set.")
      .def("__eq__",
           [](const Command& a, const Command& b) {
             return a.motion == b.motion && a.x0_m == b.x0_m && a.y0_m == b.y0_m && a.t0_s == b.t0_s &&
                    a.heading_rad == b.heading_rad && a.cos_heading == b.cos_heading &&
                    a.sin_heading == b.sin_heading && a.turn_rate_radps == b.turn_rate_radps &&
                    a.turn_left_rad == b.turn_left_rad && a.drop_allowed == b.drop_allowed;
           })
      .def("__repr__", [](const Command& c) {
        switch (c.motion) {
          case Motion::kTrack:
            return fmt::format("Command(TRACK, from=({}, {}), t0_s={}, heading_rad={}, drop_allowed={})", c.x0_m,
                               c.y0_m, c.t0_s, c.heading_rad, c.drop_allowed);
          case Motion::kTurn:
            return fmt::format("Command(TURN, rate_radps={}, left_rad={}, drop_allowed={})", c.turn_rate_radps,
                               c.turn_left_rad, c.drop_allowed);
          case Motion::kReverse: return fmt::format("Command(REVERSE, drop_allowed={})", c.drop_allowed);
          case Motion::kStop: break;
        }
        return fmt::format("Command(STOP, drop_allowed={})", c.drop_allowed);
      });

  m.def(
      "track_from",
      [](const Pose& pose, double heading_rad, double time_s) {
        if (!std::isfinite(pose.x_m) || !std::isfinite(pose.y_m) || !std::isfinite(heading_rad) ||
            !std::isfinite(time_s))
          throw py::value_error(fmt::format("track_from: pose ({}, {}), heading_rad = {}, time_s = {}: must be finite",
                                            pose.x_m, pose.y_m, heading_rad, time_s));
        return track_from(pose, heading_rad, time_s);
      },
      py::arg("pose"), py::arg("heading_rad"), py::arg("time_s"),
      "Follow a straight line from `pose` along `heading_rad`, its reference cart leaving at `time_s` (the C++ "
      "track_from: pass readings.pose and readings.time_s to go from where the robot stands now).");
  m.def(
      "turn_on_spot",
      [](double rate_radps, double angle_rad) {
        if (!std::isfinite(rate_radps) || std::isnan(angle_rad))
          throw py::value_error(fmt::format(
              "turn_on_spot: rate_radps = {}, angle_rad = {}: the rate must be finite and the angle a number",
              rate_radps, angle_rad));
        return turn_on_spot(rate_radps, angle_rad);
      },
      py::arg("rate_radps"), py::arg("angle_rad") = 0.0,
      "Turn on the spot at `rate_radps` (counter-clockwise positive) by `angle_rad`; 0, negative or inf: until "
      "the next command (the C++ turn_on_spot).");
  m.def(
      "stop", [] { return Command{}; }, "Stand still.");

  py::class_<PyRng>(m, "Rng", R"doc(
The engine's random generator: std::mt19937_64 with stigmergy's own conversions, so that Python draws the
same numbers as C++. decide() receives its robot's own generator (lent for the call only); Rng(seed) makes
a free-standing one.
)doc")
      .def(py::init([](std::uint64_t seed) {
             auto r = std::make_unique<PyRng>();
             r->owned = Rng(seed);
             return r;
           }),
           py::arg("seed") = 0)
      .def(
          "uniform", [](PyRng& r) { return r.get().uniform(); }, "A double in [0, 1), from the top 53 bits of a draw.")
      .def(
          "uniform", [](PyRng& r, double lo, double hi) { return r.get().uniform(lo, hi); }, py::arg("lo"),
          py::arg("hi"), "lo + (hi - lo) * uniform(), in that order of operations (C++'s uniform(lo, hi)).")
      .def(
          "coin", [](PyRng& r) { return r.get().coin(); }, "True or False, from the top bit of a draw.")
      .def(
          "below", [](PyRng& r, std::uint64_t n) { return r.get().below(n); }, py::arg("n"),
          "An integer in [0, n), by rejection (no modulo bias).");

  py::class_<DecisionReadings>(m, "Readings", R"doc(
What a robot's own sensors report at a decision (paper section 2), and the command it is following.
obstacle: the five IR bits O_1..O_5 (S1 far left ... S5 far right); concentration: D_i = N_i / n (eq. 1, zero
for a controller whose uses_concentration is False); holding: the microswitch (a puck in the gripper);
backup_ended: the first decision after Rule 2's back-up.
)doc")
      .def_property_readonly("robot", [](const DecisionReadings& r) { return r.robot; }, "The robot's index.")
      .def_property_readonly("time_s", [](const DecisionReadings& r) { return r.in.time_s; }, "Simulated seconds.")
      .def_property_readonly("pose", [](const DecisionReadings& r) { return r.in.pose; }, "The robot's own odometry.")
      .def_property_readonly("obstacle",
                             [](const DecisionReadings& r) {
                               const auto& o = r.in.obstacle;
                               return py::make_tuple(o[0], o[1], o[2], o[3], o[4]);
                             },
                             "The IR bits O_1..O_5 (S1 far left ... S5 far right).")
      .def_property_readonly("concentration",
                             [](const DecisionReadings& r) {
                               const auto& c = r.in.concentration;
                               return py::make_tuple(c[0], c[1], c[2], c[3], c[4]);
                             },
                             "D_i = N_i / n (eq. 1); zeros unless the controller uses_concentration.")
      .def_property_readonly("holding", [](const DecisionReadings& r) { return r.in.holding; },
                             "The microswitch: a puck in the gripper.")
      .def_property_readonly("backup_ended", [](const DecisionReadings& r) { return r.in.backup_ended; },
                             "The first decision after Rule 2's back-up.")
      .def_property_readonly("command", [](const DecisionReadings& r) { return r.command; },
                             "The command being followed now; return it (or None) to keep it.")
      .def("__repr__", [](const DecisionReadings& r) {
        return fmt::format("Readings(robot={}, time_s={}, pose=({}, {}, {}), obstacle={}, holding={})", r.robot,
                           r.in.time_s, r.in.pose.x_m, r.in.pose.y_m, r.in.pose.theta_rad,
                           fmt::join(r.in.obstacle, ""), r.in.holding);
      });

  py::class_<ReadingsBatch>(m, "ReadingsBatch", R"doc(
The readings of every robot that decides now, for decide_batch(batch, rngs): numpy arrays with one row per
deciding robot (robots backing up after a drop do not decide). robot: their indices; pose (k x 3);
obstacle (k x 5, bool); concentration (k x 5); holding, backup_ended (k); commands: the commands they follow.
)doc")
      .def_readonly("time_s", &ReadingsBatch::time_s, "Simulated seconds.")
      .def_readonly("robot", &ReadingsBatch::robot, "k int32: the deciding robots, ascending.")
      .def_readonly("pose", &ReadingsBatch::pose, "k x 3: x_m, y_m, theta_rad.")
      .def_readonly("obstacle", &ReadingsBatch::obstacle, "k x 5 bool: the IR bits.")
      .def_readonly("concentration", &ReadingsBatch::concentration, "k x 5: D_i (eq. 1).")
      .def_readonly("holding", &ReadingsBatch::holding, "k bool: the microswitch.")
      .def_readonly("backup_ended", &ReadingsBatch::backup_ended, "k bool.")
      .def_readonly("commands", &ReadingsBatch::commands, "The k commands being followed.")
      .def("__len__", [](const ReadingsBatch& b) { return b.robot.size(); });
}

}  // namespace stigmergy::python
