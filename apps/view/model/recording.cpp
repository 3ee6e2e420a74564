#include "view/model/recording.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "render/csv.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/render.hpp"

namespace stigmergy::view {

namespace {

namespace fs = std::filesystem;

std::string row_of(const Csv& csv, std::size_t row) { return fmt::format("{}, row {}", csv.path, row + 2); }

// A cell that must be a whole number in [lo, hi].
int whole(const Csv& csv, std::size_t row, int column, long lo, long hi, const char* allowed) {
  const double v = csv.number(row, column);
  if (!(v >= static_cast<double>(lo) && v <= static_cast<double>(hi)) || v != std::floor(v))
    throw InputError(Problem{row_of(csv, row), csv.header[column], csv.rows[row][column], allowed});
  return static_cast<int>(v);
}

double finite(const Csv& csv, std::size_t row, int column) {
  const double v = csv.number(row, column);
  if (!std::isfinite(v))
    throw InputError(Problem{row_of(csv, row), csv.header[column], csv.rows[row][column], "a finite number"});
  return v;
}

std::int64_t centiseconds(const Csv& csv, std::size_t row, int column) {
  const double t = csv.number(row, column);
  if (!std::isfinite(t) || t < 0.0 || t > 1e9)
    throw InputError(Problem{row_of(csv, row), csv.header[column], csv.rows[row][column], "a time in seconds from 0"});
  return std::llround(t * 100.0);
}

void require_file(const fs::path& path, const char* why) {
  if (!fs::is_regular_file(path)) throw InputError(Problem{path.string(), "", "", why});
}

}  // namespace

Recording::Recording(const std::string& dir) : dir_(dir) {
  const fs::path d(dir);
  if (std::error_code ec; !fs::is_directory(d, ec)) throw InputError(Problem{"--replay", "", dir, "no such directory"});
  require_file(d / "run.json", "is missing: --replay needs a directory written by `stigmergy run --out`");
  require_file(d / "minutes.csv", "is missing: --replay needs a directory written by `stigmergy run --out`");
  require_file(d / "trajectory.csv",
               "is missing: the run was recorded with --trajectory-period 0, which keeps no replay");
  require_file(d / "puck_events.csv",
               "is missing: the run was recorded with --trajectory-period 0, which keeps no replay");
  s_ = recorded_scenario(dir);
  s_.source = (d / "run.json").string();
  validate(s_);
  robots_ = s_.robots.count;
  const int n = s_.pucks.count;

  const Csv traj = read_csv((d / "trajectory.csv").string());
  const int tt = traj.column("time_s"), ti = traj.column("robot"), tx = traj.column("x_m"), ty = traj.column("y_m"),
            th = traj.column("theta_rad"), tp = traj.column("held_puck");
  const std::string robot_range = fmt::format("a robot index in [0, {}) (run.json has {} robots)", robots_, robots_);
  const std::string puck_range = fmt::format("-1 or a puck index in [0, {})", n);
  std::vector<char> seen;
  for (std::size_t r = 0; r < traj.rows.size(); ++r) {
    const std::int64_t t = centiseconds(traj, r, tt);
    if (time_cs_.empty() || t != time_cs_.back()) {
      if (!time_cs_.empty()) {
        if (t < time_cs_.back())
          throw InputError(Problem{row_of(traj, r), "time_s", traj.rows[r][tt], "times must not go back"});
        if (std::count(seen.begin(), seen.end(), 1) != robots_)
          throw InputError(Problem{traj.path, "time_s", fmt::format("{:.2f}", static_cast<double>(time_cs_.back()) / 100.0),
                                   fmt::format("every frame must have all {} robots (it has {})", robots_,
                                               std::count(seen.begin(), seen.end(), 1))});
      }
      time_cs_.push_back(t);
      pose_.resize(pose_.size() + 3 * static_cast<std::size_t>(robots_), 0.0f);
      held_.resize(held_.size() + robots_, -1);
      seen.assign(robots_, 0);
    }
    const int i = whole(traj, r, ti, 0, robots_ - 1, robot_range.c_str());
    if (seen[i])
      throw InputError(Problem{row_of(traj, r), "robot", traj.rows[r][ti], "each robot once per frame"});
    seen[i] = 1;
    const std::size_t at = (time_cs_.size() - 1) * robots_ + i;
    pose_[3 * at] = static_cast<float>(finite(traj, r, tx));
    pose_[3 * at + 1] = static_cast<float>(finite(traj, r, ty));
    pose_[3 * at + 2] = static_cast<float>(finite(traj, r, th));
    held_[at] = whole(traj, r, tp, -1, n - 1, puck_range.c_str());
  }
  if (time_cs_.empty()) throw InputError(Problem{traj.path, "", "", "has no rows: there is nothing to replay"});
  if (std::count(seen.begin(), seen.end(), 1) != robots_)
    throw InputError(Problem{traj.path, "time_s", fmt::format("{:.2f}", static_cast<double>(time_cs_.back()) / 100.0),
                             fmt::format("every frame must have all {} robots (it has {})", robots_,
                                         std::count(seen.begin(), seen.end(), 1))});
  period_s_ = time_cs_.size() > 1 ? static_cast<double>(time_cs_[1] - time_cs_[0]) / 100.0 : 1.0;

  const Csv events = read_csv((d / "puck_events.csv").string());
  const int et = events.column("time_s"), ep = events.column("puck"), ex = events.column("x_m"),
            ey = events.column("y_m"), eh = events.column("held_by");
  const std::string holder_range = fmt::format("-1 or a robot index in [0, {})", robots_);
  const std::string event_puck_range = fmt::format("a puck index in [0, {}) (run.json has {} pucks)", n, n);
  events_.reserve(events.rows.size());
  for (std::size_t r = 0; r < events.rows.size(); ++r) {
    Event e;
    e.time_cs = centiseconds(events, r, et);
    if (!events_.empty() && e.time_cs < events_.back().time_cs)
      throw InputError(Problem{row_of(events, r), "time_s", events.rows[r][et], "times must not go back"});
    e.puck = whole(events, r, ep, 0, n - 1, event_puck_range.c_str());
    e.x_m = finite(events, r, ex);
    e.y_m = finite(events, r, ey);
    e.holder = whole(events, r, eh, -1, robots_ - 1, holder_range.c_str());
    events_.push_back(e);
  }
  // The recorder writes every puck at the first observation: without that a replay has pucks nowhere.
  std::vector<char> known(n, 0);
  for (const Event& e : events_) {
    if (e.time_cs > time_cs_.front()) break;
    known[e.puck] = 1;
  }
  if (const auto k = std::count(known.begin(), known.end(), 1); k != n)
    throw InputError(Problem{events.path, "", "",
                             fmt::format("gives {} of the {} pucks at the first time ({:.2f} s): every puck is needed "
                                         "there",
                                         k, n, static_cast<double>(time_cs_.front()) / 100.0)});

  checkpoint_every_ = std::max<std::size_t>(static_cast<std::size_t>(n), 4096);
  std::vector<PuckState> state(n);
  checkpoints_.push_back(state);
  for (std::size_t k = 0; k < events_.size(); ++k) {
    const Event& e = events_[k];
    state[e.puck] = {e.x_m, e.y_m, e.holder};
    if ((k + 1) % checkpoint_every_ == 0) checkpoints_.push_back(state);
  }

  const Csv minutes = read_csv((d / "minutes.csv").string());
  const int mm = minutes.column("minute"), mc = minutes.column("clusters"), ml = minutes.column("largest_cluster");
  for (std::size_t r = 0; r < minutes.rows.size(); ++r)
    minutes_.push_back({whole(minutes, r, mm, 0, 100000000, "a minute from 0"),
                        whole(minutes, r, mc, 0, n, "a count of clusters"),
                        whole(minutes, r, ml, 0, n, "a cluster size")});
}

int Recording::frame_at(double time_s) const {
  const std::int64_t t = std::llround(time_s * 100.0);
  const auto it = std::upper_bound(time_cs_.begin(), time_cs_.end(), t);
  return it == time_cs_.begin() ? 0 : static_cast<int>(it - time_cs_.begin()) - 1;
}

void Recording::world_at(int frame, World& w) const {
  frame = std::clamp(frame, 0, frames() - 1);
  const int n = s_.pucks.count;
  if (static_cast<int>(w.robots.size()) != robots_ || static_cast<int>(w.puck_x.size()) != n) {
    w = World{};
    w.derived = derive(s_);
    w.robots.resize(robots_);
    w.puck_x.assign(n, 0.0);
    w.puck_y.assign(n, 0.0);
    w.puck_holder.assign(n, kFloor);
    w.puck_grid.reset(s_.arena.width_m, s_.arena.height_m, w.derived.puck_cell_m, n);
    w.puck_rows.reset(s_.arena.width_m, s_.arena.height_m, w.puck_x, w.puck_y, w.puck_holder);
    w.robot_grid.reset(s_.arena.width_m, s_.arena.height_m,
                       std::max(2.0 * s_.robots.radius_m, w.derived.ir_reach_m + s_.robots.radius_m), robots_);
  }
  const std::int64_t t = time_cs_[frame];
  w.step = std::llround(static_cast<double>(t) / 100.0 / s_.motion.dt_s);
  w.time_s = static_cast<double>(t) / 100.0;
  for (int i = 0; i < robots_; ++i) {
    const std::size_t at = static_cast<std::size_t>(frame) * robots_ + i;
    Robot& r = w.robots[i];
    r.x_m = pose_[3 * at];
    r.y_m = pose_[3 * at + 1];
    r.theta_rad = pose_[3 * at + 2];
    r.cos_theta = std::cos(r.theta_rad);
    r.sin_theta = std::sin(r.theta_rad);
    r.held_puck = held_[at];
  }
  // The events up to this frame's time, from the nearest checkpoint before them.
  const auto end = static_cast<std::size_t>(
      std::upper_bound(events_.begin(), events_.end(), t, [](std::int64_t v, const Event& e) { return v < e.time_cs; }) -
      events_.begin());
  const std::size_t c = std::min(end / checkpoint_every_, checkpoints_.size() - 1);
  const std::vector<PuckState>& base = checkpoints_[c];
  for (int p = 0; p < n; ++p) {
    w.puck_x[p] = base[p].x;
    w.puck_y[p] = base[p].y;
    w.puck_holder[p] = base[p].holder;
  }
  for (std::size_t k = c * checkpoint_every_; k < end; ++k) {
    const Event& e = events_[k];
    w.puck_x[e.puck] = e.x_m;
    w.puck_y[e.puck] = e.y_m;
    w.puck_holder[e.puck] = e.holder;
  }
  const double rp = s_.pucks.radius_m;
  for (int p = 0; p < n; ++p) {
    const int h = w.puck_holder[p];
    if (h < 0) continue;
    double gx = 0.0, gy = 0.0;
    gripper_point(w.derived, w.robots[h], gx, gy);
    w.puck_x[p] = std::clamp(gx, rp, s_.arena.width_m - rp);
    w.puck_y[p] = std::clamp(gy, rp, s_.arena.height_m - rp);
  }
  w.puck_grid.clear();
  for (int p = 0; p < n; ++p)
    if (w.puck_holder[p] == kFloor) w.puck_grid.insert(p, w.puck_x[p], w.puck_y[p]);
  w.puck_rows.refile(w.puck_x, w.puck_y, w.puck_holder);  // the replay's sectors count through them
  w.robot_grid.clear();
  for (int i = 0; i < robots_; ++i) w.robot_grid.insert(i, w.robots[i].x_m, w.robots[i].y_m);
}

}  // namespace stigmergy::view
