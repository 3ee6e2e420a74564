// stigmergy bench: simulated robot-seconds per wall-clock second (SPEC 8) on --threads threads, median of
// repeats.
#include <algorithm>
#include <cstdio>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/experiment.hpp"

namespace stigmergy::cli {

namespace {

struct BenchArgs {
  ScenarioOptions scenario;
  double sim_seconds = 600.0;
  int repeats = 5;
  bool scale = false;
  int threads = 1;
};

int bench(const BenchArgs& args) {
  if (!(args.sim_seconds > 0 && args.sim_seconds <= 1e7))
    throw InputError(Problem{"--sim-seconds", "", fmt::format("{}", args.sim_seconds), "must be in (0, 1e7]"});
  if (args.repeats < 1 || args.repeats > 1000)
    throw InputError(Problem{"--repeats", "", fmt::format("{}", args.repeats), "must be in [1, 1000]"});
  check_threads(args.threads);
  Scenario s;
  if (args.scale) {
    // Validate the base scenario as given, then scale it: 200 robots do not fit the paper's arena.
    ScenarioOptions base_options = args.scenario;
    base_options.robots.reset();
    const Scenario base = base_options.build();
    s = scale_to_robots(base, args.scenario.robots.value_or(base.robots.count));
    validate(s);
  } else {
    s = args.scenario.build();
  }
  std::vector<double> speeds;
  for (int k = 0; k < args.repeats; ++k) speeds.push_back(measure_speed(s, args.sim_seconds, static_cast<std::uint64_t>(k), args.threads));
  std::vector<double> sorted = speeds;
  std::sort(sorted.begin(), sorted.end());
  const std::size_t n = sorted.size();
  const double median = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  nlohmann::ordered_json j;
  j["robot_seconds_per_second"] = std::round(median);
  j["controller"] = s.controller;
  j["robots"] = s.robots.count;
  j["pucks"] = s.pucks.count;
  j["threads"] = args.threads;
  j["arena_m"] = {s.arena.width_m, s.arena.height_m};
  j["sim_seconds"] = args.sim_seconds;
  j["repeats"] = args.repeats;
  j["all_runs"] = speeds;
  j["build_type"] = STIGMERGY_BUILD_TYPE;
  fmt::print("{}\n", j.dump());
  return 0;
}

}  // namespace

Action add_bench_command(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* cmd = app.add_subcommand("bench", "Measure simulated robot-seconds per wall-clock second");
  args->scenario.add_to(*cmd, false);
  cmd->add_option("--sim-seconds", args->sim_seconds, "Simulated seconds per repeat")->type_name("S");
  cmd->add_option("--repeats", args->repeats, "Repeats; the median is reported")->type_name("K");
  cmd->add_flag("--scale", args->scale, "Scale arena area and puck count with the robots (paper densities)");
  add_threads_option(*cmd, args->threads);
  return [args] { return bench(*args); };
}

}  // namespace stigmergy::cli
