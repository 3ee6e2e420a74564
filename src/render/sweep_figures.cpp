// The figures of a sweep, drawn by gnuplot from the sweep's own CSV files (response.csv, interaction.csv,
// effects.csv, claims.csv); each script is kept beside its picture and reads its data by a relative path, so
// that `gnuplot NAME.gp` in the directory redraws it. Every figure names what it shows in the factors' own
// terms: categories by name, a median beyond the cap at the cap, the claims map's columns by their values.
#include "render/sweep_figures.hpp"

#include <algorithm>
#include <charconv>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include <fmt/format.h>

#include "render/csv.hpp"
#include "render/figure_marks.hpp"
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
constexpr const char* kInteractionCsv = "interaction.csv";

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

// "a", "a and b", "a, b and c".
std::string spoken_list(const std::vector<std::string>& items) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i) out += i + 1 == items.size() ? " and " : ", ";
    out += items[i];
  }
  return out;
}

bool is_number(const std::string& v, double* out = nullptr) {
  double number = 0.0;
  const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), number);
  if (ec != std::errc() || end != v.data() + v.size() || v.empty()) return false;
  if (out) *out = number;
  return true;
}

// What a figure needs to know of the sweep besides its own CSV: the design, the factors, the cap.
enum class SweepDesign { kGrid, kOneAtATime, kMorris };
struct SweepContext {
  SweepDesign design = SweepDesign::kGrid;
  std::vector<std::string> factors;  // the keys, in the file's order
  int cap_minutes = 0;               // the restricted mean's tau: every run's cap
};

SweepContext sweep_context(const fs::path& d) {
  SweepContext ctx;
  const Csv design = read_csv((d / "design.csv").string());
  const bool varied = design.find("varied") >= 0, stratum = design.find("stratum") >= 0;
  ctx.design = stratum ? SweepDesign::kMorris : varied ? SweepDesign::kOneAtATime : SweepDesign::kGrid;
  for (const std::string& h : design.header)
    if (h != "point" && h != "varied" && h != "stratum" && h != "trajectory") ctx.factors.push_back(h);
  const Csv points = read_csv((d / "points.csv").string());
  const int tau = points.column("rmst_tau_minutes");
  double cap = 0.0;
  for (std::size_t i = 0; i < points.rows.size(); ++i) cap = std::max(cap, points.number(i, tau));
  ctx.cap_minutes = static_cast<int>(std::lround(cap));
  return ctx;
}

// ---- The response figures: response-KEY (one factor) and interaction (two) ----

struct ResponseFigure {
  std::string data;    // the CSV it draws: response.csv or interaction.csv
  std::string stem;    // response-KEY or interaction
  std::string factor;  // on the x axis
  std::string axis_label;
  std::string by;      // interaction: the factor of the lines
  std::vector<std::string> groups;
  std::vector<std::string> line_factors;  // the factors whose combinations make the lines
  std::vector<std::string> pooled;        // the factors whose every value is pooled into each point
  bool held = false;                      // one-at-a-time: the other factors at the scenario's values
  std::string also_interaction;           // the response that is also the interaction: its line factor
  bool categorical = false;
  std::vector<AxisTick> ticks;  // each value at its x
  double x_min = 0.0, x_max = 0.0, min_gap = 1.0;
  int settings = 0, beyond = 0;  // rows; rows whose median lies beyond the cap
  bool any_median = false;
  double top[2] = {0.0, 0.0};  // the highest value each panel draws (a marker at the cap counts as the cap)
};

// The factors named in groups such as "controller = rules; network.file = x.toml".
std::vector<std::string> factors_in_groups(const std::vector<std::string>& groups,
                                           const std::vector<std::string>& factors) {
  std::vector<std::string> out;
  for (const std::string& key : factors)
    for (const std::string& g : groups)
      if (g.starts_with(key + " = ") || g.find("; " + key + " = ") != std::string::npos) {
        out.push_back(key);
        break;
      }
  return out;
}

