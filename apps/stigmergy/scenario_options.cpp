#include <fmt/format.h>

#include "commands.hpp"
#include "stigmergy/controller.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/world.hpp"

namespace stigmergy::cli {

void ScenarioOptions::add_to(CLI::App& app, bool with_seed_and_cap) {
  app.add_option("--scenario", scenario_file, "Scenario file (TOML); default: the paper's scenario")
      ->type_name("FILE");
  app.add_option("--controller", controller, "Controller: random, rules or immune (overrides the file)")
      ->type_name("NAME");
  app.add_option("--robots", robots, "Number of robots (overrides the file)")->type_name("N");
  app.add_option("--network", network_file, "Immune network file (TOML) for --controller immune")
      ->type_name("FILE");
  app.add_option("--set", sets,
                 "Set one scenario key, as a scenario file would (repeatable): --set robots.speed_mps=0.08, "
                 "--set network.alpha=1.5; applied over the file and --network, before the other options")
      ->type_name("KEY=VALUE");
  if (with_seed_and_cap) {
    // CLI11 would read "-1" into the unsigned seed as 2^64 - 1 without a word: refuse it by its sign.
    app.add_option("--seed", seed, "Base seed of every random draw (overrides the file)")
        ->type_name("S")
        ->check([](const std::string& v) {
          return v.find('-') == std::string::npos ? std::string() : fmt::format("{}: must be a non-negative integer", v);
        });
    app.add_option("--max-minutes", max_minutes, "Cap on simulated minutes; a run reaching it is censored")
        ->type_name("M");
  }
}

void add_threads_option(CLI::App& app, int& threads) {
  app.add_option("--threads", threads,
                 fmt::format("Threads each step is spread over, 1 to {} (default 1); the results are the same bits "
                             "for any number",
                             kMaxThreads))
      ->type_name("T");
}

void add_jobs_option(CLI::App& app, int& jobs) {
  app.add_option("--jobs", jobs,
                 "Runs in parallel in this process, one worker thread each (default: the cores it may use); results "
                 "do not depend on it")
      ->type_name("J");
}

void check_threads(int threads) {
  if (threads < 1 || threads > kMaxThreads)
    throw InputError(Problem{"--threads", "", fmt::format("{}", threads), fmt::format("must be in [1, {}]", kMaxThreads)});
}

Scenario ScenarioOptions::build() const {
  Scenario s = scenario_file.empty() ? paper_scenario() : load_scenario(scenario_file);
  // The network file before --set, so that --set network.alpha=... applies to it.
  if (!network_file.empty()) s.network = load_network(network_file);
  if (!sets.empty()) {
    std::vector<KeyOverride> overrides;
    for (const std::string& set : sets) {
      const std::size_t eq = set.find('=');
      if (eq == std::string::npos || eq == 0)
        throw InputError(Problem{"--set", "", set, "must be KEY=VALUE, e.g. robots.speed_mps=0.08"});
      overrides.push_back({set.substr(0, eq), parse_key_value(set.substr(eq + 1))});
    }
    s = override_scenario(s, overrides, "--set");
  }
  if (controller) {
    s.controller = *controller;
    if (!is_controller(s.controller))
      throw InputError(Problem{"--controller", "", s.controller,
                               fmt::format("one of {}", fmt::join(controller_names(), ", "))});
  }
  if (robots) s.robots.count = *robots;
  if (seed) s.seed = *seed;
  if (max_minutes) s.measure.max_minutes = *max_minutes;
  // Overrides are named by their option when they are at fault.
  try {
    validate(s);
  } catch (const InputError& e) {
    std::vector<Problem> problems = e.problems();
    for (Problem& p : problems) {
      if (p.key == "robots.count" && robots) p.where = "--robots";
      if (p.key == "measure.max_minutes" && max_minutes) p.where = "--max-minutes";
    }
    throw InputError(problems);
  }
  return s;
}

}  // namespace stigmergy::cli
