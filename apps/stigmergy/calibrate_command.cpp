// stigmergy calibrate: ABC-SMC over a calibration file's parameters (issue 25), with the sweep's guarantees:
// the same files for any --jobs and under MPI, a journal and --resume, staged outputs, a progress line and clean
// stops.
#include <filesystem>
#include <optional>

#include <fmt/format.h>

#include "commands.hpp"
#include "recipe.hpp"
#include "stigmergy/calibration.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/render.hpp"
#include "sweep_progress.hpp"

namespace stigmergy::cli {

namespace {

constexpr int kMaxPopulation = 100000;  // as the file's [abc] population
constexpr int kMaxGenerations = 1000;

struct CalibrateArgs {
  std::string file;
  int jobs = usable_cpus();
  std::string out_dir;
  bool resume = false;
  std::optional<int> population;
  std::optional<int> generations;
  bool figures = true;
  bool check_invariants = kInvariantsByDefault;
};

int calibrate_command(const CalibrateArgs& args) {
  Calibration c = load_calibration(args.file);  // all input checked before anything is written
  std::vector<Problem> problems;
  if (args.population) {
    if (*args.population < 2 || *args.population > kMaxPopulation)
      problems.push_back({"--population", "", fmt::format("{}", *args.population),
                          fmt::format("must be in [2, {}] (the kernel needs a population's covariance)", kMaxPopulation)});
    c.population = *args.population;
  }
  if (args.generations) {
    if (*args.generations < 1 || *args.generations > kMaxGenerations)
      problems.push_back(
          {"--generations", "", fmt::format("{}", *args.generations), fmt::format("must be in [1, {}]", kMaxGenerations)});
    c.generations = *args.generations;
  }
  if (!problems.empty()) throw InputError(problems);
  MpiJob* mpi = current_mpi_job();
  if (args.figures && (!mpi || mpi->rank() == 0)) require_gnuplot();
  CalibrateOptions o;
  o.calibration = std::move(c);
  o.jobs = args.jobs;
  o.mpi = mpi;
  o.out_dir = !args.out_dir.empty() ? args.out_dir : (std::filesystem::path("results") / o.calibration.name).string();
  o.resume = args.resume;
  o.check_invariants = args.check_invariants;
  if (args.figures) o.on_files = [](const std::string& dir) { plot_output_dir(dir, PlotOptions{}); };
  return run_calibration_with_progress(std::move(o));
}

}  // namespace

Action add_calibrate_command(CLI::App& app) {
  auto args = std::make_shared<CalibrateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate",
      "Run a calibration file (data/calibrations/*.toml): ABC-SMC over scenario keys against the paper's targets; "
      "writes particles.csv, generations.csv, posterior.csv, posterior_summary.csv, targets.csv, calibrated.toml, "
      "figures and report.html");
  cmd->add_option("FILE", args->file, "The calibration file (TOML)")->required()->type_name("FILE");
  add_jobs_option(*cmd, args->jobs);
  cmd->add_option("--out", args->out_dir, "Output directory (default results/NAME, NAME the calibration's)")
      ->type_name("DIR");
  cmd->add_flag("--resume", args->resume,
                "Continue an interrupted calibration from DIR/.journal.jsonl (also a finished one, with more "
                "--generations)");
  cmd->add_option("--population", args->population, "Particles per generation (overrides the file's [abc] population)")
      ->type_name("N");
  cmd->add_option("--generations", args->generations, "Generations at most (overrides the file's [abc] generations)")
      ->type_name("N");
  cmd->add_flag("--check-invariants,!--no-check-invariants", args->check_invariants,
                "Check the world after every step of every run (default: on in Debug builds)");
  cmd->add_flag("!--no-figures", args->figures,
                "Skip the figures and report.html (which need gnuplot); redraw them later with stigmergy plot DIR");
  return [args] { return calibrate_command(*args); };
}

}  // namespace stigmergy::cli
