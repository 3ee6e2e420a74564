// stigmergy._calibrate: the engine's calibration (include/stigmergy/calibration.hpp), the code behind `stigmergy
// calibrate`, called with the GIL released. The calibration is a file, or a dict with a calibration file's keys
// turned into the TOML table the file would hold, so that both are checked by the same reader with the same
// messages. The package's stigmergy.calibrate() reads the files it writes into DataFrames
// (python/stigmergy/_calibrate.py).
#include <pybind11/stl.h>

#include <optional>

#include <fmt/format.h>

#include "bindings.hpp"
#include "io/calibration_file.hpp"
#include "stigmergy/calibration.hpp"
#include "toml_dict.hpp"

namespace stigmergy::python {

namespace {

constexpr int kMaxJobs = 1024;          // as the engine's
constexpr int kMaxPopulation = 100000;  // as `stigmergy calibrate --population`
constexpr int kMaxGenerations = 1000;

Calibration calibration_of(const py::object& calibration) {
  if (py::isinstance<py::dict>(calibration))
    // "calibrate" names it in messages, and is its name unless the dict gives one; paths are the working
    // directory's.
    return parse_calibration_table(toml_table_of_dict(calibration, "calibrate"), "calibrate", "");
  if (py::isinstance<py::str>(calibration) || py::isinstance(calibration, py::module_::import("os").attr("PathLike"))) {
    const std::string path = py::str(py::module_::import("os").attr("fspath")(calibration)).cast<std::string>();
    py::gil_scoped_release nogil;
    return load_calibration(path);
  }
  throw py::type_error(fmt::format(
      "calibrate: calibration = {}: must be a calibration file's path (str or os.PathLike) or a dict of its keys",
      py::repr(calibration).cast<std::string>()));
}

// The command line's --population and --generations, with their checks.
void override_count(const py::object& value, const char* key, int low, int high, int& out) {
  if (value.is_none()) return;
  const KeyValue v = key_value("calibrate", key, value);
  const auto* n = std::get_if<std::int64_t>(&v);
  if (!n || *n < low || *n > high)
    throw InputError(Problem{"calibrate", key, py::repr(value).cast<std::string>(),
                             fmt::format("must be an integer in [{}, {}]", low, high)});
  out = static_cast<int>(*n);
}

py::dict run_calibration(const py::object& calibration, int jobs, const std::string& out_dir, bool resume,
                         const py::object& population, const py::object& generations,
                         const py::object& check_invariants) {
  Calibration c = calibration_of(calibration);
  override_count(population, "population", 2, kMaxPopulation, c.population);
  override_count(generations, "generations", 1, kMaxGenerations, c.generations);
  if (jobs < 1 || jobs > kMaxJobs)
    throw InputError(Problem{"calibrate", "jobs", std::to_string(jobs), fmt::format("must be in [1, {}]", kMaxJobs)});
  CalibrateOptions o;
  o.calibration = std::move(c);
  o.jobs = jobs;
  o.out_dir = out_dir;
  o.resume = resume;
  o.check_invariants = check_invariants.is_none() ? kInvariantsByDefault : check_invariants.cast<bool>();
  EngineInterrupt interrupt;  // Ctrl-C
  o.stop = interrupt.flag();
  o.progress_period_s = 0.1;
  o.on_progress = [&](const CalibrateProgress&) { interrupt.poll(); };
  CalibrateOutcome outcome;
  {
    py::gil_scoped_release nogil;
    outcome = calibrate(o);
  }
  interrupt.rethrow();
  py::dict d;
  d["name"] = o.calibration.name;
  d["complete"] = outcome.complete;
  d["generations"] = outcome.generations;
  d["posterior"] = outcome.posterior;
  d["stop_reason"] = outcome.stop_reason;
  d["runs"] = outcome.runs;
  d["resumed_runs"] = outcome.resumed_runs;
  d["computed_runs"] = outcome.computed_runs;
  d["runs_saved"] = outcome.runs_saved;
  d["wall_s"] = outcome.wall_s;
  d["simulation_s"] = outcome.simulation_s;
  d["jobs"] = outcome.jobs;
  return d;
}

}  // namespace

void bind_calibrate(py::module_& m) {
  m.def("_calibrate", &run_calibration, py::arg("calibration"), py::arg("jobs"), py::arg("out_dir"), py::arg("resume"),
        py::arg("population"), py::arg("generations"), py::arg("check_invariants"),
        R"doc(
The engine's calibration (`stigmergy calibrate FILE --out OUT_DIR --no-figures`), with the GIL released: the
calibration (a file's path, or a dict with a calibration file's keys) run into out_dir. Returns the outcome (name,
complete, generations, posterior, stop_reason, runs, resumed_runs, computed_runs, runs_saved, wall_s, simulation_s,
jobs). stigmergy.calibrate() is the public form.
)doc");
}

}  // namespace stigmergy::python
