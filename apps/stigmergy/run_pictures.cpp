#include "run_pictures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <regex>

#include <fmt/format.h>

#include "stigmergy/error.hpp"
#include "stigmergy/outputs.hpp"

namespace stigmergy::cli {

void PictureOptions::add_to(CLI::App& app) {
  app.add_option("--snapshots", snapshot_minutes,
                 "Draw the arena at these minutes into --out as snapshot-MM.png and .svg (e.g. 0,6,11,16, as the "
                 "paper's Fig. 5)")
      ->delimiter(',')
      ->type_name("M,...");
  app.add_flag("--snapshot-sensors", snapshot_sensors,
               "Draw each robot's IR sectors (filled when they see a wall or robot) and its concentration sectors "
               "with their puck counts");
  app.add_option("--snapshot-formats", snapshot_formats, "Formats of the snapshots: png, svg, pdf (default png,svg)")
      ->type_name("LIST");
  app.add_option("--snapshot-width", snapshot_width_px,
                 "Width of the snapshots in pixels, 200 to 8000 (default 0: 800, or up to 4000 for a large arena)")
      ->type_name("PX");
  app.add_option("--trajectory-period", trajectory_period_s,
                 "Seconds of simulated time between the robot poses of trajectory.csv, which report.html replays "
                 "(default 1; 0: no trajectory and no replay)")
      ->type_name("S");
  app.add_option("--robots-every", robots_every,
                 "robots.csv: every robot at every N-th record (default 1: every minute), and always at the first and "
                 "the last; 0: those two only")
      ->type_name("N");
  app.add_flag("--no-figures", no_figures, "With --out: do not draw curves.png/svg nor write report.html (gnuplot not needed)");
}

RunPictures::RunPictures(const PictureOptions& options, const Scenario& s, const std::string& out_dir)
    : options_(options), s_(s), out_dir_(out_dir) {
  ProblemList problems("run");
  if (!options.snapshot_minutes.empty() && out_dir.empty())
    problems.add("--snapshots", fmt::format("{}", fmt::join(options.snapshot_minutes, ",")),
                 "needs --out DIR to write the pictures into");
  for (int m : options.snapshot_minutes)
    if (m < 0) problems.add("--snapshots", fmt::format("{}", m), "minutes from 0");
  if (options.snapshot_width_px != 0 && (options.snapshot_width_px < 200 || options.snapshot_width_px > 8000))
    problems.add("--snapshot-width", fmt::format("{}", options.snapshot_width_px), "0 (automatic) or 200 to 8000 pixels");
  if (options.robots_every < 0)
    problems.add("--robots-every", fmt::format("{}", options.robots_every),
                 "must be a whole number of records >= 0 (0: only the first and the last)");
  try {
    formats_ = parse_image_formats(options.snapshot_formats, "--snapshot-formats");
  } catch (const InputError& e) {
    for (const Problem& p : e.problems()) problems.add(p.where, p.value, p.allowed);
  }
  const double period = options.trajectory_period_s;
  if (period != 0.0) {
    // Every recorded minute must be a frame of the replay, so that its counter matches minutes.csv.
    const double steps = period / s.motion.dt_s;
    const double per_record = s.measure.record_period_s / s.motion.dt_s;
    const long whole = std::lround(steps);
    if (!std::isfinite(period) || period < 0 || whole < 1 || std::abs(steps - static_cast<double>(whole)) > 1e-6 ||
        std::lround(per_record) % whole != 0)
      problems.add("--trajectory-period", fmt::format("{}", period),
                   fmt::format("0, or a whole number of physics steps ({} s) that divides the record period ({} s)",
                               s.motion.dt_s, s.measure.record_period_s));
    else
      observe_every_steps_ = static_cast<int>(whole);
  }
  problems.throw_if_any();
  if (!out_dir.empty() && !options.no_figures) require_gnuplot();
}

void RunPictures::attach(RunOptions& run) {
  if (out_dir_.empty()) return;
  auto previous = std::move(run.on_record);
  run.on_record = [this, previous](const World& w, const MinuteRecord& r) {
    if (previous) previous(w, r);
    const int every = options_.robots_every;
    last_robots_.clear();
    append_robots_csv(r.minute == 0 || (every > 0 && r.minute % every == 0) ? robots_csv_ : last_robots_, w, r.minute);
    const auto& wanted = options_.snapshot_minutes;
    if (std::find(wanted.begin(), wanted.end(), r.minute) == wanted.end()) return;
    SnapshotStyle style;
    style.sensors = options_.snapshot_sensors;
    style.width_px = options_.snapshot_width_px;
    for (ImageFormat f : formats_)
      snapshots_[snapshot_file_name(r.minute, f)] = render_snapshot(s_, w, r.minute, f, style);
  };
  if (observe_every_steps_ > 0) {
    run.observe_every_steps = observe_every_steps_;
    run.on_observe = [this](const World& w) { replay_.observe(w, static_cast<double>(w.step) * s_.motion.dt_s); };
  }
}

bool is_run_picture(const std::string& name) {
  static const std::regex kPicture(
      R"((snapshot-\d+\.(png|svg|pdf))|(curves\.(png|svg|gp))|trajectory\.csv|puck_events\.csv|report\.html)");
  return std::regex_match(name, kPicture);
}

void RunPictures::add_record_files(RunFiles& files) const {
  files.robots_csv = robots_csv_ + last_robots_;
  if (observe_every_steps_ > 0) {
    files.trajectory_csv = replay_.trajectory_csv();
    files.puck_events_csv = replay_.puck_events_csv();
  }
}

void RunPictures::write(const RunResult& result, const std::string& out) {
  if (out_dir_.empty()) return;
  namespace fs = std::filesystem;
  const fs::path dir(out);
  for (const auto& [name, bytes] : snapshots_) write_file_atomic((dir / name).string(), bytes);
  const int last = result.minutes.back().minute;
  for (int m : options_.snapshot_minutes)
    if (m > last)
      std::fprintf(stderr, "stigmergy: note: snapshot at minute %d not drawn: the run ended at minute %d\n", m, last);
  if (options_.no_figures) return;  // README: --no-figures skips the figures and the report
  write_run_figures(out);
  write_report(out);
}

}  // namespace stigmergy::cli
