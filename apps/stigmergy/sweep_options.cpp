#include "sweep_options.hpp"

#include <filesystem>
#include <utility>

#include <fmt/format.h>

#include "commands.hpp"
#include "stigmergy/render.hpp"
#include "sweep_progress.hpp"

namespace stigmergy::cli {

void SweepCommandOptions::add_to(CLI::App& cmd, const std::string& out_help) {
  add_jobs_option(cmd, jobs);
  add_threads_option(cmd, threads);  // per run: --jobs x --threads threads in all
  cmd.add_option("--out", out_dir, out_help)->type_name("DIR");
  cmd.add_option("--shard", shard,
                 "Run only shard K of N of the runs (a job array's task), into a journal of its own that a rerun "
                 "resumes; stigmergy merge writes the results once all N are done")
      ->type_name("K/N");
  cmd.add_flag("--resume", resume, "Continue an interrupted sweep from DIR/.journal.jsonl");
  cmd.add_flag("--force", force,
               "Replace another experiment's results in DIR (refused otherwise): its files are removed first");
  cmd.add_flag("--check-invariants,!--no-check-invariants", check_invariants,
               "Check the world after every step of every run (pucks conserved, robots inside and apart, values "
               "finite); a violation stops the sweep with the step, robot and values (default: on in Debug builds)");
  add_no_figures_flag(cmd, figures);
}

void add_no_figures_flag(CLI::App& cmd, bool& figures) {
  cmd.add_flag("!--no-figures", figures,
               "Skip the figures and report.html (which need gnuplot); redraw them later with stigmergy plot DIR");
}

std::function<void(const std::string&)> draw_figures_when_written() {
  require_gnuplot();
  return [](const std::string& dir) { plot_output_dir(dir, PlotOptions{}); };
}

int SweepCommandOptions::run(Experiment e, const std::function<std::string()>& recipe, const std::string& default_out,
                             const std::string& what) const {
  SweepOptions s;
  s.shard = shard.empty() ? Shard{} : parse_shard(shard);
  s.mpi = current_mpi_job();
  // Only rank 0 of a sweep on one machine or under MPI writes the result files; a shard writes its journal.
  const bool writes_files = (!s.mpi || s.mpi->rank() == 0) && s.shard.count == 0;
  if (figures && writes_files) s.on_files = draw_figures_when_written();
  s.experiment = std::move(e);
  s.jobs = jobs;
  s.threads = threads;
  if (s.shard.count > 0) s.recipe = recipe();
  s.out_dir = !out_dir.empty()      ? out_dir
              : s.shard.count > 0 ? (std::filesystem::path(default_out) /
                                     fmt::format("shard-{}-of-{}", s.shard.index, s.shard.count))
                                        .string()
                                  : default_out;
  s.resume = resume;
  s.force = force;
  s.check_invariants = check_invariants;
  return run_sweep_with_progress(std::move(s), what);
}

}  // namespace stigmergy::cli
