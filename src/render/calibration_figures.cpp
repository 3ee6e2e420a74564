// The figures of a calibration, drawn by gnuplot from its own CSV files: each parameter's marginal posterior in
// every generation (marginals.csv, weighted histograms computed here from particles.csv), the pairwise scatter of
// the last generation (posterior.csv) and the tolerance and acceptance against generation (generations.csv). Each
// script is kept beside its picture: `gnuplot NAME.gp` in the directory redraws it.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "report/reproduce_report.hpp"
#include "render/csv.hpp"
#include "render/gnuplot.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/outputs.hpp"
#include "stigmergy/render.hpp"

namespace stigmergy {

namespace {

namespace fs = std::filesystem;

constexpr const char* kMarginalsCsv = "marginals.csv";
constexpr int kPanelPx = 300;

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

// A parameter's axis over its prior's range; a log axis gets five tics spaced evenly on it (gnuplot's own are
// whole decades, often none within a prior's range).
std::string axis(const char* which, const Parameter& p) {
  std::string out = fmt::format("  {}set logscale {}\n  set {}range [{}:{}]\n", p.log ? "" : "un", which, which,
                                p.from, p.to);
  if (!p.log) return out + fmt::format("  set {}tics autofreq\n", which);
  std::vector<std::string> tics;
  for (int k = 0; k < 5; ++k) {
    const double x = p.value(p.coordinate(p.from) + (p.coordinate(p.to) - p.coordinate(p.from)) * k / 4.0);
    tics.push_back(fmt::format("\"{:.2g}\" {:.6g}", x, x));
  }
  return out + fmt::format("  set {}tics ({})\n", which, fmt::join(tics, ", "));
}

void write_marginals_figure(const fs::path& d, const std::vector<Parameter>& params, int generations) {
  const int n = static_cast<int>(params.size());
  const int cols = std::min(3, n), rows = (n + cols - 1) / cols;
  std::string gp = fmt::format(
      "# marginals.gp: each parameter's marginal posterior in every generation of the calibration, from {0}\n"
      "# (weighted histograms of particles.csv over the prior's range, densities per unit of the axis: the prior is\n"
      "# flat; log-uniform priors on a log axis, per unit of log10). Early generations faint, the last dark.\n"
      "# Written by stigmergy; restyle it and run `gnuplot marginals.gp` in this directory to redraw it.\n"
      "{1}"
      "sel(p, g, v) = (strcol(\"parameter\") eq p && column(\"generation\") == g) ? v : NaN\n",
      kMarginalsCsv, kCommonStyle);
  gp += terminal_loop_head("marginals", std::max(520, kPanelPx * cols + 80), kPanelPx * rows + 110);
  gp += "  set termoption noenhanced\n";
  gp += fmt::format("  set multiplot layout {},{} title \"Marginal posteriors by generation\" font \",14\"\n", rows, cols);
  gp += "  set ylabel \"density\"\n  set yrange [0:*]\n  set key top left font \",9\"\n";
  for (const Parameter& p : params) {
    gp += fmt::format("  set xlabel {}\n", gp_string(p.key)) + axis("x", p);
    std::vector<std::string> terms;
    for (int g = 0; g < generations; ++g)
      terms.push_back(fmt::format("\"{}\" using (sel({}, {}, column(\"x\"))):(column(\"density\")) with histeps lw {} "
                                  "lc rgb \"{}\" title {}",
                                  kMarginalsCsv, gp_string(p.key), g, g + 1 == generations ? 2.5 : 1.2,
                                  generation_colour(g, generations),
                                  g == 0 || g + 1 == generations ? gp_string(fmt::format("generation {}", g))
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
  gp += "  set termoption noenhanced\n  unset key\n";
  gp += fmt::format("  set multiplot layout {0},{0} title \"Posterior: pairs of parameters\" font \",14\"\n", n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      if (c > r) {
        gp += "  set multiplot next\n";
        continue;
      }
      const Parameter &x = params[c], &y = params[r];
      gp += fmt::format("  set xlabel {}\n  set ylabel {}\n", r == n - 1 ? gp_string(x.key) : "\"\"",
                        c == 0 ? gp_string(y.key) : "\"\"") +
            axis("x", x);
      if (r == c) {
        gp += "  unset logscale y\n  set yrange [0:*]\n  set ytics autofreq\n";
        gp += fmt::format("  plot \"{}\" using (sel({}, column(\"x\"))):(column(\"density\")) with histeps lw 2 lc rgb "
                          "\"#08306b\"\n",
                          kMarginalsCsv, gp_string(x.key));
      } else {
        gp += axis("y", y);
        gp += fmt::format("  plot \"posterior.csv\" using (column({})):(column({})):(0.4 + 1.6 * sqrt(column(\"weight\") "
                          "* STATS_records)) with points pt 7 ps variable lc rgb \"#2171b5\"\n",
                          gp_string(x.key), gp_string(y.key));
      }
    }
  gp += "  unset multiplot\n  unset output\n}\n";
  write_script(d / "pairs.gp", gp);
  run_gnuplot(d.string(), "pairs.gp");
}

void write_progress_figure(const fs::path& d) {
  std::string gp = fmt::format(
      "# progress.gp: the tolerance epsilon_t (log scale; generation 0's is infinite and not drawn) and the share\n"
      "# of proposals accepted against the generation, from generations.csv. Written by stigmergy; restyle it and\n"
      "# run `gnuplot progress.gp` in this directory to redraw it.\n"
      "{}"
      "finite(s) = (s eq \"inf\" || s eq \"\") ? NaN : real(s)\n",
      kCommonStyle);
  gp += terminal_loop_head("progress", 760, 640);
  gp += "  set multiplot layout 2,1 title \"ABC-SMC: tolerance and acceptance\" font \",14\" margins 0.12,0.96,0.1,0.9 "
        "spacing 0,0.12\n"
        "  set xlabel \"generation\"\n  set xtics 1\n  set xrange [-0.5:*]\n  unset key\n"
        "  set ylabel \"epsilon\"\n  set logscale y\n"
        "  set label 1 \"(a)\" at graph 0.01,1.07 font \",13\"\n"
        "  plot \"generations.csv\" using (column(\"generation\")):(finite(strcol(\"epsilon\"))) with linespoints lw 2 "
        "pt 7 lc rgb \"#1f77b4\"\n"
        "  unset logscale y\n  set ylabel \"acceptance rate\"\n  set yrange [0:1.05]\n"
        "  set label 1 \"(b)\" at graph 0.01,1.07 font \",13\"\n"
        "  plot \"generations.csv\" using (column(\"generation\")):(column(\"acceptance_rate\")) with linespoints lw 2 "
        "pt 7 lc rgb \"#d62728\"\n"
        "  unset multiplot\n  unset output\n}\n";
  write_script(d / "progress.gp", gp);
  run_gnuplot(d.string(), "progress.gp");
}

}  // namespace

void write_calibration_figures(const std::string& dir) {
  require_gnuplot();
  const fs::path d(dir);
  const std::vector<Parameter> params = parameters_of(read_csv((d / "posterior_summary.csv").string()));
  const int generations = write_marginals_csv(d, read_csv((d / "particles.csv").string()), params);
  write_marginals_figure(d, params, generations);
  write_pairs_figure(d, params, generations);
  write_progress_figure(d);
}

}  // namespace stigmergy
