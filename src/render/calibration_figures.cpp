// The figures of a calibration, drawn by gnuplot from its own CSV files: each target's misfit under the posterior
// (misfits.csv, from targets.csv), each parameter's marginal posterior in every generation (marginals.csv,
// weighted histograms computed here from particles.csv), the pairwise scatter of the last generation
// (posterior.csv) and the tolerance and acceptance against generation (generations.csv). Each script is kept
// beside its picture: `gnuplot NAME.gp` in the directory redraws it. They follow the sweep's figure rules
// (issue 26): categories named on the axis, keys beside the panels, not over them.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "render/calibration_figures.hpp"
#include "render/csv.hpp"
#include "render/figure_marks.hpp"
#include "report/reproduce_report.hpp"
#include "render/gnuplot.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/outputs.hpp"
#include "stigmergy/render.hpp"

namespace stigmergy {

namespace {

namespace fs = std::filesystem;

constexpr const char* kMarginalsCsv = "marginals.csv";
constexpr const char* kMisfitsCsv = "misfits.csv";
constexpr int kPanelPx = 300;
constexpr double kKeyPt = 10;
constexpr int kPairTics = 3;  // a pairs panel is 180 to 300 pixels wide

struct Parameter {
  std::string key;
  bool log = false;
  double from = 0.0, to = 1.0;
  double coordinate(double x) const { return log ? std::log10(x) : x; }
  double value(double u) const { return log ? std::pow(10.0, u) : u; }
};

std::vector<Parameter> parameters_of(const Csv& summary) {
  std::vector<Parameter> out;
  const int key = summary.column("parameter"), scale = summary.column("scale");
  const int from = summary.column("prior_from"), to = summary.column("prior_to");
  for (std::size_t i = 0; i < summary.rows.size(); ++i)
    out.push_back({summary.rows[i][key], summary.rows[i][scale] == "log", summary.number(i, from), summary.number(i, to)});
  if (out.empty()) throw InputError(Problem{summary.path, "", "", "lists no parameters to draw"});
  return out;
}

// A colour from light to dark blue: the early generations faint, the last one strong.
std::string generation_colour(int g, int generations) {
  const double t = generations > 1 ? static_cast<double>(g) / (generations - 1) : 1.0;
  auto mix = [&](int a, int b) { return static_cast<int>(std::lround(a + (b - a) * t)); };
  return fmt::format("#{:02x}{:02x}{:02x}", mix(0xc6, 0x08), mix(0xdb, 0x30), mix(0xef, 0x6b));
}

// Weighted histograms of every parameter in every generation, as densities over the prior's range (per unit of
// log10 for a log-uniform prior, drawn on a log axis), so that the prior itself is a flat line.
int write_marginals_csv(const fs::path& d, const Csv& particles, const std::vector<Parameter>& params) {
  const int generation = particles.column("generation"), weight = particles.column("weight");
  int generations = 0;
  for (std::size_t i = 0; i < particles.rows.size(); ++i)
    generations = std::max(generations, static_cast<int>(particles.number(i, generation)) + 1);
  // About two bins per square root of the population (a histogram's usual resolution), 6 to 30.
  const double population = static_cast<double>(particles.rows.size()) / std::max(1, generations);
  const int kBins = std::clamp(static_cast<int>(std::lround(2.0 * std::sqrt(population))), 6, 30);
  std::string out = "parameter,generation,x,density\n";
  for (const Parameter& p : params) {
    const int column = particles.column(p.key);
    const double lo = p.coordinate(p.from), width = (p.coordinate(p.to) - lo) / kBins;
    for (int g = 0; g < generations; ++g) {
      std::vector<double> mass(kBins, 0.0);
      double total = 0.0;
      for (std::size_t i = 0; i < particles.rows.size(); ++i) {
        if (static_cast<int>(particles.number(i, generation)) != g) continue;
        const int bin = std::clamp(static_cast<int>((p.coordinate(particles.number(i, column)) - lo) / width), 0, kBins - 1);
        mass[bin] += particles.number(i, weight);
        total += particles.number(i, weight);
      }
      if (total <= 0.0) continue;
      for (int b = 0; b < kBins; ++b)
        out += fmt::format("{},{},{},{}\n", p.key, g, result_number(p.value(lo + (b + 0.5) * width)),
                           result_number(mass[b] / total / width));
      out += "\n";  // gnuplot breaks the line between generations
    }
  }
  write_file_atomic((d / kMarginalsCsv).string(), out);
  return generations;
}

// A parameter's axis over its prior's range, with about `count` tics, so that they fit a panel side by side: a
// linear axis at a round step (1, 2, 2.5 or 5 times a power of ten; gnuplot's own crowd a 300-pixel panel), a log
// axis at `count` points spaced evenly on it (gnuplot's own are whole decades, often none within a prior's range).
std::string axis(const char* which, const Parameter& p, int count = 5) {
  std::string out = fmt::format("  {}set logscale {}\n  set {}range [{}:{}]\n", p.log ? "" : "un", which, which,
                                p.from, p.to);
  std::vector<std::string> tics;
  if (p.log) {
    for (int k = 0; k < count; ++k) {
      const double x = p.value(p.coordinate(p.from) + (p.coordinate(p.to) - p.coordinate(p.from)) * k / (count - 1.0));
      tics.push_back(fmt::format("\"{:.2g}\" {:.6g}", x, x));
    }
  } else {
    const double raw = (p.to - p.from) / (count - 1.0), decade = std::pow(10.0, std::floor(std::log10(raw)));
    double step = 10.0 * decade;
    for (double m : {1.0, 2.0, 2.5, 5.0})
      if (m * decade >= raw) {
        step = m * decade;
        break;
      }
    for (double k = std::ceil(p.from / step - 1e-9); k * step <= p.to + 1e-9 * step; k += 1.0) {
      const double x = k * step;
      tics.push_back(fmt::format("\"{:.3g}\" {:.6g}", std::abs(x) < 1e-12 * step ? 0.0 : x, x));
    }
  }
  return out + fmt::format("  set {}tics ({})\n", which, fmt::join(tics, ", "));
}

void write_marginals_figure(const fs::path& d, const std::vector<Parameter>& params, int generations) {
  const int n = static_cast<int>(params.size());
  const int cols = std::min(3, n), rows = (n + cols - 1) / cols;
  const std::string first = generations > 1 ? "generation 0 (from the prior)" : "generation 0";
  const std::string last = fmt::format("generation {} (the posterior)", generations - 1);
  // The panels, then the key in a column of its own beside them.
  const int key_w = std::max(text_px(first, kKeyPt), text_px(last, kKeyPt)) + 60;
  const int left = 80, gap_x = 95, top = 60, gap_y = 80, bottom = 75;
  const int width = left + cols * kPanelPx + (cols - 1) * gap_x + 30 + key_w;
  const int height = top + rows * (kPanelPx - 40) + (rows - 1) * gap_y + bottom;
  std::string gp = fmt::format(
      "# marginals.gp: each parameter's marginal posterior in every generation of the calibration, from {0}\n"
      "# (weighted histograms of particles.csv over the prior's range, densities per unit of the axis: the prior is\n"
      "# flat; log-uniform priors on a log axis, per unit of log10). Early generations faint, the last dark.\n"
      "# Written by stigmergy; restyle it and run `gnuplot marginals.gp` in this directory to redraw it.\n"
      "{1}"
      "sel(p, g, v) = (strcol(\"parameter\") eq p && column(\"generation\") == g) ? v : NaN\n",
      kMarginalsCsv, kCommonStyle);
  gp += terminal_loop_head("marginals", width, height);
  gp += "  set termoption noenhanced\n";
  gp += fmt::format(
      "  set multiplot layout {},{} title \"Marginal posteriors by generation\" font \",14\" margins {},{},{},{} "
      "spacing {},{}\n",
      rows, cols, screen_x(left, width), screen_x(width - key_w - 30, width), screen_y(height - bottom, height),
      screen_y(top, height), screen_x(gap_x, width), fmt::format("{:.4f}", static_cast<double>(gap_y) / height));
  gp += "  set ylabel \"density\"\n  set yrange [0:*]\n";
  for (int i = 0; i < n; ++i) {
    const Parameter& p = params[static_cast<std::size_t>(i)];
    // One key for every panel, beside them: the first panel's.
    gp += i == 0 ? fmt::format("  set key at screen {}, screen {} left top Left reverse noopaque font \",{}\"\n",
                               screen_x(width - key_w, width), screen_y(top, height), kKeyPt)
                 : i == 1 ? "  unset key\n"
                          : "";
    gp += fmt::format("  set xlabel {}\n", gp_string(p.key)) + axis("x", p);
    std::vector<std::string> terms;
    for (int g = 0; g < generations; ++g)
      terms.push_back(fmt::format("\"{}\" using (sel({}, {}, column(\"x\"))):(column(\"density\")) with histeps lw {} "
                                  "lc rgb \"{}\" title {}",
                                  kMarginalsCsv, gp_string(p.key), g, g + 1 == generations ? 2.5 : 1.2,
                                  generation_colour(g, generations),
                                  g + 1 == generations ? gp_string(last)
                                  : g == 0             ? gp_string(first)
                                                       : std::string("\"\"")));
    gp += "  plot " + fmt::format("{}", fmt::join(terms, ", \\\n       ")) + "\n";
  }
  gp += "  unset multiplot\n  unset output\n}\n";
  write_script(d / "marginals.gp", gp);
  run_gnuplot(d.string(), "marginals.gp");
}

// The last generation's particles, every pair of parameters: scatter below the diagonal (the point's area by its
// weight), the marginal on it.
void write_pairs_figure(const fs::path& d, const std::vector<Parameter>& params, int generations) {
  const int n = static_cast<int>(params.size());
  std::string gp = fmt::format(
      "# pairs.gp: the pairwise scatter of the posterior (posterior.csv, the last generation): parameter against\n"
      "# parameter below the diagonal, each particle's area by its weight; each marginal on the diagonal ({0}).\n"
      "# Written by stigmergy; restyle it and run `gnuplot pairs.gp` in this directory to redraw it.\n"
      "{1}"
      "n = {2}\n"
      "sel(p, v) = (strcol(\"parameter\") eq p && column(\"generation\") == {3}) ? v : NaN\n",
      kMarginalsCsv, kCommonStyle, n, generations - 1);
  // STATS_records: the posterior's size, for the points' scale (a weight of 1/N is the average point).
  gp += "stats \"posterior.csv\" using (column(\"weight\")) nooutput\n";
  const int side = std::max(180, std::min(kPanelPx, 1400 / std::max(1, n)));
  gp += terminal_loop_head("pairs", side * n + 120, side * n + 110);
  gp += "  set termoption noenhanced\n  unset key\n  set tics font \",9\"\n";
  gp += fmt::format("  set multiplot layout {0},{0} title \"Posterior: pairs of parameters\" font \",14\"\n", n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      if (c > r) {
        gp += "  set multiplot next\n";
        continue;
      }
      const Parameter &x = params[c], &y = params[r];
      gp += fmt::format("  set xlabel {} font \",9\"\n  set ylabel {} font \",9\"\n", r == n - 1 ? gp_string(x.key) : "\"\"",
                        c == 0 ? gp_string(y.key) : "\"\"") +
            axis("x", x, kPairTics);
      if (r == c) {
        gp += "  unset logscale y\n  set yrange [0:*]\n  set ytics autofreq\n";
        gp += fmt::format("  plot \"{}\" using (sel({}, column(\"x\"))):(column(\"density\")) with histeps lw 2 lc rgb "
                          "\"#08306b\"\n",
                          kMarginalsCsv, gp_string(x.key));
      } else {
        gp += axis("y", y, kPairTics);
        gp += fmt::format("  plot \"posterior.csv\" using (column({})):(column({})):(0.4 + 1.6 * sqrt(column(\"weight\") "
                          "* STATS_records)) with points pt 7 ps variable lc rgb \"#2171b5\"\n",
                          gp_string(x.key), gp_string(y.key));
      }
    }
  gp += "  unset multiplot\n  unset output\n}\n";
  write_script(d / "pairs.gp", gp);
  run_gnuplot(d.string(), "pairs.gp");
}

// Each target's misfit under the posterior, in its own scale: (simulated - observed) / scale at the posterior's
// weighted median, a bar from its 5% to its 95% point; the band within one scale of the paper's value shaded.
// The targets are named on the axis (broken or rotated when long, as the sweep's categories).
void write_targets_figure(const fs::path& d) {
  const Csv targets = read_csv((d / "targets.csv").string());
  const int name = targets.column("target"), observed = targets.column("observed"), scale = targets.column("scale");
  const int median = targets.column("median"), q05 = targets.column("q05"), q95 = targets.column("q95");
  std::string csv = "target,x,misfit,low,high\n";
  std::vector<AxisTick> ticks;
  for (std::size_t i = 0; i < targets.rows.size(); ++i) {
    const double o = targets.number(i, observed), s = targets.number(i, scale);
    auto misfit = [&](int column) { return result_number((targets.number(i, column) - o) / s); };
    csv += fmt::format("{},{},{},{},{}\n", targets.rows[i][name], i, misfit(median), misfit(q05), misfit(q95));
    ticks.push_back({static_cast<double>(i), targets.rows[i][name]});
  }
  write_file_atomic((d / kMisfitsCsv).string(), csv);
  const double n = static_cast<double>(ticks.size());
  const int left = 90, plot_w = std::clamp(105 * static_cast<int>(ticks.size()), 420, 1300), gap = 40;
  const AxisTics tics = axis_tics("x", ticks, {-0.5, n - 0.5, plot_w});
  const char* kPoint = "posterior: weighted median, 5% to 95%";
  const char* kBand = "within one scale of the paper";
  const int key_w = std::max(text_px(kPoint, kKeyPt), text_px(kBand, kKeyPt)) + 60;
  const int top = 70, plot_h = 340, below = tics.height_px + 70;
  const int width = std::max(left, tics.overhang_px + 12) + plot_w + gap + key_w;
  const int height = top + plot_h + below;
  const int plot_left = width - key_w - gap - plot_w;
  std::string gp = fmt::format(
      "# targets.gp: each target's misfit under the posterior, (simulated - observed) / scale, from {0} (made from\n"
      "# targets.csv): the point at the posterior's weighted median, the bar from its 5% to its 95% point; the shaded\n"
      "# band is within one scale of the paper's value (a distance of at most 1 from that target). Written by\n"
      "# stigmergy; restyle it and run `gnuplot targets.gp` in this directory to redraw it.\n"
      "{1}",
      kMisfitsCsv, kCommonStyle);
  gp += terminal_loop_head("targets", width, height);
  gp += "  set termoption noenhanced\n";  // target names such as rules-over-immune-2 are written as they are
  gp += fmt::format("  set title \"Targets: the posterior's misfit, in each target's scale\" font \",14\"\n"
                    "  set lmargin at screen {}\n  set rmargin at screen {}\n  set tmargin at screen {}\n"
                    "  set bmargin at screen {}\n",
                    screen_x(plot_left, width), screen_x(plot_left + plot_w, width), screen_y(top, height),
                    screen_y(top + plot_h, height));
  gp += fmt::format("  set xrange [-0.5:{}]\n", n - 0.5) + tics.commands;
  gp += fmt::format("  set xlabel \"target\" offset 0,{}\n", -1.25 * (tics.lines - 1));
  gp += "  set ylabel \"(simulated - observed) / scale\"\n  set yrange [*<-1.5:1.5<*]\n  set grid ytics\n";
  gp += "  set object 1 rect from graph 0, first -1 to graph 1, first 1 behind fc rgb \"#e5f5e0\" fs solid noborder\n";
  gp += fmt::format("  set key at screen {}, screen {} left top Left reverse noopaque font \",{}\"\n",
                    screen_x(width - key_w, width), screen_y(top, height), kKeyPt);
  gp += fmt::format(
      "  plot NaN with boxes fs solid noborder fc rgb \"#e5f5e0\" title {0}, \\\n"
      "       0 with lines lc rgb \"#555555\" dt 2 notitle, \\\n"
      "       \"{1}\" using (column(\"x\")):(column(\"misfit\")):(column(\"low\")):(column(\"high\")) with yerrorbars "
      "pt 7 ps 1.2 lw 2 lc rgb \"#08519c\" title {2}\n",
      gp_string(kBand), kMisfitsCsv, gp_string(kPoint));
  gp += "  unset output\n}\n";
  write_script(d / "targets.gp", gp);
  run_gnuplot(d.string(), "targets.gp");
}

// A calibration of one generation has no finite epsilon yet (generation 0 accepts every draw): panel (a) then
// says so on fixed axes, since gnuplot refuses to autoscale an axis with no point on it.
void write_progress_figure(const fs::path& d) {
  const Csv generations = read_csv((d / "generations.csv").string());
  const int epsilon = generations.column("epsilon");
  bool any_finite = false;
  for (const auto& row : generations.rows) any_finite = any_finite || (row[epsilon] != "inf" && !row[epsilon].empty());
  std::string gp = fmt::format(
      "# progress.gp: the tolerance epsilon_t (log scale; generation 0's is infinite and not drawn) and the share\n"
      "# of proposals accepted against the generation, from generations.csv. Written by stigmergy; restyle it and\n"
      "# run `gnuplot progress.gp` in this directory to redraw it.\n"
      "{}"
      "finite(s) = (s eq \"inf\" || s eq \"\") ? NaN : real(s)\n",
      kCommonStyle);
  gp += terminal_loop_head("progress", 760, 640);
  gp += fmt::format(
      "  set multiplot layout 2,1 title \"ABC-SMC: tolerance and acceptance\" font \",14\" margins 0.12,0.96,0.1,0.9 "
      "spacing 0,0.12\n"
      "  set xlabel \"generation\"\n  set xtics 1\n  set xrange [-0.5:{}]\n  unset key\n"
      "  set ylabel \"epsilon\"\n  set logscale y\n",
      static_cast<double>(std::max<std::size_t>(generations.rows.size(), 1)) - 0.5);
  gp += any_finite ? "  set yrange [*:*]\n  unset label 2\n"
                   : "  set yrange [1:10]\n  set label 2 \"no finite epsilon yet: generation 0 accepts every draw from "
                     "the prior\" at graph 0.5,0.5 center tc rgb \"#555555\"\n";
  gp += "  set label 1 \"(a)\" at graph 0.01,1.07 font \",13\"\n"
        "  plot \"generations.csv\" using (column(\"generation\")):(finite(strcol(\"epsilon\"))) with linespoints lw 2 "
        "pt 7 lc rgb \"#1f77b4\"\n"
        "  unset label 2\n  unset logscale y\n  set ylabel \"acceptance rate\"\n  set yrange [0:1.05]\n"
        "  set label 1 \"(b)\" at graph 0.01,1.07 font \",13\"\n"
        "  plot \"generations.csv\" using (column(\"generation\")):(column(\"acceptance_rate\")) with linespoints lw 2 "
        "pt 7 lc rgb \"#d62728\"\n"
        "  unset multiplot\n  unset output\n}\n";
  write_script(d / "progress.gp", gp);
  run_gnuplot(d.string(), "progress.gp");
}

}  // namespace

std::vector<CalibrationFigureCaption> calibration_figure_captions() {
  return {
      {"targets",
       "A bar that reaches the shaded band is a finding of the paper the posterior reproduces; a bar wholly outside it "
       "is one it misses, by as many of the target's scales as the axis says. Each point is the posterior's weighted "
       "median of (simulated - observed) / scale, its bar the 5% to 95% points (targets.csv)."},
      {"marginals",
       "A marginal that narrows away from the flat prior is a parameter the targets identify; one that stays flat is "
       "one they leave open. Weighted histograms over the prior's range, in every generation (the early ones faint), "
       "log-uniform priors per unit of log10 on a log axis."},
      {"pairs",
       "Particles along a curve or a diagonal band are two parameters the targets trade against each other (they fix "
       "a combination, not each alone); a round cloud is two identified independently. The posterior's particles, each "
       "point's area by its weight, each parameter's marginal on the diagonal."},
      {"progress",
       "Epsilon falls as the population closes on the targets; once it levels off while the acceptance rate keeps "
       "falling, another generation buys little. The tolerance (log scale) and the share of proposals accepted in "
       "each generation (generations.csv)."},
  };
}

void write_calibration_figures(const std::string& dir) {
  require_gnuplot();
  const fs::path d(dir);
  const std::vector<Parameter> params = parameters_of(read_csv((d / "posterior_summary.csv").string()));
  const int generations = write_marginals_csv(d, read_csv((d / "particles.csv").string()), params);
  write_targets_figure(d);
  write_marginals_figure(d, params, generations);
  write_pairs_figure(d, params, generations);
  write_progress_figure(d);
}

}  // namespace stigmergy
