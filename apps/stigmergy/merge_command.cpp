// stigmergy merge: the shards of a job array (sweep --shard K/N, reproduce --shard K/N) into the results of the
// whole sweep, byte-identical to the sweep on one machine. The experiment is made again from the recipe in the
// first shard's journal, in the directory where the shards ran; every shard is checked against it.
#include <cstdio>
#include <filesystem>

#include <fmt/format.h>

#include "commands.hpp"
#include "recipe.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/sweep.hpp"
#include "sweep_options.hpp"

namespace stigmergy::cli {

namespace {

constexpr const char* kAbout =
    "Merge the shards of a sweep or reproduce run with --shard K/N (a job array) into the results of the whole "
    "sweep, the same bytes as on one machine; refuses shards missing, given twice or of another experiment";

struct MergeArgs {
  std::vector<std::string> dirs;
  std::string out_dir;
  bool figures = true;
};

int merge_command(const MergeArgs& args) {
  namespace fs = std::filesystem;
  const std::string where = (fs::path(args.dirs.front()) / kSweepJournal).string();
  const std::string recipe = shard_recipe(args.dirs.front());
  // The directories made absolute, since the experiment (and its plan) is made where the shards ran.
  MergeOptions o;
  o.made_from = recipe_inputs(recipe);
  std::error_code ec;
  for (const std::string& d : args.dirs) o.shard_dirs.push_back(fs::absolute(d, ec).string());
  o.out_dir = fs::absolute(args.out_dir, ec).string();
  if (args.figures) o.on_files = draw_figures_when_written();
  std::string command;
  SweepOutcome outcome;
  {
    const InRecipeDirectory in(recipe, where);
    o.experiment = experiment_from_recipe(recipe, where, command);
    outcome = merge_shards(o);
  }
  fmt::print("merge: {} shards of \"{}\" ({}), {} runs ({} points x {} replicates); results in {}\n",
             outcome.shard.count, o.experiment.name, command, outcome.total_runs, outcome.points,
             o.experiment.replicates, args.out_dir);
  return 0;
}

}  // namespace

Action add_merge_command(CLI::App& app) {
  auto args = std::make_shared<MergeArgs>();
  CLI::App* cmd = app.add_subcommand("merge", kAbout);
  cmd->add_option("DIR", args->dirs, "The shards' output directories, each holding its .journal.jsonl")
      ->required()
      ->type_name("DIR...");
  cmd->add_option("--out", args->out_dir, "Output directory for the merged results")->required()->type_name("DIR");
  add_no_figures_flag(*cmd, args->figures);
  return [args] { return merge_command(*args); };
}

}  // namespace stigmergy::cli
