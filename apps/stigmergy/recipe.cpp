#include "recipe.hpp"

#include <sched.h>

#include <algorithm>
#include <filesystem>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "stigmergy/error.hpp"
#include "stigmergy/reproduce.hpp"

namespace stigmergy::cli {

namespace {

constexpr int kMaxReplicates = 100000;

std::string working_directory() {
  std::error_code ec;
  const std::filesystem::path cwd = std::filesystem::current_path(ec);
  return ec ? std::string() : cwd.string();
}

}  // namespace

Experiment build_experiment(const SweepRecipe& r) {
  Experiment e = load_experiment(r.file);  // all input checked before anything is written
  if (r.replicates) {
    if (*r.replicates < 1 || *r.replicates > kMaxReplicates)
      throw InputError(Problem{"--replicates", "", fmt::format("{}", *r.replicates),
                               fmt::format("must be in [1, {}]", kMaxReplicates)});
    e.replicates = *r.replicates;
  }
  if (r.max_minutes) {
    if (*r.max_minutes < 1)
      throw InputError(Problem{"--max-minutes", "", fmt::format("{}", *r.max_minutes), "must be at least 1"});
    e.scenario.measure.max_minutes = *r.max_minutes;
  }
  return e;
}

Experiment build_experiment(const ReproduceRecipe& r) {
  ReproduceOptions o;
  // The design sets the controller of every run: the file's own controller must not fail validation.
  ScenarioOptions scenario = r.scenario;
  scenario.controller = std::string(kReproduceControllers[0]);
  o.base = scenario.build();
  o.runs = r.runs;
  return reproduce_experiment(o);
}

std::string recipe_json(const SweepRecipe& r) {
  nlohmann::ordered_json j;
  j["command"] = "sweep";
  j["cwd"] = working_directory();
  j["file"] = r.file;
  if (r.replicates) j["replicates"] = *r.replicates;
  if (r.max_minutes) j["max_minutes"] = *r.max_minutes;
  return j.dump();
}

std::string recipe_json(const ReproduceRecipe& r) {
  nlohmann::ordered_json j;
  j["command"] = "reproduce";
  j["cwd"] = working_directory();
  j["runs"] = r.runs;
  const ScenarioOptions& s = r.scenario;
  if (!s.scenario_file.empty()) j["scenario"] = s.scenario_file;
  if (!s.network_file.empty()) j["network"] = s.network_file;
  if (!s.sets.empty()) j["set"] = s.sets;
  if (s.seed) j["seed"] = *s.seed;
  if (s.max_minutes) j["max_minutes"] = *s.max_minutes;
  return j.dump();
}

Experiment experiment_from_recipe(const std::string& text, const std::string& where, std::string& command) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
    command = j.at("command").get<std::string>();
    if (command != "sweep" && command != "reproduce") throw std::runtime_error("command " + command);
    // Its numbers whole (get<int> of a float past int is undefined behaviour); one past its type wraps, and
    // the experiment made from it is then not the journal's (its fingerprint or a check says so).
    for (const char* key : {"replicates", "max_minutes", "runs", "seed"})
      if (j.contains(key) && !j.at(key).is_number_integer())
        throw std::runtime_error(fmt::format("{} = {}: not a whole number", key, j.at(key).dump()));
  } catch (const std::exception& e) {
    throw InputError(Problem{where, "recipe", "", fmt::format("cannot be read ({})", e.what())});
  }
  try {
    if (command == "sweep") {
      SweepRecipe r;
      r.file = j.at("file").get<std::string>();
      if (j.contains("replicates")) r.replicates = j.at("replicates").get<int>();
      if (j.contains("max_minutes")) r.max_minutes = j.at("max_minutes").get<int>();
      return build_experiment(r);
    }
    ReproduceRecipe r;
    r.runs = j.at("runs").get<int>();
    r.scenario.scenario_file = j.value("scenario", std::string());
    r.scenario.network_file = j.value("network", std::string());
    if (j.contains("set")) r.scenario.sets = j.at("set").get<std::vector<std::string>>();
    if (j.contains("seed")) r.scenario.seed = j.at("seed").get<std::uint64_t>();
    if (j.contains("max_minutes")) r.scenario.max_minutes = j.at("max_minutes").get<int>();
    return build_experiment(r);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(Problem{where, "recipe", "", fmt::format("cannot be read ({})", e.what())});
  }
}

std::string recipe_inputs(const std::string& json) {
  try {
    const nlohmann::json j = nlohmann::json::parse(json);
    const std::string in = j.value("cwd", std::string());
    const std::string dir = in.empty() ? std::string() : " in " + in;
    if (j.value("command", std::string()) == "sweep")
      return fmt::format("the experiment file {}{}", j.at("file").get<std::string>(), dir);
    const std::string scenario = j.value("scenario", std::string());
    return scenario.empty() ? "reproduce's built-in paper scenario"
                            : fmt::format("reproduce of the scenario file {}{}", scenario, dir);
  } catch (const std::exception&) {
    return "";
  }
}

InRecipeDirectory::InRecipeDirectory(const std::string& json, const std::string& where) {
  std::string dir;
  try {
    dir = nlohmann::json::parse(json).value("cwd", std::string());
  } catch (const std::exception& e) {
    throw InputError(Problem{where, "recipe", "", fmt::format("cannot be read ({})", e.what())});
  }
  std::error_code ec;
  before_ = std::filesystem::current_path(ec).string();
  if (dir.empty()) return;
  std::filesystem::current_path(dir, ec);
  if (ec)
    throw InputError(Problem{where, "recipe.cwd", dir,
                             fmt::format("the shards ran in this directory, which cannot be entered here ({}): run "
                                         "merge where the shards ran",
                                         ec.message())});
  moved_ = true;
}

InRecipeDirectory::~InRecipeDirectory() {
  std::error_code ec;
  if (moved_) std::filesystem::current_path(before_, ec);
}

int usable_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

}  // namespace stigmergy::cli
