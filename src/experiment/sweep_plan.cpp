#include "experiment/sweep_plan.hpp"

#include <charconv>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "report/reproduce_report.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/outputs.hpp"

namespace stigmergy {

namespace {

constexpr int kMaxShards = 100000;

// Every point's effective scenario, validated: a combination of values that no single factor's check could
// refuse (robots that cannot fit a smaller arena, say) names the point.
std::vector<Scenario> point_scenarios(const Experiment& e, const Design& d) {
  std::vector<Scenario> out;
  out.reserve(d.points.size());
  for (const DesignPoint& p : d.points) {
    try {
      out.push_back(point_scenario(e, p));
    } catch (const InputError& error) {
      std::vector<Problem> named = error.problems();
      std::vector<std::string> values;
      for (std::size_t k = 0; k < p.values.size(); ++k)
        values.push_back(fmt::format("{} = {}", e.factors[k].key, to_string(p.values[k])));
      for (Problem& problem : named)
        problem.allowed += fmt::format(" (design point {}: {})", p.index, fmt::join(values, ", "));
      throw InputError(named);
    }
  }
  return out;
}

// What ties a journal to its experiment: every point's values and scenario (without file names, so that the
// same files by another path still match), the seed rule and base seed, the replicates and the cap.
std::string fingerprint(const Experiment& e, const Design& d, const std::vector<Scenario>& scenarios) {
  nlohmann::ordered_json j;
  j["seed_rule"] = e.seed_rule == SeedRule::kCommon ? "common" : "reproduce";
  j["seed"] = e.scenario.seed;
  j["replicates"] = e.replicates;
  j["max_minutes"] = e.scenario.measure.max_minutes;
  auto& points = j["points"] = nlohmann::ordered_json::array();
  for (const DesignPoint& p : d.points) {
    nlohmann::ordered_json point;
    for (std::size_t k = 0; k < p.values.size(); ++k) point["values"][e.factors[k].key] = to_string(p.values[k]);
    Scenario s = scenarios[p.index];
    nlohmann::ordered_json sj = to_json(s);
    sj.erase("source");
    sj.erase("name");
    sj["network"] = to_json(s.network);  // whatever the controller, so that a network factor always counts
    sj["network"].erase("source");
    point["scenario"] = std::move(sj);
    points.push_back(std::move(point));
  }
  return fmt::format("{:016x}", fnv1a(j.dump()));
}

}  // namespace

SweepPlan make_plan(const Experiment& e) {
  SweepPlan plan;
  plan.design = make_design(e);
  plan.scenarios = point_scenarios(e, plan.design);
  plan.points = static_cast<int>(plan.design.points.size());
  plan.replicates = e.replicates;
  plan.seeds.resize(plan.points);
  for (int p = 0; p < plan.points; ++p)
    for (int r = 0; r < e.replicates; ++r) plan.seeds[p].push_back(run_seed(e, plan.scenarios[p], r));
  plan.fingerprint = fingerprint(e, plan.design, plan.scenarios);
  return plan;
}

std::string experiment_fingerprint(const Experiment& e) { return make_plan(e).fingerprint; }

JournalHeader journal_header(const Experiment& e, const SweepPlan& plan, const Shard& shard, const std::string& recipe) {
  JournalHeader h;
  h.experiment = e.name;
  h.fingerprint = plan.fingerprint;
  h.points = plan.points;
  h.replicates = e.replicates;
  h.seed = e.scenario.seed;
  h.max_minutes = e.scenario.measure.max_minutes;
  if (shard.count > 0) {
    h.shard = shard.index;
    h.shards = shard.count;
    h.recipe = recipe;
  }
  return h;
}

std::vector<RunTask> shard_tasks(const SweepPlan& plan, const Shard& shard, const std::vector<std::vector<bool>>& done) {
  std::vector<RunTask> tasks;
  for (int r = 0; r < plan.replicates; ++r)
    for (int p = 0; p < plan.points; ++p)
      if (!done[p][r] && in_shard(plan, shard, p, r)) tasks.push_back({p, r, nullptr, 0});
  return tasks;
}

std::string to_string(const Shard& shard) { return fmt::format("{}/{}", shard.index, shard.count); }

Shard parse_shard(const std::string& text) {
  auto bad = [&](const std::string& why) { return InputError(Problem{"--shard", "", text, why}); };
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) throw bad("must be K/N, shard K of N (e.g. 2/8)");
  auto number = [&](std::string_view digits, int& out) {
    const char* end = digits.data() + digits.size();
    const auto [ptr, ec] = std::from_chars(digits.data(), end, out);
    return !digits.empty() && ec == std::errc() && ptr == end;
  };
  Shard s;
  const std::string_view all(text);
  if (!number(all.substr(0, slash), s.index) || !number(all.substr(slash + 1), s.count))
    throw bad("must be K/N with whole numbers K and N (e.g. 2/8)");
  if (s.count < 1 || s.count > kMaxShards) throw bad(fmt::format("N must be in [1, {}]", kMaxShards));
  if (s.index < 1 || s.index > s.count) throw bad(fmt::format("K must be in [1, N] = [1, {}]", s.count));
  return s;
}

}  // namespace stigmergy