ResponseFigure response_figure(const Csv& csv, const std::string& data, const std::string& factor,
                               const SweepContext& ctx) {
  ResponseFigure f;
  f.data = data;
  f.factor = factor;
  const int factor_col = csv.column("factor"), group_col = csv.column("group"), x_col = csv.column("x");
  const int value_col = csv.column("value"), median_col = csv.column("median_minutes");
  const int high_col = csv.column("median_ci_high"), rmst_high_col = csv.column("rmst_ci_high");
  for (const char* c : {"median_ci_low", "rmst_minutes", "rmst_ci_low"}) (void)csv.column(c);
  std::vector<double> xs;
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    const auto& row = csv.rows[i];
    if (row[factor_col] != factor) continue;
    if (std::find(f.groups.begin(), f.groups.end(), row[group_col]) == f.groups.end())
      f.groups.push_back(row[group_col]);
    const double x = csv.number(i, x_col);
    double v = 0.0;
    // A categorical factor is drawn at its index (response.csv's x), a numeric one at its value.
    f.categorical = f.categorical || !is_number(row[value_col], &v) || v != x;
    if (std::find(xs.begin(), xs.end(), x) == xs.end()) {
      xs.push_back(x);
      f.ticks.push_back({x, row[value_col]});
    }
    ++f.settings;
    const bool reached = !row[median_col].empty();
    f.any_median = f.any_median || reached;
    f.beyond += reached ? 0 : 1;
    const double high = !reached || row[high_col].empty() ? ctx.cap_minutes : csv.number(i, high_col);
    f.top[0] = std::max(f.top[0], high);
    if (!row[rmst_high_col].empty()) f.top[1] = std::max(f.top[1], csv.number(i, rmst_high_col));
  }
  if (xs.empty()) throw InputError(Problem{csv.path, "factor", factor, "has no rows to draw"});
  std::sort(f.ticks.begin(), f.ticks.end(), [](const AxisTick& a, const AxisTick& b) { return a.at < b.at; });
  f.axis_label = factor;
  if (f.categorical) {  // files named without the directory they share, said once in the axis's label
    std::vector<std::string> labels;
    for (const AxisTick& t : f.ticks) labels.push_back(t.label);
    const std::string dir = shared_directory(labels);
    if (!dir.empty()) {
      for (AxisTick& t : f.ticks) t.label = t.label.substr(dir.size());
      f.axis_label += " (in " + dir + ")";
    }
  }
  f.x_min = f.ticks.front().at;
  f.x_max = f.ticks.back().at;
  f.min_gap = f.ticks.size() > 1 ? INFINITY : 1.0;
  for (std::size_t i = 1; i < f.ticks.size(); ++i) f.min_gap = std::min(f.min_gap, f.ticks[i].at - f.ticks[i - 1].at);
  f.held = ctx.design == SweepDesign::kOneAtATime;
  return f;
}

std::vector<ResponseFigure> response_figures(const fs::path& d, const SweepContext& ctx) {
  std::vector<ResponseFigure> out;
  if (fs::exists(d / "response.csv")) {
    const Csv csv = read_csv((d / "response.csv").string());
    for (const std::string& factor : unique_in_order<std::string>(csv, csv.column("factor"))) {
      ResponseFigure f = response_figure(csv, "response.csv", factor, ctx);
      f.stem = "response-" + file_stem(factor);
      std::vector<std::string> others;
      for (const std::string& k : ctx.factors)
        if (k != factor) others.push_back(k);
      f.line_factors = factors_in_groups(f.groups, others);
      if (!f.held)
        for (const std::string& k : others)
          if (std::find(f.line_factors.begin(), f.line_factors.end(), k) == f.line_factors.end()) f.pooled.push_back(k);
      out.push_back(std::move(f));
    }
  }
  if (fs::exists(d / kInteractionCsv)) {
    const Csv csv = read_csv((d / kInteractionCsv).string());
    const std::vector<std::string> factors = unique_in_order<std::string>(csv, csv.column("factor"));
    if (factors.size() != 1)
      throw InputError(Problem{csv.path, "factor", fmt::format("{} factors", factors.size()),
                               "must be the one factor of the interaction's x axis"});
    ResponseFigure f = response_figure(csv, kInteractionCsv, factors.front(), ctx);
    f.stem = "interaction";
    std::vector<std::string> others;
    for (const std::string& k : ctx.factors)
      if (k != f.factor) others.push_back(k);
    f.line_factors = factors_in_groups(f.groups, others);
    if (f.line_factors.size() != 1)
      throw InputError(Problem{csv.path, "group", f.groups.front(), "must name the interaction's second factor"});
    f.by = f.line_factors.front();
    for (const std::string& k : others)
      if (k != f.by) f.pooled.push_back(k);
    f.held = false;
    // With no other factor to tell them apart, the interaction is a response figure already drawn: not twice.
    const auto same = std::find_if(out.begin(), out.end(), [&](const ResponseFigure& r) {
      return r.data == "response.csv" && r.factor == f.factor && r.line_factors == f.line_factors &&
             r.pooled == f.pooled;
    });
    if (same != out.end())
      same->also_interaction = f.by;
    else
      out.push_back(std::move(f));
  }
  return out;
}

std::string lines_text(const ResponseFigure& f) {
  if (f.line_factors.empty()) return "one line: all runs";
  if (f.line_factors.size() == 1) return "one line per value of " + f.line_factors.front();
  return "one line per combination of " + spoken_list(f.line_factors);
}

