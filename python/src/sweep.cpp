// stigmergy._sweep: the engine's sweep (include/stigmergy/sweep.hpp), the code behind `stigmergy sweep`, called
// with the GIL released. The experiment is a file, or a dict with an experiment file's keys turned into the
// TOML table the file would hold, so that both are checked by the same reader with the same messages. The
// package's stigmergy.sweep() reads the files it writes into DataFrames (python/stigmergy/_sweep.py).
#include <pybind11/stl.h>

#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "bindings.hpp"
#include "toml_dict.hpp"
#include "io/experiment_file.hpp"
#include "stigmergy/sweep.hpp"

namespace stigmergy::python {

namespace {

constexpr int kMaxReplicates = 100000;  // as `stigmergy sweep --replicates`
constexpr int kMaxJobs = 1024;          // as the engine's sweep

Experiment experiment_of(const py::object& experiment) {
  if (py::isinstance<py::dict>(experiment)) {
    const toml::table root = toml_table_of_dict(experiment, "sweep");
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

py::dict run_sweep(const py::object& experiment, int jobs, const std::string& out_dir, bool resume, bool force,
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
  o.force = force;
  o.check_invariants = check_invariants.is_none() ? kInvariantsByDefault : check_invariants.cast<bool>();
  EngineInterrupt interrupt;  // Ctrl-C
  o.stop = interrupt.flag();
  o.progress_period_s = 0.1;
  o.on_progress = [&](const SweepProgress&) { interrupt.poll(); };
  SweepOutcome outcome;
  {
    py::gil_scoped_release nogil;
    outcome = sweep(o);
  }
  interrupt.rethrow();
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
        py::arg("force"), py::arg("replicates"), py::arg("max_minutes"), py::arg("check_invariants"),
        R"doc(
The engine's sweep (`stigmergy sweep FILE --out OUT_DIR --no-figures [--resume] [--force]`), with the GIL
released: the experiment (a file's path, or a dict with an experiment file's keys) run into out_dir. Returns the outcome (name, report,
complete, points, total_runs, resumed_runs, computed_runs, wall_s, jobs). stigmergy.sweep() is the public form.
)doc");
}

}  // namespace stigmergy::python
