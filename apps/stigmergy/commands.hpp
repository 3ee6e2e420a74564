// The subcommands of the command line, one file each; main.cpp only wires them.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "stigmergy/mpi_job.hpp"
#include "stigmergy/scenario.hpp"

namespace stigmergy::cli {

using Action = std::function<int()>;

Action add_run_command(CLI::App& app);
Action add_bench_command(CLI::App& app);
Action add_reproduce_command(CLI::App& app);
Action add_plot_command(CLI::App& app);
Action add_sweep_command(CLI::App& app);
Action add_merge_command(CLI::App& app);
Action add_calibrate_command(CLI::App& app);

// The MPI job this process is a rank of, for sweep, reproduce and calibrate under mpirun or srun (main.cpp joins it
// before the command runs); null otherwise.
MpiJob* current_mpi_job();
// argv: the command line as typed, handed on to stigmergy-view.
Action add_view_command(CLI::App& app, int argc, char** argv);

// --threads T (run, bench): the threads each step is spread over; checked by check_threads (bad input:
// outside [1, kMaxThreads]).
void add_threads_option(CLI::App& app, int& threads);
// --jobs J (reproduce, sweep, calibrate): runs at once in this process, one worker thread each.
void add_jobs_option(CLI::App& app, int& jobs);
void check_threads(int threads);

// Options that shape a scenario, shared by the subcommands: the file first, then the overrides.
struct ScenarioOptions {
  std::string scenario_file;
  std::optional<std::string> controller;
  std::optional<int> robots;
  std::optional<std::uint64_t> seed;
  std::optional<int> max_minutes;
  std::string network_file;
  std::vector<std::string> sets;  // --set KEY=VALUE, applied after the file, before the other overrides

  void add_to(CLI::App& app, bool with_seed_and_cap = true);
  // Loads, applies the overrides, validates; throws InputError naming the option or key at fault.
  Scenario build() const;
};

}  // namespace stigmergy::cli