std::string averaging_text(const ResponseFigure& f) {
  if (f.held) return "every other factor held at the scenario's value (the base point)";
  if (f.pooled.empty()) return f.line_factors.empty() ? "the only factor" : "nothing pooled: no other factor";
  return "pooled over every value of " + spoken_list(f.pooled);
}

std::string figure_title(const ResponseFigure& f) {
  return f.by.empty() ? "Response to " + f.factor : "Interaction of " + f.factor + " and " + f.by;
}

constexpr double kKeyPt = 11;

// Words wrapped into lines of at most `width` characters (a word longer than that keeps its own line).
std::vector<std::string> wrapped(const std::string& text, std::size_t width) {
  std::vector<std::string> lines{""};
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t end = std::min(text.find(' ', at), text.size());
    const std::string word = text.substr(at, end - at);
    if (!lines.back().empty() && lines.back().size() + 1 + word.size() > width) lines.emplace_back();
    lines.back() += (lines.back().empty() ? "" : " ") + word;
    at = end + 1;
  }
  return lines;
}

// The figure's layout, in pixels of the PNG (the SVG has the same size), and its x axis.
constexpr int kDodgePx = 12;  // between the beyond-cap markers of two lines at one value

struct ResponseLayout {
  int width = 0, height = 0;
  int left = 84, plot_w = 600, gap = 44, key_w = 0;
  int title_h = 0, panel_h = 230, below_h = 0, label_h = 26;
  std::string title;                  // lines joined by line breaks
  double x_lo = 0.0, x_hi = 0.0;      // the x range
  double dodge = 0.0;                 // kDodgePx in x units
  AxisTics tics;                      // a tick at each value, named (empty: gnuplot's own)
  AxisSpan x_span() const { return {x_lo, x_hi, plot_w}; }
  int panel_top(int panel) const { return title_h + label_h + panel * (panel_h + below_h + label_h); }
};

ResponseLayout response_layout(const ResponseFigure& f, int cap_minutes) {
  ResponseLayout l;
  // The x range: categories at 0, 1, ... with half a step either side; values with 5% of their span, and
  // room for the markers of every line set side by side.
  const double n = static_cast<double>(f.groups.size());
  const double span = f.x_max - f.x_min;
  if (f.categorical || span == 0.0) {
    const double pad = f.categorical ? 0.5 : 1.0;
    l.x_lo = f.x_min - pad;
    l.x_hi = f.x_max + pad;
  } else {
    const double pad_px = (n - 1.0) / 2.0 * kDodgePx + 10.0;
    const double pad = std::max(0.05 * span, pad_px * span / (l.plot_w - 2.0 * pad_px));
    l.x_lo = f.x_min - pad;
    l.x_hi = f.x_max + pad;
  }
  l.dodge = kDodgePx * (l.x_hi - l.x_lo) / l.plot_w;
  if (n > 1) l.dodge = std::min(l.dodge, 0.8 * (std::isfinite(f.min_gap) ? f.min_gap : 1.0) / (n - 1.0));
  // Categories always named; numeric values where they fit side by side, else gnuplot's own ticks.
  if (f.categorical || (f.ticks.size() <= 16 && tics_fit(f.ticks, l.x_span())))
    l.tics = axis_tics("x", f.ticks, l.x_span());
  l.below_h = (l.tics.commands.empty() ? 22 : l.tics.height_px) + 44;  // tick labels, then the axis label
  l.left = std::max(l.left, l.tics.overhang_px + 12);
  int key = text_px(beyond_cap_key_text(cap_minutes), kKeyPt);
  for (const std::string& g : f.groups) key = std::max(key, text_px(g, kKeyPt));
  l.key_w = key + 56;  // the sample and the spacing of gnuplot's key
  l.width = l.left + l.plot_w + l.gap + l.key_w + 12;
  // The title, then what the figure averages over and what its lines are, wrapped to the figure's width.
  std::vector<std::string> title{figure_title(f)};
  const std::size_t chars = static_cast<std::size_t>((l.width - 40) / (text_px("x", 13) + 0.0));
  for (const std::string& part : {averaging_text(f), lines_text(f)})
    for (const std::string& line : wrapped(part, chars)) title.push_back(line);
  l.title = fmt::format("{}", fmt::join(title, "\n"));
  l.title_h = 14 + 20 * static_cast<int>(title.size());
  l.height = l.panel_top(2) - l.label_h + 6;
  return l;
}

