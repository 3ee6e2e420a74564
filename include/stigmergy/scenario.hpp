// The scenario: every parameter of an experiment, immutable once validated.
// Defaults are the paper's values (Tsankova et al. 2005, section 2) and SPEC.md's reconstruction of what the
// paper leaves open; docs/model.md gives the reason for each choice.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "stigmergy/network.hpp"

namespace stigmergy {

inline constexpr int kSectors = 5;  // S1..S5 (paper Fig. 1b)

struct ArenaParams {
  double width_m = 0.9;   // paper section 2
  double height_m = 0.9;
};

enum class PuckLayout { kGrid, kRandom };

struct PuckParams {
  int count = 49;                 // paper section 2
  double radius_m = 0.015;        // paper section 2
  PuckLayout layout = PuckLayout::kGrid;  // 7 x 7 with equal margins (SPEC 1)
};

struct Pose {
  double x_m = 0.0;
  double y_m = 0.0;
  double theta_rad = 0.0;
};

struct RobotParams {
  int count = 2;
  double radius_m = 0.036;             // paper section 2
  double wheel_base_m = 0.053;         // e-puck class (SPEC 1)
  double max_wheel_speed_mps = 0.13;   // e-puck class (SPEC 1)
  double speed_mps = 0.05;             // nominal forward speed v_r (SPEC 1)
  std::vector<Pose> initial_poses;     // empty: seeded uniform poses that overlap nothing
};

struct SensorParams {
  // Sector centres relative to the heading, counter-clockwise positive: S1 far left ... S5 far right.
  std::array<double, kSectors> sector_centres_deg{90.0, 45.0, 0.0, -45.0, -90.0};
  double sector_width_deg = 45.0;
  double ir_range_m = 0.072;  // beyond the rim: one robot diameter (paper section 2)
};

// How a floor puck comes into the U-shaped gripper (paper section 2; docs/model.md, "The capture model").
//   kMouth:  as a U driven forward takes a puck: the puck's centre passes through the U's mouth (the segment
//            of half-width mouth_half_width_m through the scoop centre g, across the heading) on its way in,
//            and the arms guide it into the semicircle; or it already fits neatly (|p - g| <= the tolerance).
//   kWindow: the point window of paper-v1 (issues 1-21): |p - g| <= the tolerance at the end of a step.
enum class Capture { kMouth, kWindow };

struct GripperParams {
  Capture capture = Capture::kMouth;
  // A puck "fits neatly": |p - g| <= this. SPEC 2 had 0.5 r_puck = 7.5 mm; one puck radius in paper-v1 and
  // since (docs/model.md): the semicircle's inner radius less the puck's.
  double scoop_tolerance_m = 0.015;
  // The U's inner half-width: its semicircle's inner radius, two puck radii (60 mm wide, inside the 72 mm
  // robot). kMouth only.
  double mouth_half_width_m = 0.03;
  double microswitch_tolerance_m = 0.0075;  // touching the held puck: |p - g| <= 2 r + this
};

struct TrackingGains {
  double k_x = 10.0;       // 1/s
  double k_y = 400.0;      // 1/m^2, = k_theta^2 / 4 (critical damping)
  double k_theta = 40.0;   // 1/m
};

struct MotionParams {
  double dt_s = 0.01;                 // physics step (SPEC 1)
  double decision_period_s = 0.1;     // control decisions (SPEC 3)
  TrackingGains gains;                // Kanayama et al. 1990 (SPEC 5)
  double reanchor_distance_m = 0.1;   // re-anchor the reference when |e_x| exceeds this
};

struct BehaviourParams {
  double turn_rate_radps = 2.0;       // on-the-spot turns (Rule 5, goal behind)
  double extra_turn_max_deg = 90.0;   // Rule 5: on by U(0, this) once the front is clear
  double backup_s = 1.0;              // Rule 2: back up for one second (paper)
  double heading_tolerance_deg = 5.0; // Rules 3/4: keep the goal heading while the error exceeds this
  double turn_back_deg = 179.0;       // immune TurnBack offset (180 is the tracker's unstable point)
  double reached_heading_rad = 0.1;   // immune: a turn's heading counts as reached below this error
  bool corner_escape = true;          // Rule 5: after a full turn without a clear front, S3 alone suffices
  bool random_turn_after_backup = true;  // Rules 1-5 and immune: turn by a random angle after Rule 2's back-up
};

struct MeasureParams {
  double cluster_distance_m = 0.06;  // centres <= this: gap <= one puck diameter (Beckers et al. 1994)
  double record_period_s = 60.0;     // every simulated minute (paper section 2)
  int max_minutes = 1440;            // cap: a simulated day; a run reaching it is censored
};

struct Scenario {
  std::string name = "paper";
  std::string source = "<defaults>";  // the file it came from, for messages
  ArenaParams arena;
  PuckParams pucks;
  RobotParams robots;
  SensorParams sensors;
  GripperParams gripper;
  MotionParams motion;
  BehaviourParams behaviour;
  MeasureParams measure;
  std::string controller = "random";
  std::uint64_t seed = 1;
  Network network = default_network();  // the immune navigator's antibodies (issue: controllers)
};

// The paper's scenario with every default (habit 1: a definition filled with defaults).
Scenario paper_scenario();

// Checks every parameter and throws InputError listing *all* problems, each with key, value and range.
void validate(const Scenario& scenario);

// Reads a TOML scenario file over the defaults; unknown keys, wrong types and invalid values are errors.
Scenario load_scenario(const std::string& path);
// The same from text; `path` names it in messages and anchors a relative network file.
Scenario parse_scenario(const std::string& text, const std::string& path);

// One key set to one value, as a line of a scenario file sets it: `robots.speed_mps` = 0.08. Sweeps
// (experiment files' factors), `stigmergy run --set` and the Python bindings' Scenario.override all go
// through override_scenario, so a key and its messages are the same everywhere. Besides every scalar key
// of a scenario file in its dotted form, the keys are `network` (a network file, relative to the
// override's source) and `network.<constant>` for the immune network's constants: alpha, beta,
// euler_step, sub_iterations, level_min, level_max, squash_offset, selection_threshold, and
// natural_death_scale, which multiplies every antibody's natural death k_i (eq. 2).
using KeyValue = std::variant<bool, std::int64_t, double, std::string>;
struct KeyOverride {
  std::string key;
  KeyValue value;
  int line = 0;  // the line of `source` that sets it, for messages; 0 for none
};

// `base` with each override applied in order, then validated. Unknown keys, wrong types and invalid
// values are InputError naming `source`, the key, the value and the line.
Scenario override_scenario(const Scenario& base, const std::vector<KeyOverride>& overrides,
                           const std::string& source);

// A value written as on the right of a TOML `key = value` line (0.08, 4, true, "immune"); a bare word
// that is not TOML (immune, random) is taken as a string, as a command line would mean it.
KeyValue parse_key_value(const std::string& text);

// The network constants that `network.<constant>` may set.
const std::vector<std::string>& network_constant_keys();

// A value as a scenario file would write it: 0.08, 4, true, "immune".
std::string to_string(const KeyValue& value);

// The number of physics steps in an interval that must be a whole number of steps.
int steps_in(double interval_s, double dt_s);

const char* to_string(PuckLayout layout);
const char* to_string(Capture capture);
// "mouth" or "window"; false, and `capture` unchanged, for anything else.
bool parse_capture(const std::string& text, Capture& capture);

}  // namespace stigmergy
