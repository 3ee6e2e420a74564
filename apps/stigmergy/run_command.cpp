// stigmergy run: one seeded run, a one-line summary, and with --out its files.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>

#include <fmt/format.h>

#include "commands.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/experiment.hpp"
#include "stigmergy/invariants.hpp"
#include "stigmergy/network_trace.hpp"
#include "stigmergy/outputs.hpp"
#include "stigmergy/staged_output.hpp"
#include "run_pictures.hpp"

namespace stigmergy::cli {

namespace {

struct RunArgs {
  ScenarioOptions scenario;
  std::string out_dir;
  bool check_invariants = kInvariantsByDefault;
  std::string trace_file;
  PictureOptions pictures;
};

int run(const RunArgs& args) {
  const Scenario s = args.scenario.build();  // all input checked before anything is written
  if (!args.trace_file.empty() && !observe_network(*make_controller(s), {}))
    throw InputError(Problem{"--trace", "", args.trace_file,
                             fmt::format("needs a controller with an immune network (--controller immune), not {}",
                                         s.controller)});
  if (!args.trace_file.empty()) {
    const std::filesystem::path parent = std::filesystem::path(args.trace_file).parent_path();
    if (!parent.empty() && !std::filesystem::is_directory(parent))
      throw InputError(Problem{"--trace", "", args.trace_file, "its directory does not exist"});
  }
  RunPictures pictures(args.pictures, s, args.out_dir);  // checks its options
  // Every file of --out is written into a staging directory and moved into place only when all are written.
  std::optional<StagedOutput> staged;
  if (!args.out_dir.empty()) staged.emplace(args.out_dir);

  std::string pucks;
  RunOptions options;
  options.check_invariants = args.check_invariants;
  if (!args.out_dir.empty()) {
    pucks = kPucksCsvHeader;
    options.on_record = [&](const World& w, const MinuteRecord& r) { append_pucks_csv(pucks, w, r.minute); };
  }
  pictures.attach(options);
  // --trace: every robot's network updates are recorded in memory and written once, after the run.
  std::string trace;
  if (!args.trace_file.empty()) {
    trace = network_trace_header(static_cast<int>(s.network.antibodies.size()));
    options.on_start = [&trace](World& w) {
      for (int i = 0; i < static_cast<int>(w.robots.size()); ++i)
        observe_network(*w.controls[i].controller,
                        [&trace, i](const NetworkUpdate& u) { append_network_trace_row(trace, i, u); });
    };
  }
  const auto start = std::chrono::steady_clock::now();
  const RunResult result = run_experiment(s, options);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const MinuteRecord& last = result.minutes.back();
  const std::string outcome = result.minutes_to_single_cluster
                                  ? fmt::format("one cluster at minute {}", *result.minutes_to_single_cluster)
                                  : fmt::format("censored at minute {}", last.minute);
  fmt::print("{} controller={} robots={} seed={}: {}; clusters={} largest={}; pickups={} drops={} "
             "contacts={}; {:.2f} s wall\n",
             s.name, s.controller, s.robots.count, s.seed, outcome, last.clusters, last.largest_cluster,
             result.counters.pickups, result.counters.drops,
             result.counters.wall_contacts + result.counters.robot_contacts, wall_s);

  if (!args.out_dir.empty()) {
    namespace fs = std::filesystem;
    const fs::path dir(staged->dir());
    nlohmann::ordered_json j;
    j["scenario"] = to_json(s);
    j["controller"] = s.controller;
    j["robots"] = s.robots.count;
    j["seed"] = s.seed;
    j["minutes_to_single_cluster"] =
        result.minutes_to_single_cluster ? nlohmann::ordered_json(*result.minutes_to_single_cluster) : nullptr;
    j["minutes_recorded"] = last.minute;
    j["final_clusters"] = last.clusters;
    j["final_largest_cluster"] = last.largest_cluster;
    j["pickups"] = result.counters.pickups;
    j["drops"] = result.counters.drops;
    j["wall_contacts"] = result.counters.wall_contacts;
    j["robot_contacts"] = result.counters.robot_contacts;
    j["steps"] = result.steps;
    write_file_atomic((dir / "minutes.csv").string(), minutes_csv(result.minutes));
    write_file_atomic((dir / "pucks.csv").string(), pucks);
    write_file_atomic((dir / "run.json").string(), j.dump(2) + "\n");
    pictures.write(result, staged->dir());
    staged->commit(is_run_picture);
  }
  if (!args.trace_file.empty()) write_file_atomic(args.trace_file, trace);
  return 0;
}

}  // namespace

Action add_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand("run", "Run one seeded experiment and print its summary");
  args->scenario.add_to(*cmd);
  cmd->add_flag("--check-invariants,!--no-check-invariants", args->check_invariants,
                "Check after every step that pucks are conserved, each has at most one holder, robots are inside "
                "the arena and apart, and every value is finite; a violation stops with exit 1 (default: on in "
                "Debug builds)");
  cmd->add_option("--out", args->out_dir,
                  "Write minutes.csv, pucks.csv, robots.csv, trajectory.csv, puck_events.csv, run.json, curves and "
                  "report.html into this directory")
      ->type_name("DIR");
  args->pictures.add_to(*cmd);
  cmd->add_option("--trace", args->trace_file,
                  "Write one CSV row per immune network update (time, robot, pose, antigens, winner, a_i) to FILE")
      ->type_name("FILE.csv");
  return [args] { return run(*args); };
}

}  // namespace stigmergy::cli