// Two panels against the factor's value: (a) the Kaplan-Meier median minutes to one cluster with its 95%
// interval, (b) the restricted mean to the cap with its interval; one line per group. A median beyond the cap
// is a triangle at the cap (a bar below it to its interval's lower end); an interval open above ends at the
// cap. Categories, and numeric values where they fit, are named on the axis.
void write_response_figure(const fs::path& d, const ResponseFigure& f, const SweepContext& ctx) {
  const ResponseLayout l = response_layout(f, ctx.cap_minutes);
  std::string gp = fmt::format(
      "# {0}.gp: the time to one cluster against {1}, from {2}: (a) the Kaplan-Meier median with its\n"
      "# 95% interval (Brookmeyer-Crowley), (b) the restricted mean to the cap with its interval; {3}, {4}.\n"
      "# A median beyond the cap is a triangle on the dashed cap line, with a bar down to its interval's lower\n"
      "# end; an interval open above is drawn up to the cap. Written by stigmergy; restyle it and run\n"
      "# `gnuplot {0}.gp` in this directory to redraw {0}.png and {0}.svg.\n"
      "{5}"
      "cap = {6}  # minutes: every run's cap (rmst_tau_minutes of points.csv)\n"
      "sel(g, v) = (strcol(\"factor\") eq {7} && strcol(\"group\") eq g) ? v : NaN\n"
      "beyond(g, v) = (strcol(\"factor\") eq {7} && strcol(\"group\") eq g && strcol(\"median_minutes\") eq \"\") ? v"
      " : NaN\n"
      "or_else(c, v) = strcol(c) eq \"\" ? v : column(c)\n",
      f.stem, f.by.empty() ? f.factor : f.factor + " and " + f.by, f.data, lines_text(f), averaging_text(f),
      kCommonStyle, ctx.cap_minutes, gp_string(f.factor));
  gp += terminal_loop_head(f.stem, l.width, l.height);
  gp += "  set termoption noenhanced\n";  // keys such as robots.speed_mps are written as they are
  gp += fmt::format("  set multiplot title {} font \",13\"\n", gp_string(l.title));
  gp += fmt::format("  set xlabel {} offset 0,{}\n  set xrange [{}:{}]\n", gp_string(f.axis_label),
                    -1.25 * (l.tics.lines - 1), l.x_lo, l.x_hi);
  // Numeric values are named where they fit side by side; otherwise gnuplot's own ticks.
  gp += l.tics.commands;
  gp += fmt::format("  set lmargin at screen {}\n  set rmargin at screen {}\n", screen_x(l.left, l.width),
                    screen_x(l.left + l.plot_w, l.width));
  // Beyond-cap markers of several lines at one value are set side by side, so that each is seen.
  const std::size_t n = f.groups.size();
  for (int panel = 0; panel < 2; ++panel) {
    const char* y = panel == 0 ? "median_minutes" : "rmst_minutes";
    const char* lo = panel == 0 ? "median_ci_low" : "rmst_ci_low";
    const char* hi = panel == 0 ? "median_ci_high" : "rmst_ci_high";
    gp += fmt::format("  set tmargin at screen {}\n  set bmargin at screen {}\n", screen_y(l.panel_top(panel), l.height),
                      screen_y(l.panel_top(panel) + l.panel_h, l.height));
    gp += fmt::format("  set ylabel {}\n  set label 1 \"{}\" at graph 0.0,1.07 font \",13\"\n",
                      gp_string(panel == 0 ? "median minutes to one cluster" : "restricted mean (minutes)"),
                      panel == 0 ? "(a)" : "(b)");
    // The cap in view when something is drawn near it: then it is the top of the axis.
    const bool show_cap = f.top[panel] >= 0.6 * ctx.cap_minutes;
    gp += show_cap ? "  set yrange [0:cap * 1.08]\n" + cap_line("cap") : "  set yrange [0:*]\n" + unset_cap_line();
    gp += fmt::format("  set key at screen {}, screen {} left top Left reverse noopaque font \",{}\"\n",
                      screen_x(l.left + l.plot_w + l.gap, l.width), screen_y(l.panel_top(panel), l.height), kKeyPt);
    if (panel == 0 && !f.any_median)
      gp += "  set label 2 \"no median reached by the cap\" at graph 0.5,0.5 center tc rgb \"#555555\"\n";
    else
      gp += "  unset label 2\n";
    std::vector<std::string> terms;
    for (std::size_t g = 0; g < n; ++g) {
      const char* colour = kColours[g % std::size(kColours)];
      const std::string who = gp_string(f.groups[g]), data = gp_string(f.data);
      const std::string xs = fmt::format("(sel({}, column(\"x\"))):", who);
      // An interval open above (no upper end before the cap) ends at the cap.
      terms.push_back(fmt::format("{0} using {1}(sel({2}, column(\"{3}\"))):(sel({2}, or_else(\"{4}\", 0))):"
                                  "(sel({2}, or_else(\"{5}\", cap))) with yerrorbars pt 7 ps 0.6 lc rgb \"{6}\" notitle",
                                  data, xs, who, y, lo, hi, colour));
      terms.push_back(fmt::format("{0} using {1}(sel({2}, column(\"{3}\"))) with linespoints lw 2 pt 7 ps 0.8 "
                                  "lc rgb \"{4}\" {5}",
                                  data, xs, who, y, colour, panel == 0 ? "title " + who : std::string("notitle")));
      if (panel == 0 && f.beyond > 0) {
        const double dodge = (static_cast<double>(g) - (static_cast<double>(n) - 1.0) / 2.0) * l.dodge;
        terms.push_back(beyond_cap_term(f.data, fmt::format("beyond({}, column(\"x\")) + {}", who, dodge), "cap",
                                        "or_else(\"median_ci_low\", cap)", colour));
      }
    }
    if (panel == 0 && f.beyond > 0) terms.push_back(beyond_cap_key(ctx.cap_minutes));
    gp += "  plot " + fmt::format("{}", fmt::join(terms, ", \\\n       ")) + "\n";
  }
  gp += "  unset multiplot\n  unset output\n}\n";
  write_script(d / (f.stem + ".gp"), gp);
  run_gnuplot(d.string(), f.stem + ".gp");
}

