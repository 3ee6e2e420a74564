// The controller interface: a controller sees only its own robot's readings, never the world (ARGoS style).
// It is called at every decision (every decision_period_s) and leaves a Command that the low-level
// tracking controller (Kanayama et al. 1990) follows until the next decision.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "stigmergy/rng.hpp"
#include "stigmergy/scenario.hpp"

namespace stigmergy {

class ArchiveReader;
class ArchiveWriter;

// What the robot's own sensors report at a decision (paper section 2).
struct Readings {
  double time_s = 0.0;
  Pose pose;  // the robot's own odometry: anchors the tracking reference
  std::array<bool, kSectors> obstacle{};          // O_i: IR detector i sees a wall or robot
  std::array<double, kSectors> concentration{};   // D_i = N_i / n (eq. 1)
  bool holding = false;       // microswitch state: one puck in the gripper
  bool backup_ended = false;  // first decision after Rule 2's back-up
};

enum class Motion {
  kTrack,    // follow a straight reference line at v_r (Kanayama tracking)
  kTurn,     // turn on the spot at turn_rate_radps, for turn_left_rad (infinite: until changed)
  kReverse,  // straight back at -v_r, open loop (Rule 2's back-up)
  kStop,
};

// The reference the low-level controller follows; the motion stage updates turn_left_rad.
struct Command {
  Motion motion = Motion::kStop;
  // kTrack: a cart leaving (x0, y0) at time t0 along heading (SPEC 5).
  double x0_m = 0.0, y0_m = 0.0, t0_s = 0.0;
  double heading_rad = 0.0, cos_heading = 1.0, sin_heading = 0.0;
  // kTurn
  double turn_rate_radps = 0.0;
  double turn_left_rad = 0.0;
  // Rule 5 outranks Rule 2: the gripper's microswitch may drop only when the controller allows it.
  bool drop_allowed = true;
};

// Builders of the three references a behaviour uses.
Command track_from(const Pose& pose, double heading_rad, double time_s);
Command turn_on_spot(double rate_radps, double angle_rad);  // angle_rad <= 0 or inf: until changed

// What a controller is doing, for viewers, bindings and traces; the simulation never reads it. The spans
// point into the controller and stay valid until its next decision.
struct ControllerState {
  // The behaviour in charge, in the paper's words: "rule5-until-clear" and "rule5-extra-turn" (Rule 5's
  // two phases), "turn-after-backup", "goal-following" (Rules 3/4), "goal-search" (all pucks behind),
  // "forward" (the random walk), "immune-network" (Rule 3a); "idle" before the first decision.
  std::string_view behaviour = "idle";
  int goal_sector = 0;  // the last goal sector 1..5 (S1..S5), 0 for none or unused
  // The immune network (Rule 3a), empty for other controllers: the raw levels A_i and concentrations
  // a_i = sigma(A_i) after the last update (eq. 2), the acting antibody 1..N (0 before any), and the
  // epitopes of the two antigens as 5 bits, S1 the highest (paper section 3).
  std::span<const double> antibody_level;
  std::span<const double> antibody_concentration;
  int winner = 0;
  unsigned obstacle_epitope = 0;
  unsigned goal_epitope = 0;
};

class Controller {
 public:
  virtual ~Controller() = default;
  // Which senses the controller uses: the world computes only those (the random walk has no detectors
  // for puck concentration).
  virtual bool uses_concentration() const { return true; }
  // One decision: read, update internal state, and set or keep `command`.
  virtual void decide(const Readings& readings, Rng& rng, Command& command) = 0;
  // What it is doing now (introspection only).
  virtual ControllerState state() const { return {}; }

  // A copy that continues exactly as this one would (World copies, Python's Simulation.copy()). The
  // default throws std::logic_error: a controller that cannot be copied.
  virtual std::unique_ptr<Controller> clone() const;
  // Its mutable state, what decisions change, for a saved world (stigmergy/archive.hpp, Python's pickle);
  // restore() reads it back into a controller made from the same scenario. The defaults throw InputError: a
  // controller whose state cannot be saved.
  virtual void save(ArchiveWriter& out) const;
  virtual void restore(ArchiveReader& in);
};

// A robot's controller, owned like a unique_ptr, that copies by clone(): a World is then a value that
// copies whole (Python's Simulation.copy()).
class ControllerPtr : public std::unique_ptr<Controller> {
 public:
  using std::unique_ptr<Controller>::unique_ptr;
  using std::unique_ptr<Controller>::operator=;
  ControllerPtr() = default;
  ControllerPtr(std::unique_ptr<Controller> p) : std::unique_ptr<Controller>(std::move(p)) {}
  ControllerPtr(const ControllerPtr& other) : std::unique_ptr<Controller>(other ? other->clone() : nullptr) {}
  ControllerPtr& operator=(const ControllerPtr& other) {
    if (this != &other) reset(other ? other->clone().release() : nullptr);
    return *this;
  }
  ControllerPtr(ControllerPtr&&) noexcept = default;
  ControllerPtr& operator=(ControllerPtr&&) noexcept = default;
  ~ControllerPtr() = default;
};

using ControllerFactory = std::function<std::unique_ptr<Controller>(const Scenario&)>;

// Registry of controllers by the name used in scenario files and on the command line (habit 5).
void register_controller(const std::string& name, ControllerFactory factory);
std::unique_ptr<Controller> make_controller(const Scenario& scenario);  // by scenario.controller
std::vector<std::string> controller_names();
bool is_controller(const std::string& name);

}  // namespace stigmergy
