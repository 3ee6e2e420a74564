// report.html: one self-contained page per output directory. Images are inlined as data URIs, the replay's
// data as JSON in the page, and the script is the page's own: it opens from a file with no network.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "render/calibration_figures.hpp"
#include "render/csv.hpp"
#include "render/png_preview.hpp"
#include "render/report_page.hpp"
#include "render/sweep_figures.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/outputs.hpp"
#include "stigmergy/render.hpp"
#include "stigmergy/run_record.hpp"

namespace stigmergy {

namespace {

namespace fs = std::filesystem;

// The replay's share of the page (brief: the report under about 5 MB): the puck events are kept whole (the
// cluster check needs their exact coordinates), and the robots' frames are thinned to a coarser period until
// their poses fit in the rest, at about 18 bytes a pose, but never below kMinReplayPoses.
constexpr std::size_t kReplayBytes = 3500000;
constexpr std::size_t kBytesPerPose = 18;
constexpr std::size_t kMinReplayPoses = 20000;
// Thinned periods divide a minute or are whole minutes, so that every recorded minute stays a frame.
constexpr int kThinningStrides[] = {1, 2, 3, 4, 5, 6, 10, 12, 15, 20, 30, 60};
constexpr double kPoseScale = 10000.0;  // 0.1 mm
constexpr double kAngleScale = 1000.0;  // mrad
// The snapshots' width in the page: the grid shows them a few hundred pixels wide, and 1,600 px still shows
// 10,000 robots' piles (docs/swarm/); the files beside the report keep their full size.
constexpr int kEmbeddedWidthPx = 1600;

std::string escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string base64(const std::string& bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 | static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += kAlphabet[v >> 6 & 63];
    out += kAlphabet[v & 63];
  }
  if (i < bytes.size()) {
    const bool two = i + 1 < bytes.size();
    const unsigned v =
        static_cast<unsigned char>(bytes[i]) << 16 | (two ? static_cast<unsigned char>(bytes[i + 1]) << 8 : 0u);
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += two ? kAlphabet[v >> 6 & 63] : '=';
    out += '=';
  }
  return out;
}

// An image of the directory as an <img> with a data URI: the SVG when there is one (it scales), else the PNG.
std::string figure(const fs::path& dir, const std::string& stem, const std::string& caption) {
  for (const auto& [ext, mime] : {std::pair{".svg", "image/svg+xml"}, std::pair{".png", "image/png"}}) {
    const fs::path file = dir / (stem + ext);
    if (!fs::exists(file)) continue;
    return fmt::format("<figure><img alt=\"{0}\" src=\"data:{1};base64,{2}\"><figcaption>{3}</figcaption></figure>\n",
                       escape(stem), mime, base64(read_whole_file(file.string())), caption);
  }
  return {};
}

// Inline markdown of claims.md: `code` and **bold**, after escaping.
std::string inline_md(const std::string& text) {
  std::string s = escape(text);
  s = std::regex_replace(s, std::regex("`([^`]+)`"), "<code>$1</code>");
  s = std::regex_replace(s, std::regex(R"(\*\*([^*]+)\*\*)"), "<b>$1</b>");
  return s;
}

std::string verdict_class(const std::string& cell) {
  if (cell.starts_with("holds")) return " class=\"verdict-holds\"";
  if (cell.starts_with("does not hold")) return " class=\"verdict-fails\"";
  if (cell.starts_with("inconclusive")) return " class=\"verdict-open\"";
  return "";
}

std::vector<std::string> table_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  for (std::size_t i = 1; i < line.size(); ++i) {
    if (line[i] == '|') {
      cells.push_back(cell);
      cell.clear();
    } else {
      cell += line[i];
    }
  }
  if (!cell.empty() && cell.find_first_not_of(' ') != std::string::npos) cells.push_back(cell);
  for (std::string& c : cells) {
    const std::size_t a = c.find_first_not_of(' '), b = c.find_last_not_of(' ');
    c = a == std::string::npos ? "" : c.substr(a, b - a + 1);
  }
  return cells;
}