std::string response_caption(const ResponseFigure& f, int cap_minutes) {
  std::string reading =
      f.by.empty()
          ? fmt::format("Lower is faster: each point is the median (a) or the restricted mean to the {}-minute cap (b) "
                        "of the minutes to one cluster at one value of {}, with its 95% interval, and a triangle on "
                        "the dashed cap line is a median the runs did not reach by the cap.",
                        cap_minutes, f.factor)
          : fmt::format("One line per value of {1} against {0}, the two factors whose pooled restricted means "
                        "span the most minutes (main_effects.csv): parallel lines mean each acts alone, lines that "
                        "converge, diverge or cross mean the effect of {0} depends on {1}; a triangle on the dashed "
                        "cap line is a median beyond the {2}-minute cap.",
                        f.factor, f.by, cap_minutes);
  const std::string averages =
      f.held            ? "It averages over nothing: " + averaging_text(f) + "."
      : f.pooled.empty() ? std::string(f.line_factors.empty() ? "It averages over nothing: there is no other factor."
                                                              : "It averages over nothing: each other factor has "
                                                                "its own lines.")
                         : fmt::format("It averages over {}: each point pools the runs of {}.",
                                       spoken_list(f.pooled),
                                       f.pooled.size() == 1 ? "all its values" : "every value of each");
  std::string lines = lines_text(f);
  lines[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(lines[0])));
  const std::string also =
      f.also_interaction.empty()
          ? ""
          : fmt::format(" It is also the interaction of {} and {}, the two factors whose pooled restricted means "
                        "span the most minutes (main_effects.csv).",
                        f.factor, f.also_interaction);
  const std::string beyond =
      f.beyond > 0 ? fmt::format(" Here {} of {} medians lie beyond the cap.", f.beyond, f.settings) : "";
  return reading + " " + averages + " " + lines + "." + also + beyond;
}

// ---- Morris ----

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

// ---- The claims map ----

// Where each of the paper's claims holds: one row per claim and setting, one column per combination of the
// other factors (the group of claims.csv), coloured by the verdict; the top row says whether they all hold.
// The columns are named by their factors' values, stacked under the map one row per factor: the factor that
// changes fastest nearest the map, one label per column; an outer factor's value once over the run of columns
// that share it (and every factor before it), with a rule under the run and a white gap between runs in the
// map. The group numbers stay on top, to join claims.csv.
struct ClaimsMap {
  std::vector<std::string> rows;     // "1 (1 robot)", ...
  std::vector<std::string> factors;  // claims.csv's factor columns, outermost first
  std::vector<std::vector<std::string>> values;  // [group][factor]
  std::map<std::pair<int, std::string>, int> code;  // (group, row) -> 0 does not hold, 1 inconclusive, 2 holds
  int groups = 0;
};

