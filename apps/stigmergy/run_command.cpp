// stigmergy run: one seeded run, a one-line summary, and with --out its files.
#include <chrono>
#include <cstdio>
#include <filesystem>

#include <fmt/format.h>

#include "commands.hpp"
#include "stigmergy/experiment.hpp"
#include "stigmergy/outputs.hpp"

namespace stigmergy::cli {

namespace {

struct RunArgs {
  ScenarioOptions scenario;
  std::string out_dir;
};

int run(const RunArgs& args) {
  const Scenario s = args.scenario.build();  // all input checked before anything is written
  if (!args.out_dir.empty()) prepare_output_dir(args.out_dir);

  std::string pucks;
  RunOptions options;
  if (!args.out_dir.empty()) {
    pucks = kPucksCsvHeader;
    options.on_record = [&](const World& w, const MinuteRecord& r) { append_pucks_csv(pucks, w, r.minute); };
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
    const fs::path dir(args.out_dir);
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
  }
  return 0;
}

}  // namespace

Action add_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand("run", "Run one seeded experiment and print its summary");
  args->scenario.add_to(*cmd);
  cmd->add_option("--out", args->out_dir, "Write minutes.csv, pucks.csv and run.json into this directory")
      ->type_name("DIR");
  return [args] { return run(*args); };
}

}  // namespace stigmergy::cli
