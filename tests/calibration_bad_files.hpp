// The bad calibration files of the suite, one row each with exactly the lines it gets (each naming the file, key,
// value, allowed range and line): read by the parser's tests (calibration_file_test.cpp) and through the binary,
// where each must also exit with status 2 and write nothing (calibrate_cli_test.cpp). The file is "c.toml".
#pragma once

#include <ostream>
#include <sstream>
#include <string>
#include <vector>

namespace stigmergy::testing {

// Line numbers matter below: the rows replace whole lines of this file.
constexpr const char* kGood =
    "name = \"t\"\n"                                          // 1
    "replicates = 2\n"                                        // 2
    "max_minutes = 30\n"                                      // 3
    "[[parameter]]\n"                                         // 4
    "key = \"robots.speed_mps\"\n"                            // 5
    "range = { from = 0.03, to = 0.1 }\n"                     // 6
    "[[target]]\n"                                            // 7
    "name = \"immune-2\"\n"                                   // 8
    "statistic = \"median_minutes\"\n"                        // 9
    "setting = { controller = \"immune\", robots = 2 }\n"     // 10
    "observed = 16\n"                                         // 11
    "scale = 4\n";                                            // 12

inline std::vector<std::string> text_lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// kGood with lines `first` to `last` (1-based) replaced by `text` (which may hold several lines, or none).
inline std::string with_lines(int first, int last, const std::string& text) {
  std::vector<std::string> lines = text_lines(kGood);
  std::string out;
  for (int i = 1; i <= static_cast<int>(lines.size()); ++i) {
    if (i == first) out += text;
    if (i < first || i > last) out += lines[i - 1] + "\n";
  }
  return out;
}
inline std::string with_line(int n, const std::string& text) { return with_lines(n, n, text); }

struct BadFile {
  const char* name;
  std::string text;
  std::vector<std::string> lines;
};

inline const std::vector<BadFile>& bad_calibration_files() {
  static const std::vector<BadFile> rows{
      {"RangeFromAboveTo", with_line(6, "range = { from = 0.1, to = 0.03 }\n"),
       {"c.toml: parameter[1].range = from 0.1 to 0.03: from must be below to (a uniform prior over [from, to]) (line 6)"}},
      {"RangeFromEqualsTo", with_line(6, "range = { from = 0.05, to = 0.05 }\n"),
       {"c.toml: parameter[1].range = from 0.05 to 0.05: from must be below to (a uniform prior over [from, to]) (line 6)"}},
      {"LogScaleFromZero", with_line(6, "range = { from = 0, to = 0.1, scale = \"log\" }\n"),
       {"c.toml: parameter[1].range = from 0 to 0.1: a log scale needs from and to above 0 (log-uniform over [from, "
        "to]) (line 6)"}},
      {"LogScaleFromNegative", with_line(6, "range = { from = -0.1, to = 0.1, scale = \"log\" }\n"),
       {"c.toml: parameter[1].range = from -0.1 to 0.1: a log scale needs from and to above 0 (log-uniform over [from, "
        "to]) (line 6)"}},
      {"UnknownScale", with_line(6, "range = { from = 0.03, to = 0.1, scale = \"exp\" }\n"),
       {"c.toml: parameter[1].range.scale = \"exp\": one of linear, log (line 6)"}},
      {"ScaleOutsideTheRange", with_line(6, "range = { from = 0.03, to = 0.1 }\nscale = \"log\"\n"),
       {"c.toml: parameter[1].scale = \"log\": unknown key: a prior's scale goes in its range, range = { from, to, "
        "scale = \"log\" } (line 7)"}},
      {"RangeWithoutTo", with_line(6, "range = { from = 0.03 }\n"),
       {"c.toml: parameter[1].range.to = missing: a range needs from and to (line 6)"}},
      {"RangeEndOutOfTheScenariosRange", with_line(6, "range = { from = 0.03, to = 0.2 }\n"),
       {"c.toml: robots.speed_mps = 0.2: must not exceed robots.max_wheel_speed_mps = 0.13 (line 6)"}},
      {"UnknownStatistic", with_line(9, "statistic = \"mean_minutes\"\n"),
       {"c.toml: target[1].statistic = \"mean_minutes\": one of median_minutes, ratio, clusters_at, largest_at, "
        "share_completed (line 9)"}},
      {"NoStatistic", with_line(9, ""),
       {"c.toml: target[1].statistic = missing: one of median_minutes, ratio, clusters_at, largest_at, share_completed "
        "(line 7)"}},
      {"UnknownParameterKey", with_line(5, "key = \"robots.sped_mps\"\n"),
       {"c.toml: robots.sped_mps = 0.03: unknown key (line 5)"}},
      {"UnknownSettingKey", with_line(10, "setting = { controler = \"immune\" }\n"),
       {"c.toml: controler = \"immune\": unknown key (line 10)"}},
      {"ParameterNotANumber", with_line(5, "key = \"controller\"\n"),
       {"c.toml: parameter[1].key = \"controller\": controller is not a number: a parameter's prior is a range of "
        "numbers (line 5)"}},
      {"ParameterIsTheSeed", with_line(5, "key = \"seed\"\n"),
       {"c.toml: parameter[1].key = \"seed\": the replicates set the seeds (common random numbers): set the top-level "
        "seed (line 5)"}},
      {"ParameterIsTheCap", with_line(5, "key = \"measure.max_minutes\"\n"),
       {"c.toml: parameter[1].key = \"measure.max_minutes\": the cap is the calibration's: set the top-level "
        "max_minutes (or a setting's measure.max_minutes) (line 5)"}},
      {"ParameterTwice", std::string(kGood) + "[[parameter]]\nkey = \"robots.speed_mps\"\nrange = { from = 0.04, to = 0.06 }\n",
       {"c.toml: parameter[2].key = \"robots.speed_mps\": is already a parameter (line 14)"}},
      {"ParameterAlsoFixedByASetting",
       with_line(6, "range = { from = 0.03, to = 0.1 }\n[[parameter]]\nkey = \"robots.count\"\nrange = { from = 1, to = 4 }\n"),
       {"c.toml: parameter[2].key = \"robots.count\": is also set by target[1].setting (line 13): a key is either "
        "varied (a parameter) or fixed by the settings (line 7)"}},
      {"WholeNumberRangeHoldsOne", with_lines(5, 6, "key = \"network.sub_iterations\"\nrange = { from = 2.6, to = 3.4 }\n"),
       {"c.toml: parameter[1].range = from 2.6 to 3.4: network.sub_iterations takes whole numbers: the range must "
        "hold at least two of them (line 6)"}},
      {"RatioWithoutNumerator",
       with_line(9, "statistic = \"ratio\"\ndenominator = { controller = \"immune\", robots = 2 }\n"),
       {"c.toml: target[1].setting = a table: ratio: a ratio has a numerator and a "
        "denominator instead (line 11)",
        "c.toml: target[1].numerator = missing: ratio needs its numerator = { controller = ..., robots = ... } (line 7)"}},
      {"RatioOfASettingToItself",
       with_lines(9, 10, "statistic = \"ratio\"\nnumerator = { controller = \"immune\", robots = 2 }\n"
                         "denominator = { robots = 2, controller = \"immune\" }\n"),
       {"c.toml: target[1].denominator = controller = immune, robots.count = 2: is the numerator's setting: the ratio "
        "would always be 1 (line 11)"}},
      {"MedianWithAMinute", with_line(12, "scale = 4\nminute = 6\n"),
       {"c.toml: target[1].minute = 6: median_minutes: only clusters_at and largest_at read a minute (line 13)"}},
      {"MinuteBeyondTheCap", with_line(9, "statistic = \"clusters_at\"\nminute = 31\n"),
       {"c.toml: target[1].minute = 31: must be a minute in [0, 30] (the cap, max_minutes) (line 10)"}},
      {"MinuteBeyondTheSettingsCap",
       with_lines(9, 10, "statistic = \"clusters_at\"\nminute = 21\n"
                         "setting = { controller = \"immune\", robots = 2, measure.max_minutes = 20 }\n"),
       {"c.toml: target[1].minute = 21: must be a minute in [0, 20] (the cap, max_minutes) (line 10)"}},
      {"ObservedMedianBeyondTheSettingsCap",
       with_line(10, "setting = { controller = \"immune\", robots = 2, measure.max_minutes = 12 }\n"),
       {"c.toml: target[1].observed = 16: must be in (0, 12] minutes: a simulated median beyond the cap counts as the "
        "cap (max_minutes) (line 11)"}},
      {"SettingCapOutOfRange", with_line(10, "setting = { controller = \"immune\", measure.max_minutes = 0 }\n"),
       {"c.toml: target[1].setting.measure.max_minutes = 0: must be at least 1 (the cap of the setting's runs) (line "
        "10)"}},
      {"ClustersAtWithoutAMinute", with_line(9, "statistic = \"clusters_at\"\n"),
       {"c.toml: target[1].minute = missing: clusters_at needs the minute of the median curve it reads (line 7)"}},
      {"SettingValueOutOfRange", with_line(10, "setting = { controller = \"immune\", robots = 0 }\n"),
       {"c.toml: robots.count = 0: must be an integer in [1, 100000] (line 10)"}},
      {"SettingOfAnUnknownController", with_line(10, "setting = { controller = \"ants\" }\n"),
       {"c.toml: controller = ants: one of immune, random, rules (line 10)"}},
      {"ObservedMedianBeyondTheCap", with_line(11, "observed = 45\n"),
       {"c.toml: target[1].observed = 45: must be in (0, 30] minutes: a simulated median beyond the cap counts as the "
        "cap (max_minutes) (line 11)"}},
      {"ObservedNaN", with_line(11, "observed = nan\n"),
       {"c.toml: target[1].observed = nan: must be a finite number (line 11)"}},
      {"ScaleZero", with_line(12, "scale = 0\n"),
       {"c.toml: target[1].scale = 0: must be a finite number above 0 (the distance adds ((simulated - observed) / "
        "scale)^2) (line 12)"}},
      {"NoScale", with_line(12, ""),
       {"c.toml: target[1].scale = missing: each target needs a scale: the distance adds ((simulated - observed) / "
        "scale)^2 (line 7)"}},
      {"TargetNameTwice", std::string(kGood) + "[[target]]\nname = \"immune-2\"\nstatistic = \"share_completed\"\n"
                                               "setting = {}\nobserved = 1\nscale = 1\n",
       {"c.toml: target[2].name = \"immune-2\": is already a target's name (line 14)"}},
      {"TargetNamedLikeAColumn", with_line(8, "name = \"weight\"\n"),
       {"c.toml: target[1].name = \"weight\": is a column of particles.csv already (generation, particle, weight, "
        "distance, a parameter) (line 8)"}},
      {"TargetNameWithAComma", with_line(8, "name = \"a,b\"\n"),
       {"c.toml: target[1].name = \"a,b\": letters, digits, '_', '-' and '.' only (a column of particles.csv) (line 8)"}},
      {"PopulationZero", std::string(kGood) + "[abc]\npopulation = 0\n",
       {"c.toml: abc.population = 0: must be an integer in [2, 100000] (the kernel needs a population's covariance) "
        "(line 14)"}},
      {"GenerationsZero", std::string(kGood) + "[abc]\ngenerations = 0\n",
       {"c.toml: abc.generations = 0: must be an integer in [1, 1000] (line 14)"}},
      {"QuantileOne", std::string(kGood) + "[abc]\nquantile = 1.0\n",
       {"c.toml: abc.quantile = 1: must be a number in (0, 1): epsilon_t is this quantile of generation t-1's "
        "accepted distances (line 14)"}},
      {"QuantileZero", std::string(kGood) + "[abc]\nquantile = 0\n",
       {"c.toml: abc.quantile = 0: must be a number in (0, 1): epsilon_t is this quantile of generation t-1's "
        "accepted distances (line 14)"}},
      {"MinAcceptanceZero", std::string(kGood) + "[abc]\nmin_acceptance = 0\n",
       {"c.toml: abc.min_acceptance = 0: must be a number in (0, 1]: a generation stops after population / "
        "min_acceptance proposals (line 14)"}},
      {"UnknownAbcKey", std::string(kGood) + "[abc]\nparticles = 100\n",
       {"c.toml: abc.particles = 100: unknown key (line 14)"}},
      {"ReplicatesZero", with_line(2, "replicates = 0\n"),
       {"c.toml: replicates = 0: must be an integer in [1, 100000] (line 2)"}},
      {"UnknownMethod", with_line(1, "name = \"t\"\nmethod = \"rejection\"\n"),
       {"c.toml: method = \"rejection\": one of abc-smc (line 2)"}},
      {"NoParameters", with_lines(4, 6, ""),
       {"c.toml: parameter = none: a calibration needs at least one [[parameter]] (a scenario key and its range)"}},
      {"NoTargets", "[[parameter]]\nkey = \"robots.speed_mps\"\nrange = { from = 0.03, to = 0.1 }\n",
       {"c.toml: target = none: a calibration needs at least one [[target]] (a statistic and its observed value)"}},
      {"MissingScenarioFile", with_line(1, "name = \"t\"\nscenario = \"none.toml\"\n"),
       {"c.toml: scenario = \"none.toml\": none.toml: no such file (line 2)"}},
      {"SyntaxError", with_line(3, "max_minutes = \n"),
       {"c.toml:3:15: TOML syntax error: Error while parsing key-value pair: expected value, saw '\\n'"}},
  };
  return rows;
}

// gtest prints a parameter with the failure; the name is all a reader needs.
inline void PrintTo(const BadFile& row, std::ostream* os) { *os << row.name; }

}  // namespace stigmergy::testing
