// The record a replay is drawn from: robot poses at a fine period and the pucks' changes of state.
#include <iterator>

#include <fmt/format.h>

#include "stigmergy/render.hpp"

namespace stigmergy {

void append_robots_csv(std::string& out, const World& w, int minute) {
  for (std::size_t i = 0; i < w.robots.size(); ++i) {
    const Robot& r = w.robots[i];
    fmt::format_to(std::back_inserter(out), "{},{},{},{},{},{}\n", minute, i, r.x_m, r.y_m, r.theta_rad, r.held_puck);
  }
}

void ReplayRecorder::observe(const World& w, double time_s) {
  // Time to the centisecond (the physics step) and positions to the micrometre: exact enough to replay, and
  // a day-long run stays a few megabytes.
  for (std::size_t i = 0; i < w.robots.size(); ++i) {
    const Robot& r = w.robots[i];
    fmt::format_to(std::back_inserter(trajectory_), "{:.2f},{},{:.6f},{:.6f},{:.5f},{}\n", time_s, i, r.x_m, r.y_m,
                   r.theta_rad, r.held_puck);
  }
  const std::size_t n = w.puck_x.size();
  const bool first = last_holder_.size() != n;
  if (first) {
    last_x_.assign(n, 0.0);
    last_y_.assign(n, 0.0);
    last_holder_.assign(n, kFloor - 1);  // matches no holder: every puck is written once
  }
  for (std::size_t p = 0; p < n; ++p) {
    const int holder = w.puck_holder[p];
    // A carried puck moves with its robot, which the trajectory already records: only its pick-up is news.
    const bool changed =
        holder != last_holder_[p] || (holder == kFloor && (w.puck_x[p] != last_x_[p] || w.puck_y[p] != last_y_[p]));
    if (!changed) continue;
    fmt::format_to(std::back_inserter(puck_events_), "{:.2f},{},{},{},{}\n", time_s, p, w.puck_x[p], w.puck_y[p],
                   holder);
    last_holder_[p] = holder;
    last_x_[p] = w.puck_x[p];
    last_y_[p] = w.puck_y[p];
  }
}

}  // namespace stigmergy
