// What `sweep` and `reproduce` share of their options, and what they do with them: how the runs are spread
// (--jobs, --threads, --shard, MPI), where the files go (--out, --resume, --force), what is checked and drawn
// (--check-invariants, --no-figures). Each command adds its own options and makes its experiment; this runs it.
#pragma once

#include <functional>
#include <string>

#include <CLI/CLI.hpp>

#include "recipe.hpp"
#include "stigmergy/invariants.hpp"
#include "stigmergy/sweep.hpp"

namespace stigmergy::cli {

struct SweepCommandOptions {
  int jobs = usable_cpus();
  int threads = 1;
  std::string out_dir;
  std::string shard;
  bool resume = false;
  bool force = false;
  bool check_invariants = kInvariantsByDefault;
  bool figures = true;

  // --jobs, --threads, --out (`out_help`: what the directory is by default), --shard, --resume, --force,
  // --check-invariants, --no-figures.
  void add_to(CLI::App& cmd, const std::string& out_help);

  // Runs experiment `e` as the command `what` ("sweep", "reproduce") with these options, and returns its exit
  // status (run_sweep_with_progress). The output directory is --out, or `default_out` (a shard's
  // `default_out`/shard-K-of-N); a shard keeps `recipe()` in its journal for merge. Gnuplot is required before
  // any run when this process is to draw the figures, which follow from the files as `stigmergy plot` draws them.
  int run(Experiment e, const std::function<std::string()>& recipe, const std::string& default_out,
          const std::string& what) const;
};

// --no-figures (sweep, reproduce, merge): clears `figures`.
void add_no_figures_flag(CLI::App& cmd, bool& figures);
// The figures and report.html of an output directory once its files are written, as `stigmergy plot DIR`
// draws them; gnuplot is required at once (a missing one fails before hours of runs, not after).
std::function<void(const std::string&)> draw_figures_when_written();

}  // namespace stigmergy::cli