// The markdown that claims.md uses: headings, pipe tables, lists with indented continuations, paragraphs.
std::string markdown_to_html(const std::string& md) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < md.size()) {
    const std::size_t end = std::min(md.find('\n', start), md.size());
    lines.push_back(md.substr(start, end - start));
    start = end + 1;
  }
  std::string out, paragraph;
  std::vector<std::string> items;
  auto flush = [&] {
    if (!paragraph.empty()) out += "<p>" + inline_md(paragraph) + "</p>\n";
    paragraph.clear();
    if (!items.empty()) {
      out += "<ul>\n";
      for (const std::string& item : items) out += "<li>" + inline_md(item) + "</li>\n";
      out += "</ul>\n";
    }
    items.clear();
  };
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    if (line.starts_with("|")) {
      flush();
      const std::vector<std::string> head = table_cells(line);
      out += "<div class=\"wide\"><table><thead><tr>";
      for (const std::string& h : head) out += "<th>" + inline_md(h) + "</th>";
      out += "</tr></thead><tbody>\n";
      std::size_t j = i + 1;
      if (j < lines.size() && lines[j].starts_with("|") && lines[j].find("---") != std::string::npos) ++j;
      for (; j < lines.size() && lines[j].starts_with("|"); ++j) {
        out += "<tr>";
        for (const std::string& c : table_cells(lines[j]))
          out += "<td" + verdict_class(c) + ">" + inline_md(c) + "</td>";
        out += "</tr>\n";
      }
      out += "</tbody></table></div>\n";
      i = j - 1;
    } else if (line.starts_with("#")) {
      flush();
      const std::size_t level = line.find_first_not_of('#');
      const int h = std::min(5, static_cast<int>(level) + 1);  // the page's own h1 is above
      out += fmt::format("<h{0}>{1}</h{0}>\n", h, inline_md(line.substr(std::min(line.size(), level + 1))));
    } else if (line.starts_with("- ") || line.starts_with("* ")) {
      if (!paragraph.empty()) flush();
      items.push_back(line.substr(2));
    } else if (line.starts_with("  ") && !items.empty()) {
      items.back() += " " + line.substr(line.find_first_not_of(' '));
    } else if (line.find_first_not_of(' ') == std::string::npos) {
      flush();
    } else {
      if (!items.empty()) flush();
      paragraph += (paragraph.empty() ? "" : " ") + line;
    }
  }
  flush();
  return out;
}

std::string csv_table(const Csv& csv) {
  std::string out = "<div class=\"wide\"><table><thead><tr>";
  for (const std::string& h : csv.header) out += "<th>" + escape(h) + "</th>";
  out += "</tr></thead><tbody>\n";
  for (const std::vector<std::string>& row : csv.rows) {
    out += "<tr>";
    for (const std::string& c : row) {
      const bool number = !c.empty() && c.find_first_not_of("0123456789.-+eE") == std::string::npos;
      out += fmt::format("<td{}>{}</td>", number ? " class=\"num\"" : "", c.empty() ? "–" : escape(c));
    }
    out += "</tr>\n";
  }
  return out + "</tbody></table></div>\n";
}

