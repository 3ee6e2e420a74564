// Reading an output directory back (run.json, pucks.csv, robots.csv), and `stigmergy plot`, which redraws
// every figure from those files without running the simulation again.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "render/csv.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/outputs.hpp"
#include "stigmergy/render.hpp"

namespace stigmergy {

namespace {

namespace fs = std::filesystem;

template <typename T>
void take(const nlohmann::json& j, const char* key, T& into) {
  if (j.is_object() && j.contains(key) && !j.at(key).is_null()) into = j.at(key).get<T>();
}

}  // namespace

const char* const kOutputKinds =
    "an output directory of `stigmergy run --out` (minutes.csv, run.json), of `stigmergy reproduce` (curves.csv), of "
    "`stigmergy sweep` (design.csv, points.csv) or of `stigmergy calibrate` (generations.csv, posterior.csv)";

OutputKind output_kind(const std::string& dir) {
  const fs::path d(dir);
  if (fs::exists(d / "minutes.csv") && fs::exists(d / "run.json")) return OutputKind::kRun;
  if (fs::exists(d / "curves.csv")) return OutputKind::kReproduce;
  if (fs::exists(d / "design.csv") && fs::exists(d / "points.csv")) return OutputKind::kSweep;
  if (fs::exists(d / "generations.csv") && fs::exists(d / "posterior.csv")) return OutputKind::kCalibration;
  return OutputKind::kUnknown;
}

Scenario recorded_scenario(const std::string& dir) {
  const std::string path = (fs::path(dir) / "run.json").string();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_whole_file(path));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(Problem{path, "", "", fmt::format("is not valid JSON: {}", e.what())});
  }
  Scenario s = paper_scenario();
  try {
    const nlohmann::json& sc = j.contains("scenario") ? j.at("scenario") : nlohmann::json::object();
    take(sc, "name", s.name);
    take(sc, "controller", s.controller);
    take(sc, "seed", s.seed);
    if (sc.contains("arena")) {
      take(sc["arena"], "width_m", s.arena.width_m);
      take(sc["arena"], "height_m", s.arena.height_m);
    }
    if (sc.contains("pucks")) {
      take(sc["pucks"], "count", s.pucks.count);
      take(sc["pucks"], "radius_m", s.pucks.radius_m);
    }
    if (sc.contains("robots")) {
      take(sc["robots"], "count", s.robots.count);
      take(sc["robots"], "radius_m", s.robots.radius_m);
    }
    if (sc.contains("sensors")) {
      take(sc["sensors"], "sector_centres_deg", s.sensors.sector_centres_deg);
      take(sc["sensors"], "sector_width_deg", s.sensors.sector_width_deg);
      take(sc["sensors"], "ir_range_m", s.sensors.ir_range_m);
    }
    if (sc.contains("gripper")) {
      // A run.json without the key was written before the capture model had a choice: the point window.
      std::string capture = "window";
      take(sc["gripper"], "capture", capture);
      if (!parse_capture(capture, s.gripper.capture))
        throw InputError(Problem{path, "scenario.gripper.capture", capture, "one of mouth, window"});
      take(sc["gripper"], "scoop_tolerance_m", s.gripper.scoop_tolerance_m);
      take(sc["gripper"], "mouth_half_width_m", s.gripper.mouth_half_width_m);
      take(sc["gripper"], "microswitch_tolerance_m", s.gripper.microswitch_tolerance_m);
    }
    if (sc.contains("motion")) take(sc["motion"], "dt_s", s.motion.dt_s);
    if (sc.contains("measure")) {
      take(sc["measure"], "cluster_distance_m", s.measure.cluster_distance_m);
      take(sc["measure"], "record_period_s", s.measure.record_period_s);
      take(sc["measure"], "max_minutes", s.measure.max_minutes);
    }
    // The run's own fields win over the scenario's: they are what the command line set.
    take(j, "controller", s.controller);
    take(j, "robots", s.robots.count);
    take(j, "seed", s.seed);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(Problem{path, "scenario", "", fmt::format("a field has the wrong type: {}", e.what())});
  }
  s.robots.initial_poses.clear();
  return s;
}

std::vector<int> recorded_minutes(const std::string& dir) {
  const Csv pucks = read_csv((fs::path(dir) / "pucks.csv").string());
  const int m = pucks.column("minute");
  std::set<int> minutes;
  for (std::size_t i = 0; i < pucks.rows.size(); ++i) minutes.insert(static_cast<int>(pucks.number(i, m)));
  return {minutes.begin(), minutes.end()};
}

