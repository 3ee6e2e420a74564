// Introspection of the immune navigator (paper section 3): one record per network update, which
// `stigmergy run --trace FILE.csv` writes. A controller does no I/O inside step(): it hands each update to an
// observer, and the caller writes the file after the run.
#pragma once

#include <array>
#include <functional>
#include <span>
#include <string>

#include "stigmergy/controller.hpp"

namespace stigmergy {

struct NetworkUpdate {
  double time_s = 0.0;
  Pose pose;
  bool holding = false;
  std::array<bool, kSectors> obstacle{};  // the obstacle-oriented antigen, O_1..O_5
  int goal = 0;    // goal sector 1..5 of the goal-oriented antigen, 0 for none
  int winner = 0;  // the acting antibody, 1..N (0 until one has ever been selected)
  std::span<const double> concentration;  // a_1..a_N after the update
};

// Called at each network update, inside step(): it must not throw; it should only record.
using NetworkObserver = std::function<void(const NetworkUpdate&)>;

// Implemented by controllers that run an immune network.
class ObservableNetwork {
 public:
  virtual ~ObservableNetwork() = default;
  virtual void observe(NetworkObserver observer) = 0;
};

// Attaches `observer` to the controller's network; false when the controller has none.
bool observe_network(Controller& controller, NetworkObserver observer);

// The --trace CSV: time_s,robot,x_m,y_m,theta_rad,holding,obstacle,goal,winner,a1,...,aN (robot 0-based,
// obstacle as the string of bits S1..S5, numbers with 17 significant digits).
std::string network_trace_header(int antibodies);
void append_network_trace_row(std::string& out, int robot, const NetworkUpdate& update);

}  // namespace stigmergy
