// The figures of a sweep, drawn by gnuplot from the sweep's own CSV files (response.csv, effects.csv,
// claims.csv); each script is kept beside its picture and reads its data by a relative path, so that
// `gnuplot NAME.gp` in the directory redraws it.
#include <algorithm>
#include <charconv>
#include <cctype>
#include <filesystem>
#include <map>
#include <set>

#include <fmt/format.h>

#include "render/csv.hpp"
#include "render/gnuplot.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/outputs.hpp"
#include "stigmergy/render.hpp"

namespace stigmergy {

namespace {

namespace fs = std::filesystem;

constexpr const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                    "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"};
constexpr const char* kClaimsMapCsv = "claims_map.csv";

// A name safe in a file name: the key with anything but letters, digits, '.', '_' and '-' as '_'.
std::string file_stem(const std::string& key) {
  std::string out;
  for (char c : key) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-') ? c : '_';
  return out;
}

template <typename T>
std::vector<T> unique_in_order(const Csv& csv, int column) {
  std::vector<T> out;
  for (const auto& row : csv.rows)
    if (std::find(out.begin(), out.end(), row[column]) == out.end()) out.push_back(row[column]);
  return out;
}

// One figure per factor: (a) the Kaplan-Meier median minutes to one cluster with its 95% interval, (b) the
// restricted mean to the cap with its interval, against the factor's value, one line per group.
void write_response_figures(const fs::path& d) {
  const Csv csv = read_csv((d / "response.csv").string());
  const int factor_col = csv.column("factor"), group_col = csv.column("group"), x_col = csv.column("x");
  const int median_col = csv.column("median_minutes"), rmst_col = csv.column("rmst_minutes");
  const int value_col = csv.column("value");
  for (const char* c : {"median_minutes", "median_ci_low", "median_ci_high", "rmst_minutes", "rmst_ci_low",
                        "rmst_ci_high"})
    (void)csv.column(c);
  for (const std::string& factor : unique_in_order<std::string>(csv, factor_col)) {
    std::vector<std::string> groups;
    bool categorical = false;
    bool has[2] = {false, false};  // any median, any restricted mean to draw
    double x_min = 0.0, x_max = 0.0;
    bool first = true;
    for (std::size_t i = 0; i < csv.rows.size(); ++i) {
      const auto& row = csv.rows[i];
      if (row[factor_col] != factor) continue;
      if (std::find(groups.begin(), groups.end(), row[group_col]) == groups.end()) groups.push_back(row[group_col]);
      double number = 0.0;
      const std::string& v = row[value_col];
      const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), number);
      categorical = categorical || ec != std::errc() || end != v.data() + v.size();
      const double x = csv.number(i, x_col);
      x_min = first ? x : std::min(x_min, x);
      x_max = first ? x : std::max(x_max, x);
      first = false;
      has[0] = has[0] || !row[median_col].empty();
      has[1] = has[1] || !row[rmst_col].empty();
    }
    if (x_min == x_max) {  // one value: centre it
      x_min -= 1.0;
      x_max += 1.0;
    }
    const std::string stem = "response-" + file_stem(factor);
    std::string gp = fmt::format(
        "# {0}.gp: the time to one cluster against {1}, from response.csv: (a) the Kaplan-Meier median with its\n"
        "# 95% interval (Brookmeyer-Crowley; a median beyond the cap is not drawn), (b) the restricted mean to the\n"
        "# cap with its interval; one line per combination of the other categorical factors. Written by stigmergy;\n"
        "# restyle it and run `gnuplot {0}.gp` in this directory to redraw {0}.png and {0}.svg.\n"
        "{2}"
        "sel(g, v) = (strcol(\"factor\") eq {3} && strcol(\"group\") eq g) ? v : NaN\n",
        stem, factor, kCommonStyle, gp_string(factor));
    gp += terminal_loop_head(stem, 760, 720);
    gp += "  set termoption noenhanced\n";  // keys such as robots.speed_mps are written as they are
    gp += fmt::format("  set multiplot layout 2,1 title {} font \",14\" margins 0.1,0.96,0.1,0.9 spacing 0,0.12\n",
                      gp_string("Response to " + factor));
    // The x range from the data, so that a panel with nothing to draw (no median reached) is still a panel.
    const double pad = 0.05 * (x_max - x_min);
    gp += fmt::format("  set xlabel {}\n  set key opaque top right\n  set xrange [{}:{}]\n", gp_string(factor),
                      x_min - pad, x_max + pad);
    if (categorical) gp += "  set xtics 1\n";
    for (int panel = 0; panel < 2; ++panel) {
      const char* y = panel == 0 ? "median_minutes" : "rmst_minutes";
      const char* lo = panel == 0 ? "median_ci_low" : "rmst_ci_low";
      const char* hi = panel == 0 ? "median_ci_high" : "rmst_ci_high";
      gp += fmt::format("  set ylabel {}\n  set yrange [0:*]\n  set label 1 \"{}\" at graph 0.01,1.06 font \",13\"\n",
                        gp_string(panel == 0 ? "median minutes to one cluster" : "restricted mean (minutes)"),
                        panel == 0 ? "(a)" : "(b)");
      if (!has[panel]) {
        gp += "  set yrange [0:1]\n  set label 2 \"no run reached one cluster by the cap\" at graph 0.5,0.5 center\n"
              "  plot NaN notitle\n  unset label 2\n";
        continue;
      }
      std::vector<std::string> terms;
      for (std::size_t g = 0; g < groups.size(); ++g) {
        const char* colour = kColours[g % std::size(kColours)];
        const std::string who = gp_string(groups[g]);
        const std::string xs = fmt::format("(sel({}, column(\"x\"))):", who);
        terms.push_back(fmt::format("\"response.csv\" using {0}(sel({1}, column(\"{2}\"))):(sel({1}, column(\"{3}\"))):"
                                    "(sel({1}, column(\"{4}\"))) with yerrorbars pt 7 ps 0.6 lc rgb \"{5}\" notitle",
                                    xs, who, y, lo, hi, colour));
        terms.push_back(fmt::format("\"response.csv\" using {0}(sel({1}, column(\"{2}\"))){3} with linespoints lw 2 "
                                    "pt 7 ps 0.8 lc rgb \"{4}\" title {1}",
                                    xs, who, y, categorical ? ":xtic(strcol(\"value\"))" : "", colour));
      }
      gp += "  plot " + fmt::format("{}", fmt::join(terms, ", \\\n       ")) + "\n";
    }
    gp += "  unset multiplot\n  unset output\n}\n";
    write_script(d / (stem + ".gp"), gp);
    run_gnuplot(d.string(), stem + ".gp");
  }
}

