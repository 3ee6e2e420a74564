// stigmergy sweep: an experiment file of one's own (a design over any scenario keys, seeded replicates), with
// the guarantees of reproduce: byte-identical files for any --jobs, a journal and --resume, staged outputs,
// a progress bar and clean stops.
#include <algorithm>
#include <filesystem>
#include <optional>
#include <thread>

#include <fmt/format.h>

#include "commands.hpp"
#include "recipe.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/render.hpp"
#include "stigmergy/sweep.hpp"
#include "sweep_progress.hpp"

namespace stigmergy::cli {

namespace {

struct SweepArgs {
  std::string file;
  int jobs = usable_cpus();
  int threads = 1;
  std::string out_dir;
  bool resume = false;
  std::optional<int> replicates;
  std::optional<int> max_minutes;
  bool figures = true;
  bool check_invariants = kInvariantsByDefault;
  std::string shard;
};

int sweep_command(const SweepArgs& args) {
  const SweepRecipe recipe{args.file, args.replicates, args.max_minutes};
  Experiment e = build_experiment(recipe);  // all input checked before anything is written
  const Shard shard = args.shard.empty() ? Shard{} : parse_shard(args.shard);
  MpiJob* mpi = current_mpi_job();
  const bool writes_files = (!mpi || mpi->rank() == 0) && shard.count == 0;
  if (args.figures && writes_files) require_gnuplot();
  SweepOptions s;
  s.experiment = std::move(e);
  s.jobs = args.jobs;
  s.threads = args.threads;
  s.shard = shard;
  s.mpi = mpi;
  if (shard.count > 0) s.recipe = recipe_json(recipe);
  s.out_dir = !args.out_dir.empty() ? args.out_dir
              : shard.count > 0
                  ? (std::filesystem::path("results") / s.experiment.name /
                     fmt::format("shard-{}-of-{}", shard.index, shard.count))
                        .string()
                  : (std::filesystem::path("results") / s.experiment.name).string();
  s.resume = args.resume;
  s.check_invariants = args.check_invariants;
  if (args.figures) s.on_files = [](const std::string& dir) { plot_output_dir(dir, PlotOptions{}); };
  return run_sweep_with_progress(std::move(s), "sweep");
}

}  // namespace

Action add_sweep_command(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "Run an experiment file (data/experiments/*.toml): a grid, one-at-a-time or Morris design over any scenario "
      "keys, seeded replicates; writes design.csv, runs.csv, points.csv (and effects.csv, claims.csv), figures "
      "and report.html");
  cmd->add_option("FILE", args->file, "The experiment file (TOML)")->required()->type_name("FILE");
  add_jobs_option(*cmd, args->jobs);
  add_threads_option(*cmd, args->threads);  // per run: --jobs x --threads threads in all
  cmd->add_option("--out", args->out_dir,
                  "Output directory (default results/NAME, NAME the experiment's; a shard's results/NAME/shard-K-of-N)")
      ->type_name("DIR");
  cmd->add_option("--shard", args->shard,
                  "Run only shard K of N of the runs (a job array's task), into a journal of its own that a rerun "
                  "resumes; stigmergy merge writes the results once all N are done")
      ->type_name("K/N");
  cmd->add_flag("--resume", args->resume, "Continue an interrupted sweep from DIR/.journal.jsonl");
  cmd->add_option("--replicates", args->replicates, "Seeded runs per design point (overrides the file)")
      ->type_name("N");
  cmd->add_option("--max-minutes", args->max_minutes,
                  "Cap on simulated minutes (overrides the file); a run reaching it is right-censored")
      ->type_name("M");
  cmd->add_flag("--check-invariants,!--no-check-invariants", args->check_invariants,
                "Check the world after every step of every run (default: on in Debug builds)");
  cmd->add_flag("!--no-figures", args->figures,
                "Skip the figures and report.html (which need gnuplot); redraw them later with stigmergy plot DIR");
  return [args] { return sweep_command(*args); };
}

}  // namespace stigmergy::cli
