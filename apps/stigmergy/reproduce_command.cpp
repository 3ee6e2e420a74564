// stigmergy reproduce: the paper's comparison (every controller with 1 and 2 robots, many seeded runs), the
// experiment data/experiments/paper.toml run by the sweep engine, with reproduce's options.
#include <fmt/format.h>

#include "commands.hpp"
#include "recipe.hpp"
#include "stigmergy/reproduce.hpp"
#include "sweep_options.hpp"

namespace stigmergy::cli {

namespace {

struct ReproduceArgs {
  ScenarioOptions scenario;
  int runs = kReproduceDefaultRuns;
  SweepCommandOptions sweep;
};

int reproduce_command(const ReproduceArgs& args) {
  const ReproduceRecipe recipe{args.scenario, args.runs};
  Experiment e = build_experiment(recipe);  // all input checked before anything is written
  return args.sweep.run(std::move(e), [&] { return recipe_json(recipe); }, "results", "reproduce");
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
  args->sweep.add_to(*cmd, "Output directory (default results/; a shard's results/shard-K-of-N)");
  return [args] { return reproduce_command(*args); };
}

}  // namespace stigmergy::cli