World recorded_world(const Scenario& s, const std::string& dir, int minute) {
  const fs::path d(dir);
  const Csv pucks = read_csv((d / "pucks.csv").string());
  if (!fs::exists(d / "robots.csv"))
    throw InputError(Problem{(d / "robots.csv").string(), "", "",
                             "is missing: a snapshot needs the robots' poses (written by `stigmergy run --out` "
                             "since snapshots exist; run again to get it)"});
  const Csv robots = read_csv((d / "robots.csv").string());
  World w;
  w.derived = derive(s);
  const int pm = pucks.column("minute"), pp = pucks.column("puck"), px = pucks.column("x_m"), py = pucks.column("y_m"),
            ph = pucks.column("held_by");
  for (std::size_t i = 0; i < pucks.rows.size(); ++i) {
    if (static_cast<int>(pucks.number(i, pm)) != minute) continue;
    const double p = pucks.number(i, pp);
    if (p < 0 || p >= 1e7 || p != std::floor(p))
      throw InputError(Problem{pucks.path, "puck", pucks.rows[i][pp], "a puck index from 0"});
    const std::size_t k = static_cast<std::size_t>(p);
    if (k >= w.puck_x.size()) {
      w.puck_x.resize(k + 1, 0.0);
      w.puck_y.resize(k + 1, 0.0);
      w.puck_holder.resize(k + 1, kFloor);
    }
    w.puck_x[k] = pucks.number(i, px);
    w.puck_y[k] = pucks.number(i, py);
    w.puck_holder[k] = static_cast<int>(pucks.number(i, ph));
  }
  if (w.puck_x.empty()) throw InputError(Problem{pucks.path, "minute", fmt::format("{}", minute), "was not recorded"});
  // The concentration detectors read n from the scenario (eq. 1): the two must agree.
  if (static_cast<int>(w.puck_x.size()) != s.pucks.count)
    throw InputError(Problem{pucks.path, fmt::format("pucks at minute {}", minute), fmt::format("{}", w.puck_x.size()),
                             fmt::format("{}, the count in run.json", s.pucks.count)});
  const int rm = robots.column("minute"), ri = robots.column("robot"), rx = robots.column("x_m"),
            ry = robots.column("y_m"), rt = robots.column("theta_rad"), rh = robots.column("held_puck");
  for (std::size_t i = 0; i < robots.rows.size(); ++i) {
    if (static_cast<int>(robots.number(i, rm)) != minute) continue;
    const double index = robots.number(i, ri);
    if (index < 0 || index >= 1e6 || index != std::floor(index))
      throw InputError(Problem{robots.path, "robot", robots.rows[i][ri], "a robot index from 0"});
    const std::size_t k = static_cast<std::size_t>(index);
    if (k >= w.robots.size()) w.robots.resize(k + 1);
    Robot& r = w.robots[k];
    r.x_m = robots.number(i, rx);
    r.y_m = robots.number(i, ry);
    r.theta_rad = robots.number(i, rt);
    r.cos_theta = std::cos(r.theta_rad);
    r.sin_theta = std::sin(r.theta_rad);
    r.held_puck = static_cast<int>(robots.number(i, rh));
    if (r.held_puck >= static_cast<int>(w.puck_x.size()))
      throw InputError(Problem{robots.path, "held_puck", robots.rows[i][rh], "a puck of pucks.csv or -1"});
  }
  for (std::size_t p = 0; p < w.puck_holder.size(); ++p)
    if (w.puck_holder[p] >= static_cast<int>(w.robots.size()))
      throw InputError(Problem{pucks.path, "held_by", fmt::format("{}", w.puck_holder[p]),
                               fmt::format("a robot of robots.csv at minute {} or -1", minute)});
  // The grids as make_world sizes them: the cluster count and the IR sectors read them.
  file_floor_pucks(s, w);
  const int m = static_cast<int>(w.robots.size());
  w.robot_grid.reset(s.arena.width_m, s.arena.height_m,
                     std::max(2.0 * s.robots.radius_m, w.derived.ir_reach_m + s.robots.radius_m), m);
  for (int i = 0; i < m; ++i) w.robot_grid.insert(i, w.robots[i].x_m, w.robots[i].y_m);
  w.time_s = minute * s.measure.record_period_s;
  return w;
}

std::vector<std::string> plot_output_dir(const std::string& dir, const PlotOptions& options) {
  std::vector<std::string> notes;
  if (std::error_code ec; !fs::is_directory(dir, ec)) throw InputError(Problem{"DIR", "", dir, "no such directory"});
  const OutputKind kind = output_kind(dir);
  if (kind == OutputKind::kUnknown) throw InputError(Problem{"DIR", "", dir, kOutputKinds});
  require_gnuplot();  // before anything is redrawn, so that a missing gnuplot changes nothing
  if (kind == OutputKind::kCalibration) {
    if (!options.snapshot_minutes.empty())
      notes.push_back("--snapshots ignored: a calibration directory records no arena states");
    write_calibration_figures(dir);
    write_report(dir);
    return notes;
  }
  if (kind == OutputKind::kSweep) {
    if (!options.snapshot_minutes.empty())
      notes.push_back("--snapshots ignored: a sweep directory records no arena states");
    write_sweep_figures(dir);
    write_report(dir);
    return notes;
  }
  if (kind == OutputKind::kReproduce) {
    if (!options.snapshot_minutes.empty())
      notes.push_back("--snapshots ignored: a reproduce directory records no arena states");
    write_reproduce_figures(dir);
    write_report(dir);
    return notes;
  }

  const Scenario s = recorded_scenario(dir);
  std::vector<int> minutes = options.snapshot_minutes;
  if (minutes.empty()) {
    // The snapshots already there, whatever their format.
    minutes = snapshot_minutes_in(dir, {ImageFormat::kPng, ImageFormat::kSvg, ImageFormat::kPdf});
  }
  if (!minutes.empty()) {
    const std::vector<int> recorded = recorded_minutes(dir);
    for (int minute : minutes) {
      if (!std::binary_search(recorded.begin(), recorded.end(), minute)) {
        notes.push_back(fmt::format("snapshot at minute {} not drawn: the run recorded minutes {} to {}", minute,
                                    recorded.empty() ? 0 : recorded.front(), recorded.empty() ? 0 : recorded.back()));
        continue;
      }
      const World w = recorded_world(s, dir, minute);
      for (ImageFormat f : options.snapshot_formats)
        write_file_atomic((fs::path(dir) / snapshot_file_name(minute, f)).string(),
                          render_snapshot(s, w, minute, f, options.snapshot_style));
    }
  }
  write_run_figures(dir);
  write_report(dir);
  return notes;
}

}  // namespace stigmergy