// The replay's data from minutes.csv, trajectory.csv and puck_events.csv, or null when there is no
// trajectory (a run recorded without one).
nlohmann::ordered_json replay_data(const fs::path& dir, const Scenario& s) {
  if (!fs::exists(dir / "trajectory.csv") || !fs::exists(dir / "puck_events.csv")) return nullptr;
  const Csv traj = read_csv((dir / "trajectory.csv").string());
  const Csv events = read_csv((dir / "puck_events.csv").string());
  const Csv minutes = read_csv((dir / "minutes.csv").string());
  const int tt = traj.column("time_s"), ti = traj.column("robot"), tx = traj.column("x_m"), ty = traj.column("y_m"),
            th = traj.column("theta_rad"), tp = traj.column("held_puck");
  // Frames: the distinct times, in file order (ascending), each with every robot.
  std::vector<long> times;
  std::map<long, std::size_t> first_row;
  int robots = 0;
  for (std::size_t r = 0; r < traj.rows.size(); ++r) {
    const long t = std::lround(traj.number(r, tt) * 100.0);
    if (times.empty() || times.back() != t) {
      times.push_back(t);
      first_row[t] = r;
    }
    robots = std::max(robots, static_cast<int>(traj.number(r, ti)) + 1);
  }
  if (times.empty() || robots == 0) return nullptr;
  const std::size_t event_bytes = fs::file_size(dir / "puck_events.csv");
  const std::size_t max_poses =
      std::max(kMinReplayPoses, event_bytes < kReplayBytes ? (kReplayBytes - event_bytes) / kBytesPerPose : 0);
  int stride = kThinningStrides[std::size(kThinningStrides) - 1];
  const double period_s = times.size() > 1 ? static_cast<double>(times[1] - times[0]) / 100.0 : 1.0;
  for (int k : kThinningStrides)
    if (times.size() / k * robots <= max_poses) {
      stride = k;
      break;
    }
  while (times.size() / stride * robots > max_poses) stride += 60;
  const long stride_cs = std::lround(stride * period_s * 100.0);
  nlohmann::ordered_json t = nlohmann::ordered_json::array(), pose = nlohmann::ordered_json::array();
  for (std::size_t f = 0; f < times.size(); ++f) {
    // A frame at every multiple of the thinned period (the minutes among them) and the last one.
    if (times[f] % stride_cs != 0 && f + 1 != times.size()) continue;
    std::vector<std::array<long, 4>> row(robots, {0, 0, 0, -1});
    for (std::size_t r = first_row[times[f]];
         r < traj.rows.size() && std::lround(traj.number(r, tt) * 100.0) == times[f]; ++r) {
      const int i = static_cast<int>(traj.number(r, ti));
      row[i] = {std::lround(traj.number(r, tx) * kPoseScale), std::lround(traj.number(r, ty) * kPoseScale),
                std::lround(traj.number(r, th) * kAngleScale), std::lround(traj.number(r, tp))};
    }
    t.push_back(times[f]);
    for (const auto& p : row)
      for (long v : p) pose.push_back(v);
  }
  const int et = events.column("time_s"), ep = events.column("puck"), ex = events.column("x_m"),
            ey = events.column("y_m"), eh = events.column("held_by");
  nlohmann::ordered_json ev = nlohmann::ordered_json::array();
  for (std::size_t r = 0; r < events.rows.size(); ++r) {
    ev.push_back(std::lround(events.number(r, et) * 100.0));
    ev.push_back(std::lround(events.number(r, ep)));
    ev.push_back(events.number(r, ex));  // exact: the replay's cluster count must equal minutes.csv
    ev.push_back(events.number(r, ey));
    ev.push_back(std::lround(events.number(r, eh)));
  }
  nlohmann::ordered_json mins = nlohmann::ordered_json::array();
  const int mm = minutes.column("minute"), mc = minutes.column("clusters"), ml = minutes.column("largest_cluster");
  for (std::size_t r = 0; r < minutes.rows.size(); ++r)
    mins.push_back(
        {std::lround(minutes.number(r, mm)), std::lround(minutes.number(r, mc)), std::lround(minutes.number(r, ml))});
  nlohmann::ordered_json j;
  j["arena_w"] = s.arena.width_m;
  j["arena_h"] = s.arena.height_m;
  j["puck_r"] = s.pucks.radius_m;
  j["robot_r"] = s.robots.radius_m;
  j["scoop_reach"] = s.robots.radius_m + s.pucks.radius_m;
  j["cluster_d"] = s.measure.cluster_distance_m;
  j["pucks"] = s.pucks.count;
  j["robots"] = robots;
  j["period_s"] = stride * period_s;
  j["scale"] = kPoseScale;
  j["angle_scale"] = kAngleScale;
  j["t"] = std::move(t);
  j["pose"] = std::move(pose);
  j["events"] = std::move(ev);
  j["minutes"] = std::move(mins);
  return j;
}

// JSON inside <script>: "</" would end the element early; "<\/" is the same JSON string.
std::string script_safe(std::string json) {
  for (std::size_t i = json.find("</"); i != std::string::npos; i = json.find("</", i + 2)) json.replace(i, 2, "<\\/");
  return json;
}

std::string page(const std::string& title, const std::string& lead, const std::string& body) {
  return fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      // No request of any kind leaves the page: everything it shows is inside it.
      "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; img-src data:; "
      "style-src 'unsafe-inline'; script-src 'unsafe-inline'\">\n"
      "<title>{0}</title>\n<style>{1}</style>\n</head>\n<body>\n<h1>{0}</h1>\n<p class=\"lead\">{2}</p>\n{3}"
      "<pre id=\"status\"></pre>\n<script>{4}</script>\n</body>\n</html>\n",
      escape(title), kReportCss, lead, body, kReportScript);
}

