// stigmergy._sweep: the engine's sweep (include/stigmergy/sweep.hpp), the code behind `stigmergy sweep`, called
// with the GIL released. The experiment is a file, or a dict with an experiment file's keys turned into the
// TOML table the file would hold, so that both are checked by the same reader with the same messages. The
// package's stigmergy.sweep() reads the files it writes into DataFrames (python/stigmergy/_sweep.py).
#include <pybind11/stl.h>

#include <atomic>
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "bindings.hpp"
#include "io/experiment_file.hpp"
#include "stigmergy/sweep.hpp"

namespace stigmergy::python {

namespace {

constexpr int kMaxReplicates = 100000;  // as `stigmergy sweep --replicates`
constexpr int kMaxJobs = 1024;          // as the engine's sweep

toml::array to_toml_array(const std::string& key, py::handle list);

// One value of the dict as the TOML node a file would hold there; TypeError naming the key otherwise.
void insert_value(toml::table& table, const std::string& key, const std::string& name, py::handle v);

toml::table to_toml_table(const std::string& key, py::handle dict) {
  toml::table t;
  for (const auto& [k, v] : py::reinterpret_borrow<py::dict>(dict)) {
    if (!py::isinstance<py::str>(k))
      throw py::type_error(fmt::format("sweep: the key {}{} must be a str, as in an experiment file",
                                       py::repr(k).cast<std::string>(), key.empty() ? "" : " in " + key));
    const std::string name = k.cast<std::string>();
    insert_value(t, key.empty() ? name : key + "." + name, name, v);
  }
  return t;
}

template <typename Container>
void put(Container& c, const std::string& name, toml::node&& node) {
  if constexpr (std::is_same_v<Container, toml::table>) {
    c.insert_or_assign(name, std::move(node));
  } else {
    c.push_back(std::move(node));
  }
}

template <typename Container>
void put_value(Container& c, const std::string& key, const std::string& name, py::handle v) {
  if (py::isinstance<py::dict>(v)) {
    put(c, name, to_toml_table(key, v));
  } else if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    put(c, name, to_toml_array(key, v));
  } else if (py::isinstance<py::bool_>(v)) {
    put(c, name, toml::value<bool>(v.cast<bool>()));
  } else if (py::isinstance<py::str>(v) || py::isinstance(v, py::module_::import("os").attr("PathLike"))) {
    put(c, name, toml::value<std::string>(py::str(py::module_::import("os").attr("fspath")(v)).cast<std::string>()));
  } else {
    // int, float and numpy's scalars, as a scenario's values are read (key_value: numpy bools are bools).
    const KeyValue x = key_value("sweep", key, v);
    if (const auto* b = std::get_if<bool>(&x)) put(c, name, toml::value<bool>(*b));
    else if (const auto* i = std::get_if<std::int64_t>(&x)) put(c, name, toml::value<std::int64_t>(*i));
    else if (const auto* d = std::get_if<double>(&x)) put(c, name, toml::value<double>(*d));
    else put(c, name, toml::value<std::string>(std::get<std::string>(x)));
  }
}

void insert_value(toml::table& table, const std::string& key, const std::string& name, py::handle v) {
  put_value(table, key, name, v);
}

toml::array to_toml_array(const std::string& key, py::handle list) {
  toml::array a;
  int index = 0;
  for (const py::handle v : list) put_value(a, fmt::format("{}[{}]", key, index++), "", v);
  return a;
}

Experiment experiment_of(const py::object& experiment) {
  if (py::isinstance<py::dict>(experiment)) {
    const toml::table root = to_toml_table("", experiment);
    // "sweep" names it in messages, and is its name unless the dict gives one; paths are the working
    // directory's.
    return parse_experiment_table(root, "sweep", "");
  }
  if (py::isinstance<py::str>(experiment) || py::isinstance(experiment, py::module_::import("os").attr("PathLike"))) {
    const std::string path = py::str(py::module_::import("os").attr("fspath")(experiment)).cast<std::string>();
    py::gil_scoped_release nogil;
    return load_experiment(path);
  }
  throw py::type_error(fmt::format(
      "sweep: experiment = {}: must be an experiment file's path (str or os.PathLike) or a dict of its keys",
      py::repr(experiment).cast<std::string>()));
}

py::dict run_sweep(const py::object& experiment, int jobs, const std::string& out_dir, bool resume,
                   const py::object& replicates, const py::object& max_minutes, const py::object& check_invariants) {
  Experiment e = experiment_of(experiment);
  // The command line's --replicates and --max-minutes, with their checks.
  if (!replicates.is_none()) {
    const KeyValue r = key_value("sweep", "replicates", replicates);
    const auto* n = std::get_if<std::int64_t>(&r);
    if (!n || *n < 1 || *n > kMaxReplicates)
      throw InputError(Problem{"sweep", "replicates", py::repr(replicates).cast<std::string>(),
                               fmt::format("must be an integer in [1, {}]", kMaxReplicates)});
    e.replicates = static_cast<int>(*n);
  }
  if (!max_minutes.is_none()) {
    const KeyValue m = key_value("sweep", "max_minutes", max_minutes);
    const auto* n = std::get_if<std::int64_t>(&m);
    if (!n || *n < 1 || *n > 1'000'000'000)
      throw InputError(Problem{"sweep", "max_minutes", py::repr(max_minutes).cast<std::string>(),
                               "must be an integer of at least 1"});
    e.scenario.measure.max_minutes = static_cast<int>(*n);
  }
  if (jobs < 1 || jobs > kMaxJobs)
    throw InputError(Problem{"sweep", "jobs", std::to_string(jobs), fmt::format("must be in [1, {}]", kMaxJobs)});
  SweepOptions o;
  o.experiment = std::move(e);
  o.jobs = jobs;
  o.out_dir = out_dir;
  o.resume = resume;
  o.check_invariants = check_invariants.is_none() ? kInvariantsByDefault : check_invariants.cast<bool>();
  // Ctrl-C: Python's handlers run only with the GIL; the progress callback (on this thread, every 0.1 s)
  // checks them and stops the workers, which keep every finished run in the journal.
  std::atomic<bool> stop{false};
  std::optional<py::error_already_set> interrupted;
  o.stop = &stop;
  o.progress_period_s = 0.1;
  o.on_progress = [&](const SweepProgress&) {
    if (stop) return;
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) {
      interrupted.emplace();
      stop = true;
    }
  };
  SweepOutcome outcome;
  {
    py::gil_scoped_release nogil;
    outcome = sweep(o);
  }
  if (interrupted) {
    interrupted->restore();
    throw py::error_already_set();
  }
  using py::literals::operator""_a;
  return py::dict("name"_a = o.experiment.name,
                  "report"_a = o.experiment.report == ReportKind::kSweep ? "sweep" : "reproduce",
                  "complete"_a = outcome.complete, "points"_a = outcome.points, "total_runs"_a = outcome.total_runs,
                  "resumed_runs"_a = outcome.resumed_runs, "computed_runs"_a = outcome.computed_runs,
                  "wall_s"_a = outcome.wall_s, "jobs"_a = outcome.jobs);
}

}  // namespace

void bind_sweep(py::module_& m) {
  m.def("_sweep", &run_sweep, py::arg("experiment"), py::arg("jobs"), py::arg("out_dir"), py::arg("resume"),
        py::arg("replicates"), py::arg("max_minutes"), py::arg("check_invariants"),
        R"doc(
The engine's sweep (`stigmergy sweep FILE --out OUT_DIR --no-figures`), with the GIL released: the experiment
(a file's path, or a dict with an experiment file's keys) run into out_dir. Returns the outcome (name, report,
complete, points, total_runs, resumed_runs, computed_runs, wall_s, jobs). stigmergy.sweep() is the public form.
)doc");
}

}  // namespace stigmergy::python