// Morris's mu* against sigma (Morris 1991; Campolongo et al. 2007), one panel per metric, one colour per
// stratum (the crossed factors' values): factors far from the origin matter; those above the diagonal act
// non-linearly or together with others.
void write_morris_figure(const fs::path& d) {
  const Csv csv = read_csv((d / "effects.csv").string());
  const int factor_col = csv.column("factor"), metric_col = csv.column("metric");
  (void)csv.column("mu_star"), (void)csv.column("sigma");
  // The crossed factors' columns come first.
  std::string stratum_expr = "\"all\"";
  std::vector<std::string> strata{"all"};
  if (factor_col > 0) {
    std::vector<std::string> parts;
    for (int k = 0; k < factor_col; ++k) parts.push_back(fmt::format("strcol({})", k + 1));
    stratum_expr = fmt::format("{}", fmt::join(parts, ".\"; \"."));
    strata.clear();
    for (const auto& row : csv.rows) {
      std::string label;
      for (int k = 0; k < factor_col; ++k) {
        if (k) label += "; ";
        label += row[k];
      }
      if (std::find(strata.begin(), strata.end(), label) == strata.end()) strata.push_back(label);
    }
  }
  const std::vector<std::string> metrics = unique_in_order<std::string>(csv, metric_col);
  const int panels = static_cast<int>(metrics.size());
  std::string gp = fmt::format(
      "# morris.gp: Morris's elementary effects from effects.csv: mu* (the mean absolute effect) against sigma\n"
      "# (their spread) for each factor, one panel per metric and one colour per stratum. Written by stigmergy;\n"
      "# restyle it and run `gnuplot morris.gp` in this directory to redraw morris.png and morris.svg.\n"
      "{}"
      "sel(m, s, v) = (strcol(\"metric\") eq m && ({}) eq s) ? v : NaN\n",
      kCommonStyle, stratum_expr);
  gp += terminal_loop_head("morris", std::max(560, 460 * panels), 540);
  gp += "  set termoption noenhanced\n";
  gp += fmt::format("  set multiplot layout 1,{} title \"Morris screening: mu* against sigma\" font \",14\"\n", panels);
  gp += "  set xlabel \"mu* (mean |elementary effect|)\"\n  set ylabel \"sigma\"\n  set xrange [0:*]\n  set yrange [0:*]\n"
        "  set offsets 0, graph 0.25, graph 0.08, 0\n"
        "  set key outside bottom center horizontal\n";
  for (const std::string& metric : metrics) {
    gp += fmt::format("  set title {}\n", gp_string(metric));
    std::vector<std::string> terms;
    for (std::size_t s = 0; s < strata.size(); ++s) {
      const std::string m = gp_string(metric), st = gp_string(strata[s]);
      const char* colour = kColours[s % std::size(kColours)];
      terms.push_back(fmt::format("\"effects.csv\" using (sel({0}, {1}, column(\"mu_star\"))):(sel({0}, {1}, "
                                  "column(\"sigma\"))) with points pt 7 ps 1 lc rgb \"{2}\" title {1}",
                                  m, st, colour));
      terms.push_back(fmt::format("\"effects.csv\" using (sel({0}, {1}, column(\"mu_star\"))):(sel({0}, {1}, "
                                  "column(\"sigma\"))):(strcol(\"factor\")) with labels left offset 0.6,0.3 font \",8\" "
                                  "tc rgb \"{2}\" notitle",
                                  m, st, colour));
    }
    gp += "  plot " + fmt::format("{}", fmt::join(terms, ", \\\n       ")) + "\n";
  }
  gp += "  unset multiplot\n  unset output\n}\n";
  write_script(d / "morris.gp", gp);
  run_gnuplot(d.string(), "morris.gp");
}

