#include "experiment/calibration_journal.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "experiment/sweep_journal.hpp"
#include "io/json_whole.hpp"
#include "report/reproduce_report.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/outputs.hpp"
#include "stigmergy/sweep.hpp"

namespace stigmergy {

namespace {

// Version 2: every line carries its checksum, as a sweep's journal's (version 1's did not, and is refused).
constexpr int kJournalVersion = 2;
constexpr const char* kJournalTag = "stigmergy_calibration_journal";

// A first line that its checksum refused: an unchecked version-1 header says what it is.
std::string header_version_hint(const nlohmann::json& j) {
  if (j.is_object() && j.contains(kJournalTag) && j.at(kJournalTag) == 1)
    return "a calibration journal of an older stigmergy (version 1), whose lines carry no checksum; finish it with "
           "the stigmergy that began it";
  return "";
}

nlohmann::ordered_json header_json(const Calibration& c) {
  nlohmann::ordered_json j;
  j[kJournalTag] = kJournalVersion;
  j["calibration"] = c.name;
  j["fingerprint"] = calibration_fingerprint(c);
  j["population"] = c.population;
  j["replicates"] = c.replicates;
  j["seed"] = c.scenario.seed;
  j["max_minutes"] = c.scenario.measure.max_minutes;
  return j;
}

}  // namespace

std::string calibration_fingerprint(const Calibration& c) {
  nlohmann::ordered_json j;
  nlohmann::ordered_json s = to_json(c.scenario);
  s.erase("source");
  s.erase("name");
  s["network"] = to_json(c.scenario.network);
  s["network"].erase("source");
  j["scenario"] = std::move(s);
  j["replicates"] = c.replicates;
  j["population"] = c.population;
  j["quantile"] = c.quantile;
  j["min_acceptance"] = c.min_acceptance;
  for (const CalibrationParameter& p : c.parameters)
    j["parameters"].push_back({{"key", p.key}, {"from", p.from}, {"to", p.to}, {"log", p.scale == FactorScale::kLog}});
  for (const CalibrationSetting& st : c.settings) j["settings"].push_back(st.label);
  for (const CalibrationTarget& t : c.targets)
    j["targets"].push_back({{"name", t.name},
                            {"statistic", to_string(t.statistic)},
                            {"setting", t.setting},
                            {"denominator", t.denominator},
                            {"minute", t.minute},
                            {"observed", t.observed},
                            {"scale", t.scale}});
  return fmt::format("{:016x}", fnv1a(j.dump()));
}

std::string calibration_journal_header(const Calibration& c) { return checksummed_line(header_json(c).dump()) + "\n"; }

std::string calibration_journal_line(const CalibrationRunKey& key, std::uint64_t seed, const std::vector<double>& theta,
                                     const CalibrationRun& r) {
  nlohmann::ordered_json j;
  j["generation"] = std::get<0>(key);
  j["proposal"] = std::get<1>(key);
  j["setting"] = std::get<2>(key);
  j["replicate"] = std::get<3>(key);
  j["seed"] = seed;
  j["theta"] = theta;  // shortest round-trip decimals: read back, the same doubles
  j["minutes_to_single_cluster"] = r.minutes_to_single_cluster ? nlohmann::ordered_json(*r.minutes_to_single_cluster)
                                                               : nlohmann::ordered_json(nullptr);
  j["minutes_recorded"] = r.minutes_recorded;
  j["clusters_at"] = r.clusters_at;
  j["largest_at"] = r.largest_at;
  j["steps"] = r.steps;
  j["wall_s"] = r.wall_s;
  j["cpu_s"] = r.cpu_s;
  return checksummed_line(j.dump()) + "\n";
}

CalibrationJournal read_calibration_journal(const std::string& path, const Calibration& c, const std::string& option) {
  CalibrationJournal out;
  const nlohmann::json expected = nlohmann::json::parse(header_json(c).dump());
  const int cap = c.scenario.measure.max_minutes;
  std::vector<std::size_t> minutes_of;
  for (std::size_t s = 0; s < c.settings.size(); ++s)
    minutes_of.push_back(setting_minutes(c, static_cast<int>(s)).size());
  // A whole number as the writer wrote it (nlohmann converts a float, or an integer past the type, silently).
  auto whole = [](const nlohmann::json& j, const char* key) { return json_whole<int>(j.at(key), key); };
  auto wholes = [](const nlohmann::json& j, const char* key) { return json_wholes<int>(j.at(key), key); };
  out.valid_bytes = read_journal_lines(
      path, kResumeAdvice,
      [&](int line, const nlohmann::json& j) {
        if (line == 1) {
          if (!j.contains(kJournalTag))
            throw InputError(Problem{option, "", path, "is not a calibration's journal (line 1 has no " +
                                                           std::string(kJournalTag) + "): run without --resume, or "
                                                           "give another --out"});
          if (whole(j, kJournalTag) != kJournalVersion) throw std::runtime_error("another journal version");
          for (const auto& [key, value] : expected.items())
            if (!j.contains(key) || j.at(key) != value)
              throw InputError(Problem{
                  option, "", path,
                  fmt::format("was made with another calibration (\"{}\": fingerprint {}, population {}, replicates "
                              "{}, seed {}, max-minutes {}; now \"{}\": {}, {}, {}, {}, {}): run without --resume to "
                              "start again",
                              j.value("calibration", std::string("?")), j.value("fingerprint", std::string("?")),
                              j.value("population", 0), j.value("replicates", 0), j.value("seed", std::uint64_t{0}),
                              j.value("max_minutes", 0), c.name, expected["fingerprint"].get<std::string>(),
                              c.population, c.replicates, c.scenario.seed, cap)});
          out.has_header = true;
          return;
        }
        const CalibrationRunKey key{whole(j, "generation"), json_whole<std::int64_t>(j.at("proposal"), "proposal"),
                                    whole(j, "setting"), whole(j, "replicate")};
        JournalledRun r;
        r.line = line;
        r.theta = j.at("theta").get<std::vector<double>>();
        if (!j.at("minutes_to_single_cluster").is_null())
          r.run.minutes_to_single_cluster = whole(j, "minutes_to_single_cluster");
        r.run.minutes_recorded = whole(j, "minutes_recorded");
        r.run.clusters_at = wholes(j, "clusters_at");
        r.run.largest_at = wholes(j, "largest_at");
        r.run.steps = json_whole<std::int64_t>(j.at("steps"), "steps");
        r.run.wall_s = j.at("wall_s").get<double>();
        r.run.cpu_s = j.at("cpu_s").get<double>();
        r.run.done = true;
        // What this calibration could have written, and nothing else.
        const auto [generation, proposal, setting, replicate] = key;
        std::string why;
        if (generation < 0 || proposal < 0) why = "a negative generation or proposal";
        else if (setting < 0 || setting >= static_cast<int>(c.settings.size())) why = fmt::format("setting {}", setting);
        else if (replicate < 0 || replicate >= c.replicates) why = fmt::format("replicate {}", replicate);
        else if (json_whole<std::uint64_t>(j.at("seed"), "seed") != common_seed(c.scenario.seed, replicate))
          why = "a seed that is not its replicate's";
        else if (r.theta.size() != c.parameters.size()) why = fmt::format("{} parameter values", r.theta.size());
        else if (r.run.minutes_recorded < 0 || r.run.minutes_recorded > c.settings[setting].max_minutes ||
                 (r.run.minutes_to_single_cluster && *r.run.minutes_to_single_cluster != r.run.minutes_recorded))
          why = fmt::format("{} minutes recorded", r.run.minutes_recorded);
        else if (r.run.clusters_at.size() != minutes_of[setting] || r.run.largest_at.size() != minutes_of[setting])
          why = "another number of the median curve's minutes";
        for (double x : r.theta)
          if (!std::isfinite(x)) why = "a parameter value that is not finite";
        for (std::size_t k = 0; k < r.run.clusters_at.size() && why.empty(); ++k)
          if (r.run.clusters_at[k] < 1 || r.run.largest_at[k] < 1 || r.run.clusters_at[k] > c.scenario.pucks.count ||
              r.run.largest_at[k] > c.scenario.pucks.count)
            why = "a count of clusters outside [1, pucks]";
        if (!why.empty())
          throw InputError(Problem{path, "", "",
                                   fmt::format("line {} holds a run this calibration cannot have made ({}); delete the "
                                               "file or run without --resume",
                                               line, why)});
        if (!out.runs.emplace(key, std::move(r)).second) ++out.ignored;
      },
      out.torn_tail, header_version_hint);
  if (!out.has_header) out.runs.clear();
  return out;
}

}  // namespace stigmergy
