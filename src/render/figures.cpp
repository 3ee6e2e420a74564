// Curves like the paper's Figs. 6-9, drawn by gnuplot run as a subprocess on the CSV files. Each figure's
// script is kept beside it and reads its data by a relative path, so that a user can restyle it and rerun
// `gnuplot NAME.gp` in that directory.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "render/csv.hpp"
#include "render/gnuplot.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/outputs.hpp"
#include "stigmergy/render.hpp"
#include "stigmergy/reproduce.hpp"

namespace stigmergy {

namespace {

namespace fs = std::filesystem;

constexpr const char* kSampleRunsCsv = "sample_runs.csv";
// One colour per robot count (1, 2, ...), as the paper's figures pair one and two robots.
constexpr const char* kRobotColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"};

}  // namespace

void write_run_figures(const std::string& dir) {
  require_gnuplot();
  const fs::path d(dir);
  const Csv minutes = read_csv((d / "minutes.csv").string());
  (void)minutes.column("minute"), (void)minutes.column("clusters"), (void)minutes.column("largest_cluster");
  std::string title = "one run";
  int pucks = 0;
  if (fs::exists(d / "run.json")) {
    const Scenario s = recorded_scenario(dir);
    title = fmt::format("{}, {} robot{}, seed {}", controller_display_name(s.controller), s.robots.count,
                        s.robots.count == 1 ? "" : "s", s.seed);
    pucks = s.pucks.count;
  }
  std::string gp = fmt::format(
      "# curves.gp: the number of clusters and the largest cluster against time, from minutes.csv (as the\n"
      "# paper's Figs. 6-9 (a) and (b)). Written by stigmergy; restyle it and run `gnuplot curves.gp` in this\n"
      "# directory to redraw curves.png and curves.svg.\n"
      "{}"
      "figure_title = {}\n"
      "pucks = {}\n",
      kCommonStyle, gp_string(title), pucks);
  gp += terminal_loop_head("curves", 760, 680);
  gp += fmt::format(
      "  set multiplot layout 2,1 title figure_title font \",14\" margins 0.1,0.96,0.1,0.9 spacing 0,0.1\n"
      "  set xrange [0:*]\n"
      "  set ylabel \"number of clusters\"\n"
      "  set yrange [0:*]\n"
      "  set label 1 \"(a)\" at graph 0.01,1.07 font \",13\"\n"
      "  plot \"minutes.csv\" using \"minute\":\"clusters\" with linespoints lw 2 pt 7 ps 0.35 lc rgb \"{}\" notitle\n"
      "  set ylabel \"largest cluster (pucks)\"\n"
      "  if (pucks > 0) {{ set yrange [0:pucks * 1.05] }} else {{ set yrange [0:*] }}\n"
      "  set label 1 \"(b)\" at graph 0.01,1.07 font \",13\"\n"
      "  if (pucks > 0) {{\n"
      "    set label 2 sprintf(\"all %d pucks\", pucks) at graph 0.99, first pucks right offset 0,0.8 tc rgb "
      "\"#666666\"\n"
      "    plot \"minutes.csv\" using \"minute\":\"largest_cluster\" with linespoints lw 2 pt 7 ps 0.35 lc rgb \"{}\" "
      "notitle, \\\n"
      "      pucks with lines dt 2 lw 1.2 lc rgb \"#888888\" notitle\n"
      "    unset label 2\n"
      "  }} else {{\n"
      "    plot \"minutes.csv\" using \"minute\":\"largest_cluster\" with linespoints lw 2 pt 7 ps 0.35 lc rgb \"{}\" "
      "notitle\n"
      "  }}\n"
      "  unset label 1\n"
      "  unset multiplot\n"
      "  unset output\n"
      "}}\n",
      kRobotColours[0], kRobotColours[1], kRobotColours[1]);
  write_script(d / "curves.gp", gp);
  run_gnuplot(dir, "curves.gp");
}

namespace {

// sample_runs.csv (the first few runs of each setting, written with the sweep's result files): the thin lines.
bool has_sample_runs(const fs::path& d) { return fs::exists(d / kSampleRunsCsv); }

struct Measure {
  std::string file;    // clusters, largest
  std::string prefix;  // column prefix in curves.csv
  std::string sample;  // column in sample_runs.csv
  std::string title, ylabel, key;
};

}  // namespace

void write_reproduce_figures(const std::string& dir) {
  require_gnuplot();
  const fs::path d(dir);
  const Csv curves = read_csv((d / "curves.csv").string());
  const int c_col = curves.column("controller"), r_col = curves.column("robots");
  const int m_col = curves.column("minute");
  // Settings in the order of the design, then any other the file holds.
  std::vector<std::string> controllers;
  std::map<std::string, std::set<int>> robots_of;
  int runs_per_setting = 0;
  const int running_col = curves.find("running");
  for (std::size_t i = 0; i < curves.rows.size(); ++i) {
    const std::string& c = curves.rows[i][c_col];
    if (std::find(controllers.begin(), controllers.end(), c) == controllers.end()) controllers.push_back(c);
    robots_of[c].insert(static_cast<int>(curves.number(i, r_col)));
    if (running_col >= 0 && curves.number(i, m_col) == 0.0)
      runs_per_setting = std::max(runs_per_setting, static_cast<int>(curves.number(i, running_col)));
  }
  std::stable_sort(controllers.begin(), controllers.end(), [](const std::string& a, const std::string& b) {
    auto rank = [](const std::string& c) {
      const auto it = std::find(kReproduceControllers.begin(), kReproduceControllers.end(), c);
      return static_cast<int>(it - kReproduceControllers.begin());
    };
    return rank(a) < rank(b);
  });
  if (controllers.empty()) throw InputError(Problem{curves.path, "", "", "holds no rows to draw"});
  const bool samples = has_sample_runs(d);

  const std::vector<Measure> measures{
      {"clusters", "clusters", "clusters", "Number of clusters", "number of clusters", "right top"},
      {"largest", "largest", "largest_cluster", "Largest cluster", "largest cluster (pucks)", "right bottom"}};
  for (const Measure& m : measures) {
    for (const char* stat : {"_median", "_p10", "_p90"}) (void)curves.column(m.prefix + stat);
    const int panels = static_cast<int>(controllers.size());
    std::string gp = fmt::format(
        "# {0}.gp: {1} against time for each setting of the sweep, from curves.csv: the median of the runs\n"
        "# (thick) and the band from their 10th to 90th percentile{2} (as the paper's Figs. 6-9). Finished\n"
        "# runs hold their final value. Written by stigmergy; restyle it and run `gnuplot {0}.gp` in this\n"
        "# directory to redraw {0}.png and {0}.svg.\n"
        "{3}"
        "# A value of one setting, NaN for the other rows (gnuplot leaves NaN points out).\n"
        "setting(c, r, v) = (strcol(\"controller\") eq c && column(\"robots\") == r) ? v : NaN\n",
        m.file, m.title,
        samples ? fmt::format("; thin lines: the first runs of each setting, from {}", kSampleRunsCsv)
                : "",
        kCommonStyle);
    gp += terminal_loop_head(m.file, std::max(560, 400 * panels), 470);
    gp += fmt::format("  set multiplot layout 1,{} title {} font \",14\"\n", panels,
                      gp_string(fmt::format("{}: median and 10-90% of {}", m.title,
                                            runs_per_setting > 0 ? fmt::format("{} runs per setting", runs_per_setting)
                                                                 : std::string("the runs"))));
    gp += fmt::format("  set ylabel {}\n  set key {}\n  set xrange [0:*]\n", gp_string(m.ylabel), m.key);
    // At most five labelled minutes per panel, on a round step, so that the labels never run into each other
    // (at the 1,440-minute cap the default step of 200 crowded them into "800100012001400").
    gp += "  stats \"curves.csv\" using \"minute\" nooutput\n"
          "  xstep = 0\n"
          "  do for [step in \"1 2 5 10 15 30 60 120 180 240 360 480 720 1440 2880 5760\"] {\n"
          "    if (xstep == 0 && STATS_max / real(step) <= 4) { xstep = int(step) }\n"
          "  }\n"
          "  if (xstep > 0) { set xtics xstep } else { set xtics autofreq }\n";
    // One y scale for every panel, so that the controllers compare at a glance; from the data, so that the
    // script stays right for a new curves.csv.
    gp += fmt::format("  stats \"curves.csv\" using \"{}_p90\" nooutput\n  ymax = STATS_max\n", m.prefix);
    if (samples)
      gp += fmt::format("  stats \"{}\" using \"{}\" nooutput\n  ymax = (STATS_max > ymax) ? STATS_max : ymax\n",
                        kSampleRunsCsv, m.sample);
    gp += "  set yrange [0:ymax * 1.05]\n";
    for (int p = 0; p < panels; ++p) {
      const std::string& c = controllers[p];
      gp += fmt::format("  set title {}\n", gp_string(controller_display_name(c)));
      if (p == 1) gp += "  unset ylabel\n";
      std::vector<std::string> terms;
      int k = 0;
      for (int r : robots_of[c]) {
        const char* colour = kRobotColours[k++ % std::size(kRobotColours)];
        const std::string who = fmt::format("\"{}\", {}", c, r);
        terms.push_back(fmt::format(
            "\"curves.csv\" using (setting({0}, column(\"minute\"))):(setting({0}, column(\"{1}_p10\"))):"
            "(setting({0}, column(\"{1}_p90\"))) with filledcurves fs transparent solid 0.18 noborder lc rgb "
            "\"{2}\" notitle",
            who, m.prefix, colour));
        if (samples)
          terms.push_back(
              fmt::format("\"{3}\" using (setting({0}, column(\"minute\"))):(setting({0}, column(\"{1}\"))) with lines "
                          "lw 0.6 lc rgb \"{2}\" notitle",
                          who, m.sample, colour, kSampleRunsCsv));
      }
      k = 0;
      for (int r : robots_of[c]) {
        const char* colour = kRobotColours[k++ % std::size(kRobotColours)];
        terms.push_back(
            fmt::format("\"curves.csv\" using (setting(\"{0}\", {1}, column(\"minute\"))):(setting(\"{0}\", {1}, "
                        "column(\"{2}_median\"))) with lines lw 2.5 lc rgb \"{3}\" title \"{1} robot{4}\"",
                        c, r, m.prefix, colour, r == 1 ? "" : "s"));
      }
      gp += "  plot " + fmt::format("{}", fmt::join(terms, ", \\\n       ")) + "\n";
    }
    gp += "  unset multiplot\n  unset output\n}\n";
    write_script(d / (m.file + ".gp"), gp);
    run_gnuplot(dir, m.file + ".gp");
  }
}

}  // namespace stigmergy