std::string run_report(const fs::path& dir) {
  const Scenario s = recorded_scenario(dir.string());
  nlohmann::json run = nlohmann::json::parse(read_whole_file((dir / "run.json").string()));
  const std::string title = fmt::format("stigmergy run: {}, {} robot{}, seed {}", controller_display_name(s.controller),
                                        s.robots.count, s.robots.count == 1 ? "" : "s", s.seed);
  std::string outcome;
  if (run.contains("minutes_to_single_cluster") && run["minutes_to_single_cluster"].is_number_integer())
    outcome = fmt::format("one cluster of all {} pucks at minute {}", s.pucks.count,
                          run["minutes_to_single_cluster"].get<int>());
  else
    outcome = fmt::format("censored at minute {}: no single cluster by the cap", run.value("minutes_recorded", 0));
  const std::string lead =
      fmt::format("Scenario \"{}\"; {}. A run of the simulator of Tsankova et al. (2005).", escape(s.name), escape(outcome));
  std::string body = "<h2>Outcome</h2>\n<table><tbody>\n";
  auto row = [&](const std::string& key, const std::string& value) {
    body += fmt::format("<tr><th>{}</th><td class=\"num\">{}</td></tr>\n", escape(key), escape(value));
  };
  row("outcome", outcome);
  std::vector<std::string> keys{"controller", "robots", "seed"};
  for (const OutcomeField& f : outcome_fields()) keys.emplace_back(f.name);
  for (const std::string& key : keys)
    if (run.contains(key))
      row(key, run[key].is_string() ? run[key].get<std::string>()
               : run[key].is_null() ? std::string("not reached (censored)")
                                    : run[key].dump());
  body += "</tbody></table>\n";

  if (const std::string curves =
          figure(dir, "curves",
                 "(a) Number of clusters and (b) largest cluster against time, one record a minute (minutes.csv); "
                 "as the paper's Figs. 6-9. Redraw: <code>gnuplot curves.gp</code>.");
      !curves.empty())
    body += "<h2>Curves</h2>\n" + curves;

  const std::vector<int> shots = snapshot_minutes_in(dir.string(), {ImageFormat::kPng, ImageFormat::kSvg});
  if (!shots.empty()) {
    body += "<h2>Snapshots</h2>\n<div class=\"snapshots\">\n";
    for (int m : shots) {
      const fs::path png = dir / snapshot_file_name(m, ImageFormat::kPng);
      const fs::path file = fs::exists(png) ? png : dir / snapshot_file_name(m, ImageFormat::kSvg);
      const char* mime = fs::exists(png) ? "image/png" : "image/svg+xml";
      // A PNG wider than kEmbeddedWidthPx is embedded scaled down (4,000 px swarm snapshots made a report of
      // 21.6 MB); the caption links the full-size file beside the report.
      const std::string image =
          fs::exists(png) ? png_preview(file.string(), kEmbeddedWidthPx) : read_whole_file(file.string());
      body += fmt::format(
          "<figure><img alt=\"minute {0}\" src=\"data:{1};base64,{2}\"><figcaption>Minute {0} "
          "(<a href=\"{3}\">{3}</a>)</figcaption></figure>\n",
          m, mime, base64(image), escape(file.filename().string()));
    }
    body += "</div>\n";
  }

  const nlohmann::ordered_json replay = replay_data(dir, s);
  if (!replay.is_null()) {
    body += fmt::format(
        "<h2>Replay</h2>\n<p>Pucks from puck_events.csv (every change of a puck's state) and robots from "
        "trajectory.csv, one frame every {:g} s of simulated time. Colours as in the snapshots: each cluster of two "
        "or more pucks in its own colour, largest first; single pucks grey. At each whole minute the replay's "
        "cluster count is checked against minutes.csv.</p>\n"
        "<div class=\"controls\"><button id=\"play\" type=\"button\">Play</button>\n"
        "<label>speed <select id=\"speed\"><option value=\"10\">10× (10 s/s)</option>"
        "<option value=\"30\">30×</option><option value=\"60\" selected>60× (1 min/s)</option>"
        "<option value=\"120\">120×</option><option value=\"300\">300× (5 min/s)</option>"
        "<option value=\"900\">900× (15 min/s)</option><option value=\"3600\">3600× (1 h/s)</option>"
        "</select></label>\n<span id=\"clock\"></span></div>\n"
        "<div id=\"replay-box\"><canvas id=\"arena\" width=\"640\" height=\"640\"></canvas></div>\n"
        "<div class=\"controls\"><input id=\"slider\" type=\"range\" min=\"0\" max=\"0\" value=\"0\" "
        "aria-label=\"time\"></div>\n"
        "<script id=\"replay-data\" type=\"application/json\">{}</script>\n",
        replay["period_s"].get<double>(), script_safe(replay.dump()));
  }

  body += "<h2>Scenario</h2>\n<details><summary>run.json</summary><pre>" + escape(run.dump(2)) + "</pre></details>\n";
  return page(title, lead, body);
}

