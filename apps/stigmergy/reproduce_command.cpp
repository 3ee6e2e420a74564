// stigmergy reproduce: the paper's comparison (every controller with 1 and 2 robots, many seeded runs), the
// experiment data/experiments/paper.toml run by the sweep engine, with reproduce's options.
#include <algorithm>
#include <thread>

#include <fmt/format.h>

#include "commands.hpp"
#include "recipe.hpp"
#include "stigmergy/render.hpp"
#include "stigmergy/reproduce.hpp"
#include "sweep_progress.hpp"

namespace stigmergy::cli {

namespace {

struct ReproduceArgs {
  ScenarioOptions scenario;
  int runs = kReproduceDefaultRuns;
  int jobs = usable_cpus();
  int threads = 1;
  std::string out_dir;
  bool resume = false;
  bool figures = true;
  bool check_invariants = kInvariantsByDefault;
  std::string shard;
};

int reproduce_command(const ReproduceArgs& args) {
  const ReproduceRecipe recipe{args.scenario, args.runs};
  Experiment e = build_experiment(recipe);  // all input checked before anything is written
  const Shard shard = args.shard.empty() ? Shard{} : parse_shard(args.shard);
  MpiJob* mpi = current_mpi_job();
  const bool writes_files = (!mpi || mpi->rank() == 0) && shard.count == 0;
  if (args.figures && writes_files) require_gnuplot();  // a missing gnuplot fails before hours of runs, not after
  SweepOptions s;
  s.experiment = std::move(e);
  s.jobs = args.jobs;
  s.threads = args.threads;
  s.shard = shard;
  s.mpi = mpi;
  if (shard.count > 0) s.recipe = recipe_json(recipe);
  s.out_dir = !args.out_dir.empty() ? args.out_dir
              : shard.count > 0       ? fmt::format("results/shard-{}-of-{}", shard.index, shard.count)
                                      : std::string("results");
  s.resume = args.resume;
  s.check_invariants = args.check_invariants;
  // The figures (median and 10-90% bands, a few runs as thin lines) and report.html, from the files just
  // written: the same code as `stigmergy plot DIR`.
  if (args.figures) s.on_files = [](const std::string& dir) { plot_output_dir(dir, PlotOptions{}); };
  return run_sweep_with_progress(std::move(s), "reproduce");
}

}  // namespace

Action add_reproduce_command(CLI::App& app) {
  auto args = std::make_shared<ReproduceArgs>();
  CLI::App* cmd = app.add_subcommand(
      "reproduce",
      fmt::format("Reproduce the paper's comparison: controllers {{random, rules, immune}} x {{1, 2}} robots, N runs "
                  "each; writes runs.csv, curves.csv, summary.csv, comparisons.csv, summary.json and claims.md"));
  cmd->add_option("--runs", args->runs,
                  fmt::format("Runs per setting (default {}: about two minutes on two idle cores)", kReproduceDefaultRuns))
      ->type_name("N");
  add_jobs_option(*cmd, args->jobs);
  add_threads_option(*cmd, args->threads);  // per run: --jobs x --threads threads in all
  cmd->add_option("--max-minutes", args->scenario.max_minutes,
                  "Cap on simulated minutes; a run reaching it is right-censored")
      ->type_name("M");
  cmd->add_option("--scenario", args->scenario.scenario_file, "Scenario file (TOML); default: the paper's scenario")
      ->type_name("FILE");
  cmd->add_option("--network", args->scenario.network_file, "Immune network file (TOML) for the immune settings")
      ->type_name("FILE");
  cmd->add_option("--set", args->scenario.sets,
                  "Set one scenario key for every run, as a scenario file would (repeatable): --set "
                  "robots.speed_mps=0.08")
      ->type_name("KEY=VALUE");
  cmd->add_option("--seed", args->scenario.seed, "Base seed; each run's seed is derived from it")->type_name("S");
  cmd->add_option("--out", args->out_dir, "Output directory (default results/; a shard's results/shard-K-of-N)")
      ->type_name("DIR");
  cmd->add_option("--shard", args->shard,
                  "Run only shard K of N of the runs (a job array's task), into a journal of its own that a rerun "
                  "resumes; stigmergy merge writes the results once all N are done")
      ->type_name("K/N");
  cmd->add_flag("--resume", args->resume, "Continue an interrupted sweep from DIR/.journal.jsonl");
  cmd->add_flag("--check-invariants,!--no-check-invariants", args->check_invariants,
                "Check the world after every step of every run (pucks conserved, robots inside and apart, values "
                "finite); a violation stops the sweep with the step, robot and values (default: on in Debug builds)");
  cmd->add_flag("!--no-figures", args->figures,
                "Skip the figures and report.html (which need gnuplot); redraw them later with stigmergy plot DIR");
  return [args] { return reproduce_command(*args); };
}

}  // namespace stigmergy::cli