ClaimsMap read_claims_map(const fs::path& d) {
  const Csv csv = read_csv((d / "claims.csv").string());
  const int group_col = csv.column("group"), claim_col = csv.column("claim"), setting_col = csv.column("setting");
  const int verdict_col = csv.column("verdict");
  ClaimsMap m;
  for (int k = group_col + 1; k < claim_col; ++k) m.factors.push_back(csv.header[k]);
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    const auto& r = csv.rows[i];
    const std::string row = r[claim_col] + " (" + r[setting_col] + ")";
    if (std::find(m.rows.begin(), m.rows.end(), row) == m.rows.end()) m.rows.push_back(row);
    const double number = csv.number(i, group_col);
    if (number < 0 || number > 1e6 || number != std::floor(number))
      throw InputError(Problem{csv.path, "group", r[group_col], "must be a whole number from 0"});
    const int g = static_cast<int>(number);
    if (g >= m.groups) {
      m.groups = g + 1;
      m.values.resize(m.groups);
    }
    if (m.values[g].empty())
      for (int k = group_col + 1; k < claim_col; ++k) m.values[g].push_back(r[k]);
    const std::string& v = r[verdict_col];
    m.code[{g, row}] = v.rfind("holds", 0) == 0 ? 2 : v.rfind("does not hold", 0) == 0 ? 0 : 1;
  }
  if (m.rows.empty()) throw InputError(Problem{csv.path, "", "", "holds no claims to draw"});
  for (auto& v : m.values)  // a group number claims.csv skips: a column without values
    if (v.empty()) v.assign(m.factors.size(), "");
  return m;
}

// The runs of columns that share factor k's value and every outer factor's: [first, last] pairs.
std::vector<std::pair<int, int>> label_runs(const ClaimsMap& m, std::size_t k) {
  std::vector<std::pair<int, int>> runs;
  for (int g = 0; g < m.groups; ++g) {
    bool same = !runs.empty();
    for (std::size_t j = 0; same && j <= k; ++j) same = m.values[g][j] == m.values[g - 1][j];
    if (same)
      runs.back().second = g;
    else
      runs.push_back({g, g});
  }
  return runs;
}

constexpr double kMapLabelPt = 10;
constexpr int kMapMaxWidthPx = 2400;  // past it the columns narrow, and labels that do not fit are thinned
constexpr int kMapMinWidthPx = 480;   // the key's three entries side by side under the map

