// The numpy views over the world's memory: read-only, zero-copy, each keeping its Simulation alive (numpy's
// base object), so a view stays valid however long it is kept. They show the state as it is now: a view
// taken before sim.step() shows the state after it. np.array(view) copies.
//
// Every assumption about the World's memory layout is in this file: the pose as x_m, y_m, theta_rad, three
// consecutive doubles in each Robot, robots sizeof(Robot) apart; the readings in each RobotControl,
// sizeof(RobotControl) apart; pucks as the arrays puck_x, puck_y and puck_holder.
#include <pybind11/numpy.h>

#include <fmt/format.h>

#include "bindings.hpp"

namespace stigmergy::python {

namespace {

template <typename T>
py::array read_only(const py::handle owner, const T* data, std::vector<py::ssize_t> shape,
                    std::vector<py::ssize_t> strides) {
  py::array a(py::dtype::of<T>(), std::move(shape), std::move(strides), data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

py::ssize_t bytes_between(const void* from, const void* to) {
  return static_cast<py::ssize_t>(reinterpret_cast<const char*>(to) - reinterpret_cast<const char*>(from));
}

constexpr auto kRobotStride = static_cast<py::ssize_t>(sizeof(Robot));
constexpr auto kControlStride = static_cast<py::ssize_t>(sizeof(RobotControl));

struct RobotsView {
  py::object owner;  // the Simulation
  Simulation* sim;
  const std::vector<Robot>& robots() const { return sim->world->robots; }
  const Readings& readings() const { return sim->world->controls.front().readings; }
  py::ssize_t size() const { return static_cast<py::ssize_t>(robots().size()); }
};

struct PucksView {
  py::object owner;
  Simulation* sim;
  const World& world() const { return *sim->world; }
  py::ssize_t size() const { return static_cast<py::ssize_t>(world().puck_x.size()); }
};

struct StateView {
  std::string behaviour;
  int goal_sector = 0;
  py::array antibody_level, antibody_concentration;
  int winner = 0;
  unsigned obstacle_epitope = 0, goal_epitope = 0;
};

// Robot i's antibody levels or concentrations as a view into its controller (empty for non-immune ones).
py::array antibody_view(const py::handle owner, const Simulation& sim, int robot, bool levels) {
  const ControllerState st = controller_state(sim, robot);
  const std::span<const double> span = levels ? st.antibody_level : st.antibody_concentration;
  return read_only(owner, span.data(), {static_cast<py::ssize_t>(span.size())},
                   {static_cast<py::ssize_t>(sizeof(double))});
}

py::tuple antibody_views(const RobotsView& v, bool levels) {
  py::tuple t(v.size());
  for (py::ssize_t i = 0; i < v.size(); ++i) t[i] = antibody_view(v.owner, *v.sim, static_cast<int>(i), levels);
  return t;
}

}  // namespace

void bind_views(py::module_& m) {
  py::class_<RobotsView>(m, "Robots", R"doc(
The robots' state as read-only numpy views over the engine's memory (zero-copy; each keeps its Simulation
alive). One row per robot:
  pose (N x 3 float64: x_m, y_m, theta_rad), held_puck (N int32, -1 for none),
  and the readings of each robot's last decision: obstacle (N x 5 bool, the IR bits S1..S5),
  concentration (N x 5 float64, D_i of eq. 1), microswitch (N bool: a puck in the gripper).
antibody_level and antibody_concentration are tuples of one view per robot (the immune network's A_i and
a_i, eq. 2; empty arrays for the other controllers): each robot's network lives in its own controller.
)doc")
      .def("__len__", &RobotsView::size)
      .def_property_readonly("pose",
                             [](const RobotsView& v) {
                               const Robot& r = v.robots().front();
                               if (bytes_between(&r.x_m, &r.y_m) != 8 || bytes_between(&r.x_m, &r.theta_rad) != 16)
                                 throw std::logic_error("Robot's pose is no longer three consecutive doubles: "
                                                        "update python/src/views.cpp");
                               return read_only(v.owner, &r.x_m, {v.size(), 3}, {kRobotStride, 8});
                             },
                             "N x 3 float64: x_m, y_m, theta_rad.")
      .def_property_readonly("held_puck",
                             [](const RobotsView& v) {
                               return read_only(v.owner, &v.robots().front().held_puck, {v.size()}, {kRobotStride});
                             },
                             "N int32: the puck held, -1 for none.")
      .def_property_readonly("obstacle",
                             [](const RobotsView& v) {
                               const bool* o = v.readings().obstacle.data();
                               return read_only(v.owner, o, {v.size(), kSectors},
                                                {kControlStride, static_cast<py::ssize_t>(sizeof(bool))});
                             },
                             "N x 5 bool: the IR bits S1..S5 of each robot's last decision.")
      .def_property_readonly("concentration",
                             [](const RobotsView& v) {
                               const double* c = v.readings().concentration.data();
                               return read_only(v.owner, c, {v.size(), kSectors}, {kControlStride, 8});
                             },
                             "N x 5 float64: D_i (eq. 1) of each robot's last decision.")
      .def_property_readonly("microswitch",
                             [](const RobotsView& v) {
                               return read_only(v.owner, &v.readings().holding, {v.size()}, {kControlStride});
                             },
                             "N bool: the microswitch (a puck in the gripper) at each robot's last decision.")
      .def_property_readonly("antibody_level", [](const RobotsView& v) { return antibody_views(v, true); },
                             "One view per robot of the immune network's levels A_i (eq. 2).")
      .def_property_readonly("antibody_concentration", [](const RobotsView& v) { return antibody_views(v, false); },
                             "One view per robot of the concentrations a_i = sigma(A_i).");

  py::class_<PucksView>(m, "Pucks", R"doc(
The pucks as read-only numpy views over the engine's memory (zero-copy; each keeps its Simulation alive):
position (M x 2 float64: x_m, y_m; the engine keeps x and y as two arrays, and the view's second axis
steps from one to the other), x and y (M float64), holder (M int32: the robot holding it, -1 on the floor).
)doc")
      .def("__len__", &PucksView::size)
      .def_property_readonly("position",
                             [](const PucksView& v) {
                               const World& w = v.world();
                               return read_only(v.owner, w.puck_x.data(), {v.size(), 2},
                                                {8, bytes_between(w.puck_x.data(), w.puck_y.data())});
                             },
                             "M x 2 float64: x_m, y_m.")
      .def_property_readonly("x",
                             [](const PucksView& v) {
                               return read_only(v.owner, v.world().puck_x.data(), {v.size()}, {8});
                             },
                             "M float64: x_m.")
      .def_property_readonly("y",
                             [](const PucksView& v) {
                               return read_only(v.owner, v.world().puck_y.data(), {v.size()}, {8});
                             },
                             "M float64: y_m.")
      .def_property_readonly("holder", [](const PucksView& v) {
            return read_only(v.owner, v.world().puck_holder.data(), {v.size()},
                             {static_cast<py::ssize_t>(sizeof(int))});
          },
          "M int32: the robot holding it, -1 on the floor.");

  py::class_<StateView>(m, "ControllerState", R"doc(
What a robot's controller is doing (Controller::state()): behaviour in the paper's words
("rule5-until-clear", "rule5-extra-turn", "turn-after-backup", "goal-following", "goal-search", "forward",
"immune-network", "idle", or "python" for a Python controller); goal_sector 1..5 (0: none); for the immune
navigator, antibody_level (A_i) and antibody_concentration (a_i) as read-only views into the controller, the
acting antibody `winner` 1..N (0 before any), and the antigens' epitopes as 5-bit ints (S1 the highest bit).
)doc")
      .def_readonly("behaviour", &StateView::behaviour, "The behaviour in charge.")
      .def_readonly("goal_sector", &StateView::goal_sector, "1..5, 0 for none.")
      .def_readonly("antibody_level", &StateView::antibody_level, "A_i: a view.")
      .def_readonly("antibody_concentration", &StateView::antibody_concentration, "a_i: a view.")
      .def_readonly("winner", &StateView::winner, "The acting antibody 1..N, 0 before any.")
      .def_readonly("obstacle_epitope", &StateView::obstacle_epitope, "The IR bits, S1 the highest.")
      .def_readonly("goal_epitope", &StateView::goal_epitope, "The one-hot goal sector.")
      .def("__repr__", [](const StateView& s) {
        return fmt::format("ControllerState(behaviour={:?}, goal_sector={}, winner={})", s.behaviour, s.goal_sector,
                           s.winner);
      });
}

py::object robots_view(py::object owner) {
  Simulation* sim = &owner.cast<Simulation&>();
  return py::cast(RobotsView{std::move(owner), sim});
}

py::object pucks_view(py::object owner) {
  Simulation* sim = &owner.cast<Simulation&>();
  return py::cast(PucksView{std::move(owner), sim});
}

py::object state_view(py::object owner, int robot) {
  const Simulation& sim = owner.cast<const Simulation&>();
  if (robot < 0 || robot >= static_cast<int>(sim.world->robots.size()))
    throw py::index_error(fmt::format("robot {}: the simulation has robots 0..{}", robot, sim.world->robots.size() - 1));
  const ControllerState st = controller_state(sim, robot);
  StateView v;
  v.behaviour = std::string(st.behaviour);
  v.goal_sector = st.goal_sector;
  v.antibody_level = antibody_view(owner, sim, robot, true);
  v.antibody_concentration = antibody_view(owner, sim, robot, false);
  v.winner = st.winner;
  v.obstacle_epitope = st.obstacle_epitope;
  v.goal_epitope = st.goal_epitope;
  return py::cast(std::move(v));
}

}  // namespace stigmergy::python