std::string reproduce_report(const fs::path& dir) {
  std::string body;
  if (fs::exists(dir / "summary.csv")) {
    body +=
        "<h2>Summary</h2>\n<p>Per setting: runs, runs that reached one cluster, Kaplan-Meier median minutes to one "
        "cluster with its 95% interval, and the restricted mean (summary.csv).</p>\n";
    body += csv_table(read_csv((dir / "summary.csv").string()));
  }
  if (fs::exists(dir / "claims.md")) {
    const std::string claims = read_whole_file((dir / "claims.md").string());
    if (!claims.starts_with("#")) body += "<h2>Claims</h2>\n";  // claims.md's own title serves otherwise
    body += markdown_to_html(claims);
  }
  const std::string curves =
      figure(dir, "clusters",
             "Number of clusters against time: median of the runs (thick), 10-90% band, and thin lines for the "
             "first runs of each setting; as the paper's Figs. 6-9 (a). Redraw: <code>gnuplot clusters.gp</code>.") +
      figure(dir, "largest",
             "Largest cluster against time, as the paper's Figs. 6-9 (b). Redraw: <code>gnuplot largest.gp</code>.");
  if (!curves.empty()) body += "<h2>Curves</h2>\n" + curves;
  if (fs::exists(dir / "comparisons.csv")) {
    body += "<h2>Comparisons</h2>\n<details><summary>comparisons.csv</summary>\n";
    body += csv_table(read_csv((dir / "comparisons.csv").string()));
    body += "</details>\n";
  }
  return page("stigmergy reproduce: the paper's comparison",
              "Every controller with one and two robots, many seeded runs each (Tsankova et al. 2005, section 4).",
              body);
}

// A value of the header line of the directory's journal (a sweep's experiment, a calibration's name), or
// `fallback` when there is none.
std::string journal_header_value(const fs::path& dir, const char* key, const std::string& fallback) {
  std::ifstream in(dir / ".journal.jsonl");
  std::string line;
  if (in && std::getline(in, line)) {
    try {
      return nlohmann::json::parse(line).value(key, fallback);
    } catch (const std::exception&) {
    }
  }
  return fallback;
}

std::string sweep_title(const fs::path& dir) {
  const std::string experiment = journal_header_value(dir, "experiment", "");
  return experiment.empty() ? std::string("stigmergy sweep") : "stigmergy sweep: " + experiment;
}

