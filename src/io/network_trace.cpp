// The --trace CSV of the immune network's updates (issue: introspection).
#include "stigmergy/network_trace.hpp"

#include <iterator>

#include <fmt/format.h>

namespace stigmergy {

bool observe_network(Controller& controller, NetworkObserver observer) {
  auto* observable = dynamic_cast<ObservableNetwork*>(&controller);
  if (!observable) return false;
  observable->observe(std::move(observer));
  return true;
}

std::string network_trace_header(int antibodies) {
  std::string h = "time_s,robot,x_m,y_m,theta_rad,holding,obstacle,goal,winner";
  for (int i = 1; i <= antibodies; ++i) fmt::format_to(std::back_inserter(h), ",a{}", i);
  h += '\n';
  return h;
}

void append_network_trace_row(std::string& out, int robot, const NetworkUpdate& u) {
  auto it = std::back_inserter(out);
  // Time in its shortest exact form; the rest with 17 significant digits: every value reads back to the
  // same bits.
  fmt::format_to(it, "{},{},{:.17g},{:.17g},{:.17g},{:d},", u.time_s, robot, u.pose.x_m, u.pose.y_m,
                 u.pose.theta_rad, u.holding ? 1 : 0);
  for (bool bit : u.obstacle) out += bit ? '1' : '0';
  fmt::format_to(it, ",{},{}", u.goal, u.winner);
  for (double a : u.concentration) fmt::format_to(it, ",{:.17g}", a);
  out += '\n';
}

}  // namespace stigmergy