void write_claims_map(const fs::path& d) {
  const ClaimsMap m = read_claims_map(d);
  std::string data = "group,row,verdict\n";
  for (int g = 0; g < m.groups; ++g) {
    bool all = true;
    for (std::size_t r = 0; r < m.rows.size(); ++r) {
      const auto it = m.code.find({g, m.rows[r]});
      const int c = it == m.code.end() ? 1 : it->second;
      all = all && c == 2;
      data += fmt::format("{},{},{}\n", g, r, c);
    }
    data += fmt::format("{},{},{}\n", g, m.rows.size(), all ? 2 : 0);
  }
  write_file_atomic((d / kClaimsMapCsv).string(), data);

  // Layout, in pixels. A column is as wide as its labels need: each run's label over the run's columns.
  std::vector<std::vector<std::pair<int, int>>> runs;
  for (std::size_t k = 0; k < m.factors.size(); ++k) runs.push_back(label_runs(m, k));
  // Files named without the directory they share, said once beside the factor's name.
  std::vector<std::string> dirs, names;
  for (std::size_t k = 0; k < m.factors.size(); ++k) {
    std::vector<std::string> values;
    for (int g = 0; g < m.groups; ++g) values.push_back(m.values[g][k]);
    dirs.push_back(shared_directory(values));
    names.push_back(dirs.back().empty() ? m.factors[k] : m.factors[k] + " (in " + dirs.back() + ")");
  }
  auto label = [&](int g, std::size_t k) { return m.values[g][k].substr(dirs[k].size()); };
  double column_px = std::max(26, text_px(std::to_string(m.groups - 1), kMapLabelPt) + 8);
  for (std::size_t k = 0; k < m.factors.size(); ++k)
    for (const auto& [a, b] : runs[k])
      column_px = std::max(column_px, (text_px(label(a, k), kMapLabelPt) + 8.0) / (b - a + 1));
  column_px = std::min(column_px, 72.0);
  int left = 0;
  for (const std::string& r : m.rows) left = std::max(left, text_px("claim " + r, 12));
  for (const std::string& f : names) left = std::max(left, text_px(f, kMapLabelPt));
  left = std::max(left, text_px("all claims at once", 12)) + 28;
  const int right = 24;
  if (left + right + m.groups * column_px > kMapMaxWidthPx)
    column_px = std::max(kMapMinWidthPx, kMapMaxWidthPx - left - right) / static_cast<double>(m.groups);
  column_px = std::max(column_px, kMapMinWidthPx / static_cast<double>(m.groups));
  const int map_w = static_cast<int>(std::ceil(m.groups * column_px));
  const int width = left + map_w + right;
  const int row_h = 24, top = 96;
  const int map_h = row_h * static_cast<int>(m.rows.size() + 1);
  const int labels_top = top + map_h + 10;
  // A factor's labels stand upright when some run is too narrow for its label lying down (the fastest factor
  // of a wide grid): the row is then as tall as its longest label. Upright labels too narrow still are
  // thinned, every n-th run's label shown.
  constexpr int kLabelRowPx = 19, kUprightPx = 14;
  std::vector<bool> upright(m.factors.size(), false);
  std::vector<int> row_top, row_px;
  int labels_h = 0;
  for (std::size_t i = 0; i < m.factors.size(); ++i) {
    const std::size_t k = m.factors.size() - 1 - i;  // the fastest nearest the map
    int widest = 0;
    for (const auto& [a, b] : runs[k]) {
      widest = std::max(widest, text_px(label(a, k), kMapLabelPt));
      if (text_px(label(a, k), kMapLabelPt) + 4 > (b - a + 1) * column_px) upright[k] = true;
    }
    row_top.push_back(labels_top + labels_h);
    row_px.push_back(upright[k] ? widest + 10 : kLabelRowPx);
    labels_h += row_px.back();
  }
  const int height = labels_top + labels_h + 44;

  std::vector<std::string> ytics;
  for (std::size_t r = 0; r < m.rows.size(); ++r)
    ytics.push_back(fmt::format("{} {}", gp_string("claim " + m.rows[r]), r));
  ytics.push_back(fmt::format("\"all claims at once\" {}", m.rows.size()));
  // The group numbers on top, every k-th when they do not fit.
  const int number_px = text_px(std::to_string(m.groups - 1), kMapLabelPt) + 6;
  const int every = std::max(1, static_cast<int>(std::ceil(number_px / column_px)));
  std::vector<AxisTick> group_tics;
  for (int g = 0; g < m.groups; g += every) group_tics.push_back({static_cast<double>(g), std::to_string(g)});

  std::string gp = fmt::format(
      "# claims-map.gp: the verdict of each of the paper's claims (rows) at each combination of the other factors\n"
      "# (columns: the group of claims.csv, numbered on top), from {0}: green holds, grey inconclusive, red does\n"
      "# not hold; the top row is green where every claim holds at once. Under the map each column's values,\n"
      "# one row per factor: the fastest-changing nearest the map, an outer factor's value once over its block.\n"
      "# Written by stigmergy; run `gnuplot claims-map.gp` here.\n"
      "{1}"
      "set palette defined (0 \"#d62728\", 1 \"#c7c7c7\", 2 \"#2ca02c\")\n"
      "set cbrange [0:2]\n"
      "unset colorbox\n",
      kClaimsMapCsv, kCommonStyle);
  gp += terminal_loop_head("claims-map", width, height);
  gp += "  set termoption noenhanced\n";
  gp += fmt::format(
      "  set title \"Where the paper's claims hold\" font \",14\" offset 0,0.6\n"
      "  unset xlabel\n  unset ylabel\n  unset grid\n  set border 0\n  set tics scale 0\n"
      "  set lmargin at screen {0}\n  set rmargin at screen {1}\n  set tmargin at screen {2}\n"
      "  set bmargin at screen {3}\n"
      "  set xrange [-0.5:{4} - 0.5]\n  set x2range [-0.5:{4} - 0.5]\n  set yrange [-0.5:{5} + 0.5]\n"
      "  unset xtics\n  set ytics ({6})\n"
      "  set x2label \"group (claims.csv)\" font \",10\" offset 0,-0.4\n",
      screen_x(left, width), screen_x(left + map_w, width), screen_y(top, height), screen_y(top + map_h, height),
      m.groups, m.rows.size(), fmt::join(ytics, ", "));
  gp += axis_tics("x2", group_tics, {-0.5, m.groups - 0.5, map_w}, kMapLabelPt).commands;
  gp += "  set x2tics font \",10\"\n";
  // The stacked labels: the last factor (fastest) nearest the map.
  int tag = 10;
  for (std::size_t i = 0; i < m.factors.size(); ++i) {
    const std::size_t k = m.factors.size() - 1 - i;
    const int y = row_top[i] + row_px[i] / 2;
    gp += fmt::format("  set label {} {} at screen {}, screen {} right font \",{}\" tc rgb \"#555555\"\n", tag++,
                      gp_string(names[k]), screen_x(left - 10, width), screen_y(y, height), kMapLabelPt);
    int shown = 0;
    for (const auto& [a, b] : runs[k]) {
      const double span_px = (b - a + 1) * column_px;
      const int needed = upright[k] ? kUprightPx : text_px(label(a, k), kMapLabelPt) + 4;
      const int thin = needed <= span_px ? 1 : static_cast<int>(std::ceil(needed / span_px));
      if (shown++ % thin != 0) continue;
      gp += fmt::format("  set label {} {} at first {}, screen {} center {}font \",{}\"\n", tag++,
                        gp_string(label(a, k)), (a + b) / 2.0, screen_y(y, height),
                        upright[k] ? "rotate by 90 " : "", kMapLabelPt);
      if (b > a)  // a rule over the run of columns the label names
        gp += fmt::format("  set arrow {} from first {}, screen {} to first {}, screen {} nohead lw 1 "
                          "lc rgb \"#999999\"\n",
                          tag++, a - 0.42, screen_y(row_top[i] + 2, height), b + 0.42,
                          screen_y(row_top[i] + 2, height));
    }
  }
  // White gaps in the map between the runs of the two outermost factors that have runs longer than a column.
  double gap_lw = 3.0;
  for (std::size_t k = 0; k < m.factors.size() && gap_lw > 1.0; ++k) {
    if (runs[k].size() == static_cast<std::size_t>(m.groups)) break;  // one column per run: no blocks
    for (std::size_t r = 1; r < runs[k].size(); ++r)
      gp += fmt::format("  set arrow {} from first {}, graph 0 to first {}, graph 1 nohead lw {} "
                        "lc rgb \"white\" front\n",
                        tag++, runs[k][r].first - 0.5, runs[k][r].first - 0.5, gap_lw);
    gap_lw /= 2.5;
  }
  gp += fmt::format("  set arrow {} from graph 0, first {} to graph 1, first {} nohead lw 3 lc rgb \"white\" front\n",
                    tag++, static_cast<double>(m.rows.size()) - 0.5, static_cast<double>(m.rows.size()) - 0.5);
  gp += fmt::format(
      "  set key at screen {}, screen {} left bottom horizontal maxrows 1 Left reverse samplen 1.2 font \",10\"\n"
      "  set style fill solid 1.0 noborder\n"
      "  plot \"{}\" using \"group\":\"row\":\"verdict\" with image pixels notitle, \\\n"
      "       NaN with boxes lc rgb \"#2ca02c\" title \"holds\", \\\n"
      "       NaN with boxes lc rgb \"#c7c7c7\" title \"inconclusive\", \\\n"
      "       NaN with boxes lc rgb \"#d62728\" title \"does not hold\"\n"
      "  unset output\n}}\n",
      screen_x(left, width), screen_y(height - 8, height), kClaimsMapCsv);
  write_script(d / "claims-map.gp", gp);
  run_gnuplot(d.string(), "claims-map.gp");
}