// Where each of the paper's claims holds: one row per claim and setting, one column per combination of the
// other factors (the group of claims.csv), coloured by the verdict; the last row says whether they all hold.
void write_claims_map(const fs::path& d) {
  const Csv csv = read_csv((d / "claims.csv").string());
  const int group_col = csv.column("group"), claim_col = csv.column("claim"), setting_col = csv.column("setting");
  const int verdict_col = csv.column("verdict");
  std::vector<std::string> rows;  // "1 (1 robot)", ...
  std::map<std::pair<int, std::string>, int> code;
  int groups = 0;
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    const auto& r = csv.rows[i];
    const std::string row = r[claim_col] + " (" + r[setting_col] + ")";
    if (std::find(rows.begin(), rows.end(), row) == rows.end()) rows.push_back(row);
    const int g = static_cast<int>(csv.number(i, group_col));
    groups = std::max(groups, g + 1);
    const std::string& v = r[verdict_col];
    code[{g, row}] = v.rfind("holds", 0) == 0 ? 2 : v.rfind("does not hold", 0) == 0 ? 0 : 1;
  }
  if (rows.empty()) throw InputError(Problem{csv.path, "", "", "holds no claims to draw"});
  std::string data = "group,row,verdict\n";
  for (int g = 0; g < groups; ++g) {
    bool all = true;
    for (std::size_t r = 0; r < rows.size(); ++r) {
      const auto it = code.find({g, rows[r]});
      const int c = it == code.end() ? 1 : it->second;
      all = all && c == 2;
      data += fmt::format("{},{},{}\n", g, r, c);
    }
    data += fmt::format("{},{},{}\n", g, rows.size(), all ? 2 : 0);
  }
  write_file_atomic((d / kClaimsMapCsv).string(), data);
  std::vector<std::string> ytics;
  for (std::size_t r = 0; r < rows.size(); ++r) ytics.push_back(fmt::format("{} {}", gp_string("claim " + rows[r]), r));
  ytics.push_back(fmt::format("\"all claims at once\" {}", rows.size()));
  std::string gp = fmt::format(
      "# claims-map.gp: the verdict of each of the paper's claims (rows) at each combination of the other factors\n"
      "# (columns: the group of claims.csv), from {0}: green holds, grey inconclusive, red does not hold; the top\n"
      "# row is green where every claim holds at once. Written by stigmergy; run `gnuplot claims-map.gp` here.\n"
      "{1}"
      "set palette defined (0 \"#d62728\", 1 \"#c7c7c7\", 2 \"#2ca02c\")\n"
      "set cbrange [0:2]\n"
      "unset colorbox\n",
      kClaimsMapCsv, kCommonStyle);
  gp += terminal_loop_head("claims-map", std::max(640, 120 + 14 * groups), 120 + 28 * static_cast<int>(rows.size() + 1));
  gp += "  set termoption noenhanced\n";
  gp += fmt::format(
      "  set title \"Where the paper's claims hold\" font \",14\"\n"
      "  set xlabel \"group (claims.csv)\"\n  unset ylabel\n  unset grid\n"
      "  set xrange [-0.5:{0} - 0.5]\n  set yrange [-0.5:{1} + 0.5]\n"
      "  set xtics {2}\n  set ytics ({3})\n"
      "  plot \"{4}\" using \"group\":\"row\":\"verdict\" with image notitle\n"
      "  unset output\n}}\n",
      groups, rows.size(), std::max(1, groups / 16), fmt::join(ytics, ", "), kClaimsMapCsv);
  write_script(d / "claims-map.gp", gp);
  run_gnuplot(d.string(), "claims-map.gp");
}

}  // namespace

void write_sweep_figures(const std::string& dir) {
  require_gnuplot();
  const fs::path d(dir);
  if (fs::exists(d / "response.csv")) write_response_figures(d);
  if (fs::exists(d / "effects.csv")) write_morris_figure(d);
  if (fs::exists(d / "claims.csv")) write_claims_map(d);
}

}  // namespace stigmergy