std::string sweep_report(const fs::path& dir) {
  std::string body;
  const Csv design = read_csv((dir / "design.csv").string());
  const Csv points = read_csv((dir / "points.csv").string());
  const std::string lead = fmt::format(
      "{} design points; per point the Kaplan-Meier median minutes to one cluster with its 95% interval, the "
      "restricted mean to the cap and the share of runs completed (points.csv; every run in runs.csv).",
      design.rows.size());
  // The figures in the order and with the captions of the code that draws them.
  std::map<SweepFigureSection, std::string> figures;
  for (const SweepFigureCaption& c : sweep_figure_captions(dir.string()))
    figures[c.section] +=
        figure(dir, c.stem, fmt::format("{} Redraw: <code>gnuplot {}.gp</code>.", escape(c.caption), escape(c.stem)));
  const std::string& responses = figures[SweepFigureSection::kResponses];
  const std::string& interaction = figures[SweepFigureSection::kInteraction];
  if (!responses.empty()) body += "<h2>Responses</h2>\n" + responses;
  if (fs::exists(dir / "main_effects.csv"))
    body += "<details><summary>main_effects.csv: each factor ranked by the range of its restricted mean, the runs "
            "of every other factor pooled</summary>\n" +
            csv_table(read_csv((dir / "main_effects.csv").string())) + "</details>\n";
  if (!interaction.empty()) body += "<h2>The two factors that matter most, together</h2>\n" + interaction;
  if (fs::exists(dir / "effects.csv")) {
    body += "<h2>Morris screening</h2>\n" + figures[SweepFigureSection::kMorris];
    body += csv_table(read_csv((dir / "effects.csv").string()));
  }
  if (fs::exists(dir / "claims.csv")) {
    body += "<h2>The paper's claims across the design</h2>\n" + figures[SweepFigureSection::kClaims];
    body += "<details><summary>claims.csv</summary>\n" + csv_table(read_csv((dir / "claims.csv").string())) +
            "</details>\n";
  }
  body += "<h2>Points</h2>\n<details open><summary>points.csv</summary>\n" + csv_table(points) + "</details>\n";
  return page(sweep_title(dir), lead, body);
}

// A calibration: the posterior (posterior_summary.csv), how well it meets each target (targets.csv), the
// figures, the generations and calibrated.toml.
std::string calibration_report(const fs::path& dir) {
  const std::string name = journal_header_value(dir, "calibration", "a calibration");
  const Csv generations = read_csv((dir / "generations.csv").string());
  const Csv posterior = read_csv((dir / "posterior.csv").string());
  const int complete = generations.column("complete");
  int done = 0;
  for (const auto& row : generations.rows) done += row[complete] == "1" ? 1 : 0;
  const std::string lead = fmt::format(
      "ABC-SMC (Beaumont et al. 2009, with Del Moral et al. 2012's adaptive tolerance): {} generation{} of {} "
      "particles; the posterior is the last complete one. Every particle of every generation is in particles.csv.",
      done, done == 1 ? "" : "s", posterior.rows.size());
  std::string body;
  if (fs::exists(dir / "posterior_summary.csv"))
    body += "<h2>Posterior</h2>\n<p>Per parameter: its prior, and the weighted posterior median with its 5% and 95% "
            "points (posterior_summary.csv); <code>calibrated</code> is the value calibrated.toml sets.</p>\n" +
            csv_table(read_csv((dir / "posterior_summary.csv").string()));
  if (fs::exists(dir / "targets.csv"))
    body += "<h2>Targets</h2>\n<p>Per target: the value observed in the paper, its scale (the distance adds "
            "((simulated - observed) / scale)^2), and the posterior's simulated values: weighted median, 5% and 95% "
            "points (targets.csv).</p>\n" +
            csv_table(read_csv((dir / "targets.csv").string()));
  for (const CalibrationFigureCaption& c : calibration_figure_captions())
    body += figure(dir, c.stem, fmt::format("{} Redraw: <code>gnuplot {}.gp</code>.", escape(c.caption), escape(c.stem)));
  body += "<h2>Generations</h2>\n<p>generations.csv: proposals up to the last one accepted, the effective sample size "
          "of the weights, the runs simulated (every proposal evaluated), the runs early rejection saved, and their "
          "CPU seconds.</p>\n" +
          csv_table(generations);
  if (fs::exists(dir / "calibrated.toml"))
    body += "<h2>The calibrated scenario</h2>\n<details><summary>calibrated.toml</summary><pre>" +
            escape(read_whole_file((dir / "calibrated.toml").string())) + "</pre></details>\n";
  return page(fmt::format("stigmergy calibrate: {}", name), lead, body);
}

}  // namespace

void write_report(const std::string& dir) {
  const fs::path d(dir);
  std::string html;
  switch (output_kind(dir)) {
    case OutputKind::kRun:
      html = run_report(d);
      break;
    case OutputKind::kReproduce:
      html = reproduce_report(d);
      break;
    case OutputKind::kSweep:
      html = sweep_report(d);
      break;
    case OutputKind::kCalibration:
      html = calibration_report(d);
      break;
    case OutputKind::kUnknown:
      throw InputError(Problem{"DIR", "", dir, kOutputKinds});
  }
  write_file_atomic((d / "report.html").string(), html);
}

}  // namespace stigmergy