std::string claims_caption(const fs::path& d) {
  const ClaimsMap m = read_claims_map(d);
  std::string columns = m.factors.empty()
                            ? "the one column is the whole design"
                            : fmt::format("each column is one combination of {}, named by the labels under the map "
                                          "(one row per factor, the fastest-changing nearest the map; an outer "
                                          "factor's value once over its block of columns) and numbered on top as "
                                          "in claims.csv's group column",
                                          spoken_list(m.factors));
  return fmt::format(
      "Each row is one of the paper's claims and each column one setting of the other factors: green holds, grey "
      "inconclusive, red does not hold, and the top row is green where every claim holds at once; {}. Each "
      "cell judges the runs of its group's controllers and robot counts, as reproduce does.",
      columns);
}

}  // namespace

std::vector<SweepFigureCaption> sweep_figure_captions(const std::string& dir) {
  const fs::path d(dir);
  std::vector<SweepFigureCaption> out;
  const SweepContext ctx = sweep_context(d);
  for (const ResponseFigure& f : response_figures(d, ctx))
    out.push_back({f.stem, f.by.empty() ? SweepFigureSection::kResponses : SweepFigureSection::kInteraction,
                   response_caption(f, ctx.cap_minutes)});
  if (fs::exists(d / "effects.csv"))
    out.push_back({"morris", SweepFigureSection::kMorris,
                   "Factors further right change the metric more (mu*, the mean absolute elementary effect, in the "
                   "metric's units per unit of the factor's range), and those high up (sigma, their spread) act "
                   "non-linearly or together with others. Each point is one factor in one stratum, its effects "
                   "averaged over the trajectories of that stratum."});
  if (fs::exists(d / "claims.csv")) out.push_back({"claims-map", SweepFigureSection::kClaims, claims_caption(d)});
  return out;
}

void write_sweep_figures(const std::string& dir) {
  require_gnuplot();
  const fs::path d(dir);
  const SweepContext ctx = sweep_context(d);
  for (const ResponseFigure& f : response_figures(d, ctx)) write_response_figure(d, f, ctx);
  if (fs::exists(d / "effects.csv")) write_morris_figure(d);
  if (fs::exists(d / "claims.csv")) write_claims_map(d);
}

}  // namespace stigmergy
