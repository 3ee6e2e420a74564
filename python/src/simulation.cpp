// stigmergy.Simulation and stigmergy.run_many: the engine's make_world, step, run_world, run_many, clusters,
// snapshots and saved state, each called with the GIL released.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>

#include <fmt/format.h>

#include "bindings.hpp"
#include "stigmergy/clusters.hpp"
#include "stigmergy/controller.hpp"
#include "stigmergy/invariants.hpp"
#include "stigmergy/render.hpp"
#include "stigmergy/run_record.hpp"
#include "stigmergy/step.hpp"

namespace stigmergy::python {

BusyGuard::BusyGuard(Simulation& sim) : sim_(sim) {
  if (sim_.busy.exchange(true))
    throw std::runtime_error("this Simulation is being stepped by another thread; wait for it, or copy() it");
}
BusyGuard::~BusyGuard() { sim_.busy = false; }

namespace {

// The outcome of sim.run(): run.json's record, and minutes.csv as a DataFrame.
struct Outcome {
  RunRecord record;
  double simulated_s = 0.0;
  py::object minutes;  // pandas.DataFrame: minute, clusters, largest_cluster
};

struct Clusters {
  int count = 0;
  int largest = 0;
  py::array_t<int> labels;
};

py::object minutes_frame(const std::vector<MinuteRecord>& minutes) {
  const auto n = static_cast<py::ssize_t>(minutes.size());
  py::array_t<std::int64_t> minute(n), clusters(n), largest(n);
  auto a = minute.mutable_unchecked<1>();
  auto b = clusters.mutable_unchecked<1>();
  auto c = largest.mutable_unchecked<1>();
  for (py::ssize_t k = 0; k < n; ++k) {
    a(k) = minutes[k].minute;
    b(k) = minutes[k].clusters;
    c(k) = minutes[k].largest_cluster;
  }
  py::dict columns;
  columns["minute"] = minute;
  columns["clusters"] = clusters;
  columns["largest_cluster"] = largest;
  return py::module_::import("pandas").attr("DataFrame")(columns);
}

// run.json's outcome fields (stigmergy run --out), in its order, as a dict.
py::dict outcome_dict(const RunRecord& r) { return to_python(outcome_json(r)); }

std::unique_ptr<Simulation> make_simulation(const Scenario* scenario, const py::object& controller,
                                            const py::object& robots, const py::object& seed, std::uint64_t run,
                                            const py::object& check_invariants) {
  auto sim = std::make_unique<Simulation>();
  Scenario s = scenario ? *scenario : paper_scenario();
  std::vector<KeyOverride> overrides;
  const bool named = py::isinstance<py::str>(controller);
  if (named) overrides.push_back({"controller", controller.cast<std::string>()});
  if (!robots.is_none()) overrides.push_back({"robots.count", key_value("Simulation", "robots.count", robots)});
  if (!seed.is_none()) s.seed = seed_value("Simulation", seed);
  if (!overrides.empty()) s = override_scenario(s, overrides, "Simulation");
  sim->scenario = std::move(s);
  sim->run = run;
  sim->check_invariants = check_invariants.is_none() ? kInvariantsByDefault : check_invariants.cast<bool>();
  sim->controller_name = sim->scenario.controller;
  {
    py::gil_scoped_release nogil;
    sim->world = std::make_unique<World>(make_world(sim->scenario, run));
  }
  if (!controller.is_none() && !named) attach_python_controller(*sim, controller);
  return sim;
}

void check(const Simulation& sim) {
  if (sim.check_invariants) {
    if (const std::string broken = check_invariants(sim.scenario, *sim.world); !broken.empty())
      throw InvariantViolation(broken);
  }
}

void step_n(Simulation& sim, std::int64_t n) {
  if (n < 0) throw py::value_error(fmt::format("step: n = {}: must be a number of steps >= 0", n));
  const BusyGuard busy(sim);
  {
    py::gil_scoped_release nogil;
    SignalPoll poll;
    for (std::int64_t k = 0; k < n; ++k) {
      step(sim.scenario, *sim.world);
      if (has_pending_error(sim)) break;
      check(sim);
      if ((k & 1023) == 1023) poll.check();
    }
  }
  raise_pending_error(sim);
}

Outcome run(Simulation& sim, const py::object& max_minutes) {
  RunOptions o;
  o.run = sim.run;
  o.check_invariants = sim.check_invariants;
  if (!max_minutes.is_none()) {
    const KeyValue v = key_value("run", "max_minutes", max_minutes);
    const auto* cap = std::get_if<std::int64_t>(&v);
    if (!cap || *cap < 0 || *cap > 100'000'000)
      throw InputError(Problem{"run", "max_minutes", py::repr(max_minutes).cast<std::string>(),
                               "must be an integer in [0, 100000000]"});
    o.max_minutes = static_cast<int>(*cap);
  }
  const BusyGuard busy(sim);
  RunResult result;
  bool failed = false;
  {
    py::gil_scoped_release nogil;
    SignalPoll poll;
    o.on_record = [&](const World&, const MinuteRecord&) { poll.check(); };
    if (sim.host) {
      // A Python controller's failure is raised after the step it happened in, never inside one.
      o.observe_every_steps = 1;
      o.on_observe = [&](const World&) {
        if (has_pending_error(sim)) throw ControllerFailed{};
      };
    }
    try {
      result = run_world(sim.scenario, *sim.world, o);
    } catch (const ControllerFailed&) {
      failed = true;
    }
  }
  if (failed) raise_pending_error(sim);
  return Outcome{run_record(result), result.simulated_s, minutes_frame(result.minutes)};
}

std::unique_ptr<Simulation> copy_of(Simulation& sim) {
  const BusyGuard busy(sim);
  auto c = std::make_unique<Simulation>();
  c->scenario = sim.scenario;
  c->run = sim.run;
  c->check_invariants = sim.check_invariants;
  c->controller_name = sim.controller_name;
  if (sim.host) {
    c->world = std::make_unique<World>(*sim.world);  // the adapters' clones; the GIL is needed for deepcopy
    copy_python_host(sim, *c);
  } else {
    py::gil_scoped_release nogil;
    c->world = std::make_unique<World>(*sim.world);
  }
  return c;
}

constexpr int kPickleFormat = 1;

py::tuple get_state(Simulation& sim) {
  const BusyGuard busy(sim);
  std::string scenario, world;
  {
    py::gil_scoped_release nogil;
    scenario = save_scenario(sim.scenario);
    world = save_world(*sim.world);
  }
  return py::make_tuple(kPickleFormat, py::bytes(scenario), py::bytes(world), sim.run, sim.check_invariants,
                        sim.controller_name, sim.host ? python_controller_objects(sim) : py::object(py::none()));
}

std::unique_ptr<Simulation> set_state(const py::tuple& t) {
  if (t.size() != 7 || t[0].cast<int>() != kPickleFormat)
    throw std::runtime_error("not a pickled stigmergy.Simulation of this version");
  auto sim = std::make_unique<Simulation>();
  sim->scenario = restore_scenario(t[1].cast<std::string>());
  const std::string world = t[2].cast<std::string>();
  sim->run = t[3].cast<std::uint64_t>();
  sim->check_invariants = t[4].cast<bool>();
  sim->controller_name = t[5].cast<std::string>();
  const std::string saved_name = sim->controller_name;  // python_controller_factory sets it
  if (t[6].is_none()) {
    py::gil_scoped_release nogil;
    sim->world = std::make_unique<World>(restore_world(sim->scenario, world));
  } else {
    const RobotControllerFactory make = python_controller_factory(*sim, t[6]);
    sim->world = std::make_unique<World>(restore_world(sim->scenario, world, make));
    attach_restored_host(*sim);
  }
  // The name is what `controller` reports: the saved scenario's C++ controller, or "python" with the Python
  // objects; any other is not a pickle this module wrote.
  const std::string expected = t[6].is_none() ? sim->scenario.controller : std::string("python");
  if (saved_name != expected)
    throw InputError(Problem{"pickled Simulation", "controller", py::repr(t[5]).cast<std::string>(),
                             fmt::format("must be \"{}\", {}", expected,
                                         t[6].is_none() ? "the saved scenario's controller"
                                                        : "since it holds Python controllers")});
  return sim;
}

int current_minute(const Simulation& sim) {
  return static_cast<int>(sim.world->step / sim.world->derived.steps_per_record);
}

SnapshotStyle style_of(int width_px, bool sensors) {
  if (width_px < 200 || width_px > 4000)
    throw InputError(Problem{"snapshot", "width_px", std::to_string(width_px), "must be in [200, 4000]"});
  SnapshotStyle style;
  style.width_px = width_px;
  style.sensors = sensors;
  return style;
}

// run_many: every (controller, robots, seed) in that order, as `stigmergy run` runs each.
py::object run_many_frame(const Scenario& base, const py::object& controllers, const py::object& robots,
                          const py::object& seeds, int threads, const py::object& max_minutes,
                          const py::object& check_invariants, bool with_minutes) {
  auto as_list = [](const py::object& o) {
    if (py::isinstance<py::str>(o) || !py::isinstance<py::iterable>(o)) return std::vector<py::object>{o};
    std::vector<py::object> v;
    for (const py::handle h : o) v.push_back(py::reinterpret_borrow<py::object>(h));
    return v;
  };
  std::vector<std::string> names;
  for (const py::object& c : as_list(controllers)) {
    if (!py::isinstance<py::str>(c))
      throw py::type_error(fmt::format(
          "run_many: controller = {}: must be a C++ controller's name ({}) or a list of them; run_many runs in C++ "
          "threads, where a Python controller would hold the GIL at every decision (use Simulation for one)",
          py::repr(c).cast<std::string>(), fmt::join(controller_names(), ", ")));
    names.push_back(c.cast<std::string>());
  }
  std::vector<py::object> robot_counts = robots.is_none() ? std::vector<py::object>{py::int_(base.robots.count)}
                                                          : as_list(robots);
  std::vector<std::uint64_t> seed_list;
  for (const py::object& s : as_list(seeds)) seed_list.push_back(seed_value("run_many", s));
  if (threads < 1) throw InputError(Problem{"run_many", "threads", std::to_string(threads), "must be at least 1"});
  std::vector<Scenario> scenarios;
  for (const std::string& name : names)
    for (const py::object& r : robot_counts) {
      std::vector<KeyOverride> o{{"controller", name}, {"robots.count", key_value("run_many", "robots", r)}};
      if (!max_minutes.is_none())
        o.push_back({"measure.max_minutes", key_value("run_many", "max_minutes", max_minutes)});
      const Scenario s = override_scenario(base, o, "run_many");
      for (std::uint64_t seed : seed_list) {
        scenarios.push_back(s);
        scenarios.back().seed = seed;
      }
    }
  ManyOptions options;
  options.threads = threads;
  options.check_invariants = check_invariants.is_none() ? kInvariantsByDefault : check_invariants.cast<bool>();
  std::optional<py::error_already_set> interrupted;
  options.poll = [&] {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() == 0) return true;
    interrupted.emplace();
    return false;
  };
  ManyResult many;
  {
    py::gil_scoped_release nogil;
    many = run_many(scenarios, options);
  }
  if (interrupted) {
    interrupted->restore();
    throw py::error_already_set();
  }
  // Columns as run.json names them, after the run's setting.
  py::list minute_rows;
  py::dict frame;
  const auto n = static_cast<py::ssize_t>(scenarios.size());
  py::list controller_col, robots_col, seed_col;
  std::vector<py::list> fields(outcome_fields().size());
  for (py::ssize_t k = 0; k < n; ++k) {
    const Scenario& s = scenarios[k];
    const RunResult& r = many.runs[k];
    controller_col.append(s.controller);
    robots_col.append(s.robots.count);
    seed_col.append(s.seed);
    const py::dict d = outcome_dict(run_record(r));
    std::size_t f = 0;
    for (const auto& [key, value] : d) fields[f++].append(value);
    if (with_minutes)
      for (const MinuteRecord& m : r.minutes)
        minute_rows.append(py::make_tuple(s.controller, s.robots.count, s.seed, m.minute, m.clusters, m.largest_cluster));
  }
  const py::module_ pd = py::module_::import("pandas");
  frame["controller"] = controller_col;
  frame["robots"] = robots_col;
  frame["seed"] = seed_col;
  for (std::size_t f = 0; f < fields.size(); ++f) {
    const std::string name = outcome_fields()[f].name;
    // Censored runs have no minute to one cluster: a nullable integer column, <NA> for them.
    if (name == "minutes_to_single_cluster")
      frame[py::str(name)] = pd.attr("array")(fields[f], py::arg("dtype") = "Int64");
    else
      frame[py::str(name)] = fields[f];
  }
  py::object runs = pd.attr("DataFrame")(frame);
  if (!with_minutes) return runs;
  py::object minutes = pd.attr("DataFrame").attr("from_records")(
      minute_rows, py::arg("columns") = py::make_tuple("controller", "robots", "seed", "minute", "clusters",
                                                       "largest_cluster"));
  return py::make_tuple(runs, minutes);
}

}  // namespace

