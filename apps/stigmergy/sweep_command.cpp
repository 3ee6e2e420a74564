// stigmergy sweep: an experiment file of one's own (a design over any scenario keys, seeded replicates), with
// the guarantees of reproduce: byte-identical files for any --jobs, a journal and --resume, staged outputs,
// a progress bar and clean stops.
#include <filesystem>
#include <optional>

#include "commands.hpp"
#include "recipe.hpp"
#include "stigmergy/sweep.hpp"
#include "sweep_options.hpp"

namespace stigmergy::cli {

namespace {

struct SweepArgs {
  std::string file;
  std::optional<int> replicates;
  std::optional<int> max_minutes;
  SweepCommandOptions sweep;
};

int sweep_command(const SweepArgs& args) {
  const SweepRecipe recipe{args.file, args.replicates, args.max_minutes};
  Experiment e = build_experiment(recipe);  // all input checked before anything is written
  const std::string out = (std::filesystem::path("results") / e.name).string();
  return args.sweep.run(std::move(e), [&] { return recipe_json(recipe); }, out, "sweep");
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
  args->sweep.add_to(
      *cmd, "Output directory (default results/NAME, NAME the experiment's; a shard's results/NAME/shard-K-of-N)");
  cmd->add_option("--replicates", args->replicates, "Seeded runs per design point (overrides the file)")
      ->type_name("N");
  cmd->add_option("--max-minutes", args->max_minutes,
                  "Cap on simulated minutes (overrides the file); a run reaching it is right-censored")
      ->type_name("M");
  return [args] { return sweep_command(*args); };
}

}  // namespace stigmergy::cli
