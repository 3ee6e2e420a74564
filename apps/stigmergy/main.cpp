// stigmergy: a simulator of robots that gather pucks by stigmergy (Tsankova et al. 2005).
// Exit status: 0 success, 2 bad input (files, options), 1 internal error or a lost MPI rank.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <exception>
#include <thread>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "commands.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/mpi_job.hpp"

namespace stigmergy::cli {

namespace {
MpiJob* g_mpi_job = nullptr;
}

MpiJob* current_mpi_job() { return g_mpi_job; }

}  // namespace stigmergy::cli

namespace {

using stigmergy::MpiJob;

// Bad input: the lines, and status 2. In an MPI job of several ranks every rank ends so, without MPI_Abort:
// they agree through rank 0, which prints the lines once (MpiJob::end), then each calls MPI_Finalize.
int bad_input(MpiJob* job, const std::vector<std::string>& lines, int status) {
  if (job && job->size() > 1) job->end(status, lines);
  for (const std::string& line : lines) std::fprintf(stderr, "stigmergy: error: %s\n", line.c_str());
  std::fflush(stderr);
  return status;
}

// Prints the error lines and ends with `status`. In an MPI job of several ranks (a rank lost, an internal
// error), the whole job ends with it (MPI_Abort); a rank other than 0 lets rank 0 speak first, since every rank
// reads the same input and rank 0's abort then ends it before it repeats the same lines.
int fail(MpiJob* job, const std::vector<std::string>& lines, int status) {
  const bool several = job && job->size() > 1;
  if (several && job->rank() != 0) std::this_thread::sleep_for(std::chrono::seconds(1));
  const std::string who = several && job->rank() != 0 ? fmt::format("rank {}: ", job->rank()) : std::string();
  for (const std::string& line : lines) std::fprintf(stderr, "stigmergy: error: %s%s\n", who.c_str(), line.c_str());
  std::fflush(stderr);
  if (several) job->abort(status);
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace stigmergy;
  CLI::App app{"stigmergy: swarms of two-wheeled robots that gather pucks into one pile by stigmergy,\n"
               "after Tsankova, Georgieva, Zezulka and Bradac (2005)."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "stigmergy 0.1.0");
  std::vector<std::pair<CLI::App*, cli::Action>> commands;
  const cli::Action run = cli::add_run_command(app);
  const cli::Action bench = cli::add_bench_command(app);
  const cli::Action reproduce = cli::add_reproduce_command(app);
  const cli::Action plot = cli::add_plot_command(app);
  const cli::Action sweep = cli::add_sweep_command(app);
  const cli::Action merge = cli::add_merge_command(app);
  const cli::Action calibrate = cli::add_calibrate_command(app);
  const cli::Action view = cli::add_view_command(app, argc, argv);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "stigmergy: error: %s (see stigmergy --help)\n", e.what());
    return 2;
  }
  // MPI only for the commands that use it, and only when a launcher started us: nothing of MPI is loaded
  // otherwise (mpi_job.hpp).
  const bool across_ranks =
      app.got_subcommand("sweep") || app.got_subcommand("reproduce") || app.got_subcommand("calibrate");
  const MpiLaunch launch = detect_mpi_launch();
  std::unique_ptr<MpiJob> job;
  try {
    if (launch.launched && across_ranks) {
      job = join_mpi_job(launch);
      cli::g_mpi_job = job.get();
    } else if (launch.launched && (launch.size > 1 || launch.rank > 0)) {
      // Each rank would do the same work into the same files: refuse, from rank 0 alone.
      if (launch.rank <= 0)
        std::fprintf(stderr,
                     "stigmergy: error: %s: started as one of %d MPI processes (%s), but only sweep, reproduce and "
                     "calibrate run across MPI ranks: start it without mpirun or srun\n",
                     app.get_subcommands().front()->get_name().c_str(), launch.size, launch.variable.c_str());
      return 2;
    }
  } catch (const InputError& e) {
    std::vector<std::string> lines;
    for (const Problem& p : e.problems()) lines.push_back(p.line());
    return fail(nullptr, lines, 2);
  } catch (const std::exception& e) {
    return fail(nullptr, {e.what()}, 1);
  }
  try {
    if (app.got_subcommand("run")) return run();
    if (app.got_subcommand("bench")) return bench();
    if (app.got_subcommand("reproduce")) return reproduce();
    if (app.got_subcommand("plot")) return plot();
    if (app.got_subcommand("sweep")) return sweep();
    if (app.got_subcommand("merge")) return merge();
    if (app.got_subcommand("calibrate")) return calibrate();
    if (app.got_subcommand("view")) return view();
    return 2;
  } catch (const InputError& e) {
    std::vector<std::string> lines;
    for (const Problem& p : e.problems()) lines.push_back(p.line());
    return bad_input(job.get(), lines, 2);
  } catch (const JobEnded& e) {
    return bad_input(job.get(), {}, e.status());
  } catch (const RankLost& e) {
    return fail(job.get(), {e.what()}, 1);
  } catch (const std::exception& e) {
    const bool several = job && job->size() > 1;
    if (several && job->rank() != 0) std::this_thread::sleep_for(std::chrono::seconds(1));
    std::fprintf(stderr, "stigmergy: internal error: %s%s\n",
                 several && job->rank() != 0 ? fmt::format("rank {}: ", job->rank()).c_str() : "", e.what());
    std::fflush(stderr);
    if (several) job->abort(1);
    return 1;
  }
}