void bind_simulation(py::module_& m) {
  py::class_<Outcome> outcome(m, "Outcome", R"doc(
What sim.run() returns: run.json's outcome fields (stigmergy run --out), and `minutes`, the per-minute
records of this call as a pandas DataFrame with minutes.csv's columns (minute, clusters, largest_cluster).
minutes_to_single_cluster is None for a run censored at the cap. Counters and steps count from time 0.
)doc");
  outcome.def_property_readonly("minutes", [](const Outcome& o) { return o.minutes; },
                                "minutes.csv of this call: a DataFrame of minute, clusters, largest_cluster.");
  // run.json's outcome fields, each a property, from the run record's one list.
  for (const OutcomeField& f : outcome_fields()) {
    const std::string name = f.name;
    outcome.def_property_readonly(
        f.name, [name](const Outcome& o) { return to_python(outcome_json(o.record).at(name)); }, f.meaning);
  }
  outcome
      .def_property_readonly("simulated_s", [](const Outcome& o) { return o.simulated_s; },
                             "Simulated seconds since time 0.")
      .def(
          "to_dict", [](const Outcome& o) { return outcome_dict(o.record); }, "run.json's outcome fields, in its order.")
      .def("__repr__", [](const Outcome& o) {
        const RunRecord& r = o.record;
        return fmt::format("Outcome(minutes_to_single_cluster={}, minutes_recorded={}, final_clusters={}, pickups={})",
                           r.minutes_to_single_cluster ? std::to_string(*r.minutes_to_single_cluster)
                                                       : std::string("None"),
                           r.minutes_recorded, r.final_clusters, r.counters.pickups);
      });

  py::class_<Clusters>(m, "Clusters", R"doc(
sim.clusters(): the paper's measure now, single linkage on the floor pucks (Beckers et al. 1994; a held puck
is a cluster of its own): count, largest, and labels (M int32, each puck's cluster, numbered in order of
first puck).
)doc")
      .def_readonly("count", &Clusters::count, "The number of clusters.")
      .def_readonly("largest", &Clusters::largest, "The largest cluster's size.")
      .def_readonly("labels", &Clusters::labels, "Each puck's cluster (M int32, a copy).")
      .def("__repr__",
           [](const Clusters& c) { return fmt::format("Clusters(count={}, largest={})", c.count, c.largest); });

  py::class_<Simulation>(m, "Simulation", R"doc(
One seeded run of a scenario, stepped from Python. The same scenario, controller and seed give bit for bit
what `stigmergy run` gives.

controller: None (the scenario's), a C++ controller's name ("random", "rules", "immune"), a factory called
once per robot with the scenario (such as a class) whose objects have decide(readings, rng) -> Command or
None, or an object with decide_batch(batch, rngs) -> a Command or None per deciding robot. robots and seed
override the scenario's; run is the run number that, with the seed, derives every generator (0 for
`stigmergy run`). check_invariants: after every step (default: on in Debug builds).

step(), run(), copy(), clusters() and the snapshots release the GIL while the engine works (a Python
controller takes it back at each decision). State is read through zero-copy read-only numpy views:
sim.robots and sim.pucks. Simulations copy (copy(), copy.copy, copy.deepcopy) and pickle, continuing
identically; Python controllers are deep-copied or pickled with them.
)doc")
      .def(py::init(&make_simulation), py::arg("scenario") = nullptr, py::arg("controller") = py::none(),
           py::arg("robots") = py::none(), py::arg("seed") = py::none(), py::arg("run") = 0,
           py::arg("check_invariants") = py::none())
      .def_property_readonly("scenario", [](const Simulation& s) { return s.scenario; },
                             "The scenario it runs (with the controller, robots and seed given).")
      .def_property_readonly("controller", [](const Simulation& s) { return s.controller_name; },
                             "The C++ controller's name, or \"python\".")
      .def_property_readonly("time_s", [](const Simulation& s) { return s.world->time_s; }, "Simulated seconds.")
      .def_property_readonly("steps", [](const Simulation& s) { return s.world->step; }, "Physics steps so far.")
      .def_property_readonly("minute", &current_minute, "Whole simulated minutes so far.")
      .def_property_readonly(
          "counters",
          [](const Simulation& s) {
            py::dict d;
            d["pickups"] = s.world->counters.pickups;
            d["drops"] = s.world->counters.drops;
            d["wall_contacts"] = s.world->counters.wall_contacts;
            d["robot_contacts"] = s.world->counters.robot_contacts;
            return d;
          },
          "Pick-ups, drops, wall and robot contacts since time 0.")
      .def_property_readonly("robots", &robots_view, "The robots' state as numpy views (stigmergy.Robots).")
      .def_property_readonly("pucks", &pucks_view, "The pucks' state as numpy views (stigmergy.Pucks).")
      .def("controller_state", &state_view, py::arg("robot"), "What robot i's controller is doing (ControllerState).")
      .def("step", &step_n, py::arg("n") = 1,
           "Advances n physics steps of dt_s. A Python controller's failure raises ControllerError after the step "
           "it happened in.")
      .def("run", &run, py::arg("max_minutes") = py::none(), R"doc(
Steps on until one cluster of all pucks or the cap (max_minutes, default the scenario's), recording at every
whole simulated minute from where the simulation stands (minute 0 only at time 0), and returns the Outcome.
On a fresh simulation this is exactly `stigmergy run`.
)doc")
      .def(
          "clusters",
          [](const Simulation& s) {
            ClusterCount c;
            std::vector<int> labels;
            {
              py::gil_scoped_release nogil;
              c = count_clusters(s.scenario, *s.world);
              labels = cluster_labels(s.scenario, *s.world);
            }
            const auto n = static_cast<py::ssize_t>(labels.size());
            return Clusters{c.clusters, c.largest, py::array_t<int>(n, labels.data())};
          },
          "The clusters now (Clusters).")
      .def("copy", &copy_of, "An independent simulation that continues exactly as this one would.")
      .def("__copy__", &copy_of)
      .def("__deepcopy__", [](Simulation& s, const py::object&) { return copy_of(s); }, py::arg("memo"))
      .def(
          "snapshot_png",
          [](const Simulation& s, int width_px, bool sensors) {
            const SnapshotStyle style = style_of(width_px, sensors);
            std::string png;
            {
              py::gil_scoped_release nogil;
              png = render_snapshot(s.scenario, *s.world, current_minute(s), ImageFormat::kPng, style);
            }
            return py::bytes(png);
          },
          py::arg("width_px") = 800, py::arg("sensors") = false,
          "The arena now as PNG bytes: the Cairo drawing of `stigmergy run --snapshots` (sensors: each robot's "
          "sectors).")
      .def(
          "snapshot_array",
          [](const Simulation& s, int width_px, bool sensors) {
            const SnapshotStyle style = style_of(width_px, sensors);
            auto pixels = std::make_unique<SnapshotPixels>();
            {
              py::gil_scoped_release nogil;
              *pixels = render_snapshot_pixels(s.scenario, *s.world, current_minute(s), style);
            }
            // The array owns the pixels (a capsule frees them with it): no copy.
            SnapshotPixels* p = pixels.release();
            const py::capsule owner(p, [](void* q) { delete static_cast<SnapshotPixels*>(q); });
            return py::array_t<std::uint8_t>({static_cast<py::ssize_t>(p->height), static_cast<py::ssize_t>(p->width),
                                              py::ssize_t{4}},
                                             p->rgba.data(), owner);
          },
          py::arg("width_px") = 800, py::arg("sensors") = false,
          "The same picture as an H x W x 4 uint8 array (RGBA, alpha 255), for matplotlib's imshow.")
      .def(py::pickle(&get_state, &set_state))
      .def("__repr__", [](const Simulation& s) {
        return fmt::format("Simulation(controller={:?}, robots={}, seed={}, time_s={})", s.controller_name,
                           s.world->robots.size(), s.scenario.seed, s.world->time_s);
      });

  m.def("run_many", &run_many_frame, py::arg("scenario"), py::arg("controller"), py::arg("robots") = py::none(),
        py::arg("seeds") = py::make_tuple(1), py::arg("threads") = 1, py::arg("max_minutes") = py::none(),
        py::arg("check_invariants") = py::none(), py::arg("minutes") = false, R"doc(
Runs every (controller, robots, seed), in that order, on `threads` C++ threads (the GIL released), each as
`stigmergy run --controller C --robots R --seed S` runs it; the results do not depend on the threads.
controller and robots are one value or a list. Returns a pandas DataFrame, one row per run: controller,
robots, seed, then run.json's fields (minutes_to_single_cluster is <NA> for runs censored at the cap).
With minutes=True, returns (runs, minutes): the second frame has every run's per-minute records.
)doc");
}

}  // namespace stigmergy::python
