// stigmergy: a simulator of robots that gather pucks by stigmergy (Tsankova et al. 2005).
// Exit status: 0 success, 2 bad input (files, options), 1 internal error.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "commands.hpp"
#include "stigmergy/error.hpp"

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
  try {
    if (app.got_subcommand("run")) return run();
    if (app.got_subcommand("bench")) return bench();
    if (app.got_subcommand("reproduce")) return reproduce();
    if (app.got_subcommand("plot")) return plot();
    if (app.got_subcommand("sweep")) return sweep();
    if (app.got_subcommand("view")) return view();
    return 2;
  } catch (const InputError& e) {
    for (const Problem& p : e.problems()) std::fprintf(stderr, "stigmergy: error: %s\n", p.line().c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stigmergy: internal error: %s\n", e.what());
    return 1;
  }
}
