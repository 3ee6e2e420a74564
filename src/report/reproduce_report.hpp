// The files of `stigmergy reproduce`, computed from the finished runs alone (never from timing or thread
// order), so that they are byte-identical for any number of workers and after any resume.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiment/sweep_journal.hpp"
#include "stigmergy/reproduce.hpp"
#include "stigmergy/world.hpp"

namespace stigmergy {

// One finished run of a setting: the sweep's run as the journal keeps it (its replicate is the run number),
// with the setting it belongs to.
struct ReproduceRun : SweepRun {
  std::string controller;
  int robots = 0;
};

struct SettingRuns {
  ReproduceSetting setting;
  bool ran = false;                // false: its controller is not registered
  std::vector<ReproduceRun> runs;  // by run number, all of them when ran
};

struct ReproduceFiles {
  std::string runs_csv, curves_csv, summary_csv, comparisons_csv, summary_json, claims_md;
  std::string sample_runs_csv;  // the first few runs of each setting, minute by minute, for the figures' thin lines
};

// FNV-1a, 64 bits (Fowler, Noll and Vo): a stable hash of names and of the scenario for seeds and fingerprints.
std::uint64_t fnv1a(std::string_view text);

// The scenario shared by every setting, as JSON: the base scenario with the immune network, without the
// controller and robot count that the design sets. `with_source` keeps the file names (provenance); the
// journal's fingerprint drops them so that the same scenario by another path still matches.
nlohmann::ordered_json design_scenario_json(const Scenario& base, bool with_source);

// `settings` in reproduce_design() order.
ReproduceFiles make_reproduce_files(const Scenario& base, int runs, const std::vector<SettingRuns>& settings);

// The paper's claims (SPEC 7) judged on `settings`, one row per claim and setting, as claims.md lists them.
struct ClaimResult {
  std::string id, claim, setting, figure, ci, test, verdict;
};
std::vector<ClaimResult> paper_claims(const Scenario& base, int runs, const std::vector<SettingRuns>& settings);

// Numbers in the result files: six significant digits, "inf" for an open bound, empty for none (NaN).
std::string result_number(double x);

// The verdict of a claim that a ratio exceeds `value` (brief: holds when the CI lies above, does not hold
// when it lies below, inconclusive otherwise).
enum class Verdict { kHolds, kDoesNotHold, kInconclusive, kNotRun };
const char* to_string(Verdict v);

}  // namespace stigmergy
