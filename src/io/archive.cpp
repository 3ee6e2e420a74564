// Saved scenarios and worlds: every field written once, in one list per type that serves both directions
// (a field added to a type must be added to its list here; the size checks below stop the build until it is).
#include "stigmergy/archive.hpp"

#include <cmath>

#include <fmt/format.h>

#include "stigmergy/error.hpp"
#include "stigmergy/invariants.hpp"

namespace stigmergy {

namespace {

constexpr std::uint32_t kScenarioMagic = 0x53544753;  // "STGS"
constexpr std::uint32_t kWorldMagic = 0x53544757;     // "STGW"
constexpr std::uint32_t kFormatVersion = 2;  // 2: the capture model (issue 22)

// Tripwires: the lists below name every field of these types. A new field changes the size; add it to the
// list, then update the size here (x86-64, libstdc++).
static_assert(sizeof(void*) != 8 || sizeof(Scenario) == 576, "Scenario changed: update its list in archive.cpp");
static_assert(sizeof(void*) != 8 || sizeof(Network) == 152, "Network changed: update its list in archive.cpp");
static_assert(sizeof(void*) != 8 || sizeof(Antibody) == 88, "Antibody changed: update its list in archive.cpp");
static_assert(sizeof(void*) != 8 || sizeof(Robot) == 248, "Robot changed: update its list in archive.cpp");
static_assert(sizeof(void*) != 8 || sizeof(RobotControl) == 2600, "RobotControl changed: update archive.cpp");
static_assert(sizeof(void*) != 8 || sizeof(Command) == 80, "Command changed: update its list in archive.cpp");
static_assert(sizeof(void*) != 8 || sizeof(Readings) == 88, "Readings changed: update its list in archive.cpp");
static_assert(sizeof(void*) != 8 || sizeof(CellGrid) == 104, "CellGrid changed: update its list in archive.cpp");
// World: puck_rows (an index of the floor pucks) and scratch are rebuilt on restore, not saved.
static_assert(sizeof(void*) != 8 || sizeof(World) == 1344, "World changed: update its list in archive.cpp");

// The two directions behind one interface: `io(x)` writes x, or reads into it.
struct Saver {
  ArchiveWriter& out;
  template <typename T>
    requires std::is_arithmetic_v<T>
  void io(const T& v) {
    out.put(v);
  }
  void io(const std::string& v) { out.put(std::string_view(v)); }
  template <typename E>
    requires std::is_enum_v<E>
  void io_enum(const E& e, int /*count*/, std::string_view /*field*/) {
    out.put(static_cast<std::int32_t>(e));
  }
  template <typename T, typename F>
  void io_vector(const std::vector<T>& v, F&& each) {
    out.put(static_cast<std::uint64_t>(v.size()));
    for (const T& x : v) each(const_cast<T&>(x));
  }
};

struct Loader {
  ArchiveReader& in;
  template <typename T>
    requires std::is_arithmetic_v<T>
  void io(T& v) {
    in.get(v);
  }
  void io(std::string& v) { v = in.get_string(); }
  template <typename E>
    requires std::is_enum_v<E>
  void io_enum(E& e, int count, std::string_view field) {
    in.get_enum(e, count, field);
  }
  template <typename T, typename F>
  void io_vector(std::vector<T>& v, F&& each) {
    const auto n = in.get<std::uint64_t>();
    in.require(n <= (1u << 24), "a list's length");  // far beyond any scenario; a corrupt length is refused
    v.assign(n, T{});
    for (T& x : v) each(x);
  }
};

template <typename Io>
void scenario_fields(Io& a, Scenario& s) {
  a.io(s.name);
  a.io(s.source);
  a.io(s.arena.width_m);
  a.io(s.arena.height_m);
  a.io(s.pucks.count);
  a.io(s.pucks.radius_m);
  a.io_enum(s.pucks.layout, 2, "pucks.layout");
  a.io(s.robots.count);
  a.io(s.robots.radius_m);
  a.io(s.robots.wheel_base_m);
  a.io(s.robots.max_wheel_speed_mps);
  a.io(s.robots.speed_mps);
  a.io_vector(s.robots.initial_poses, [&](Pose& p) {
    a.io(p.x_m);
    a.io(p.y_m);
    a.io(p.theta_rad);
  });
  for (double& d : s.sensors.sector_centres_deg) a.io(d);
  a.io(s.sensors.sector_width_deg);
  a.io(s.sensors.ir_range_m);
  a.io_enum(s.gripper.capture, 2, "gripper.capture");
  a.io(s.gripper.scoop_tolerance_m);
  a.io(s.gripper.mouth_half_width_m);
  a.io(s.gripper.microswitch_tolerance_m);
  a.io(s.motion.dt_s);
  a.io(s.motion.decision_period_s);
  a.io(s.motion.gains.k_x);
  a.io(s.motion.gains.k_y);
  a.io(s.motion.gains.k_theta);
  a.io(s.motion.reanchor_distance_m);
  BehaviourParams& b = s.behaviour;
  a.io(b.turn_rate_radps);
  a.io(b.extra_turn_max_deg);
  a.io(b.backup_s);
  a.io(b.heading_tolerance_deg);
  a.io(b.turn_back_deg);
  a.io(b.reached_heading_rad);
  a.io(b.corner_escape);
  a.io(b.random_turn_after_backup);
  a.io(s.measure.cluster_distance_m);
  a.io(s.measure.record_period_s);
  a.io(s.measure.max_minutes);
  a.io(s.controller);
  a.io(s.seed);
  Network& n = s.network;
  a.io(n.name);
  a.io(n.source);
  a.io(n.alpha);
  a.io(n.beta);
  a.io(n.euler_step);
  a.io(n.sub_iterations);
  a.io(n.level_min);
  a.io(n.level_max);
  a.io(n.squash_offset);
  a.io(n.selection_threshold);
  a.io_vector(n.antibodies, [&](Antibody& ab) {
    a.io_enum(ab.paratope_type, 3, "antibody.paratope_type");
    a.io(ab.paratope);
    a.io_enum(ab.action, 6, "antibody.action");
    a.io_enum(ab.idiotope_type, 3, "antibody.idiotope_type");
    a.io(ab.idiotope);
    a.io(ab.natural_death);
  });
}

template <typename Io>
void grid_fields(Io& a, CellGrid& g) {
  a.io(g.cell_m);
  a.io(g.inv_cell);
  a.io(g.cols);
  a.io(g.rows);
  a.io_vector(g.head, [&](int& x) { a.io(x); });
  a.io_vector(g.next, [&](int& x) { a.io(x); });
  a.io_vector(g.cell_of, [&](int& x) { a.io(x); });
  a.io(g.insertions);
}

// Everything of a robot but its controller and generator, which save themselves: its physical state and the
// readings of its last decision.
template <typename Io>
void robot_fields(Io& a, Robot& r, Readings& in) {
  a.io(r.x_m);
  a.io(r.y_m);
  a.io(r.theta_rad);
  a.io(r.cos_theta);
  a.io(r.sin_theta);
  a.io(r.v_mps);
  a.io(r.omega_radps);
  a.io(r.held_puck);
  a.io(r.backup_steps_left);
  a.io(r.backup_ended);
  a.io(r.gripper_clearance.x_m);
  a.io(r.gripper_clearance.y_m);
  a.io(r.gripper_clearance.scoop_slack2);
  a.io(r.gripper_clearance.microswitch_slack2);
  a.io(r.gripper_clearance.puck_insertions);
  a.io(r.contact_clearance.x_m);
  a.io(r.contact_clearance.y_m);
  a.io(r.contact_clearance.slack_m);
  a.io(r.scoop_frame.x_m);
  a.io(r.scoop_frame.y_m);
  a.io(r.scoop_frame.cos_theta);
  a.io(r.scoop_frame.sin_theta);
  Command& c = r.command;
  a.io_enum(c.motion, 4, "command.motion");
  a.io(c.x0_m);
  a.io(c.y0_m);
  a.io(c.t0_s);
  a.io(c.heading_rad);
  a.io(c.cos_heading);
  a.io(c.sin_heading);
  a.io(c.turn_rate_radps);
  a.io(c.turn_left_rad);
  a.io(c.drop_allowed);
  a.io(in.time_s);
  a.io(in.pose.x_m);
  a.io(in.pose.y_m);
  a.io(in.pose.theta_rad);
  for (bool& o : in.obstacle) a.io(o);
  for (double& d : in.concentration) a.io(d);
  a.io(in.holding);
  a.io(in.backup_ended);
}

// Counters far below overflow, so that stepping on from a restored world cannot overflow them.
constexpr std::int64_t kCountLimit = std::int64_t{1} << 62;

// What step() can rely on in a robot it did not make itself: no NaN anywhere, finite poses, velocities and
// command anchors (a turn's angle and a clearance may be infinite), a back-up no longer than Rule 2's.
bool robot_plausible(const Robot& r, const Readings& in, const Derived& d) {
  const double finite[] = {r.x_m, r.y_m, r.theta_rad, r.cos_theta, r.sin_theta, r.v_mps, r.omega_radps,
                           r.gripper_clearance.x_m, r.gripper_clearance.y_m, r.contact_clearance.x_m,
                           r.contact_clearance.y_m, r.scoop_frame.x_m, r.scoop_frame.y_m, r.scoop_frame.cos_theta,
                           r.scoop_frame.sin_theta, r.command.x0_m, r.command.y0_m, r.command.t0_s,
                           r.command.heading_rad, r.command.cos_heading, r.command.sin_heading,
                           r.command.turn_rate_radps, in.time_s, in.pose.x_m, in.pose.y_m, in.pose.theta_rad};
  for (double v : finite)
    if (!std::isfinite(v)) return false;
  for (double v : in.concentration)
    if (!std::isfinite(v)) return false;
  const double not_nan[] = {r.gripper_clearance.scoop_slack2, r.gripper_clearance.microswitch_slack2,
                            r.contact_clearance.slack_m, r.command.turn_left_rad};
  for (double v : not_nan)
    if (std::isnan(v)) return false;
  return r.backup_steps_left >= 0 && r.backup_steps_left <= d.backup_steps;
}

void header(ArchiveWriter& out, std::uint32_t magic) {
  out.put(magic);
  out.put(kFormatVersion);
  out.put(std::uint32_t{0x01020304});  // the byte order of the machine that wrote it
}

void check_header(ArchiveReader& in, std::uint32_t magic) {
  in.require(in.get<std::uint32_t>() == magic, "its kind");
  in.require(in.get<std::uint32_t>() == kFormatVersion, "its format version");
  in.require(in.get<std::uint32_t>() == 0x01020304, "its byte order");
}

// A grid's lists must be well formed before anything follows them: its geometry that of reset() over the
// arena, every index in range, every item in at most one list once (no cycle), and cell_of naming the list
// that holds it.
bool grid_consistent(const Scenario& s, const CellGrid& g, std::size_t items) {
  if (!std::isfinite(g.cell_m) || !(g.cell_m > 0.0) || s.arena.width_m / g.cell_m > 1e7 ||
      s.arena.height_m / g.cell_m > 1e7)
    return false;
  CellGrid fresh;
  fresh.reset(s.arena.width_m, s.arena.height_m, g.cell_m, 0);
  if (g.inv_cell != fresh.inv_cell || g.cols != fresh.cols || g.rows != fresh.rows) return false;
  if (g.head.size() != static_cast<std::size_t>(g.cols) * static_cast<std::size_t>(g.rows)) return false;
  if (g.next.size() != items || g.cell_of.size() != items) return false;
  std::vector<char> seen(items, 0);
  const int n = static_cast<int>(items);
  for (int cell = 0; cell < static_cast<int>(g.head.size()); ++cell) {
    for (int i = g.head[cell]; i != -1; i = g.next[i]) {
      if (i < 0 || i >= n || seen[i] || g.cell_of[i] != cell) return false;
      seen[i] = 1;
    }
  }
  for (int i = 0; i < n; ++i)
    if ((g.cell_of[i] != -1) != (seen[i] != 0)) return false;
  return true;
}

}  // namespace

std::string ArchiveReader::get_string() {
  const auto n = get<std::uint64_t>();
  require(n <= bytes_.size(), "a string's length");
  const char* p = take(static_cast<std::size_t>(n));
  return std::string(p, static_cast<std::size_t>(n));
}

int ArchiveReader::get_int(int lo, int hi, std::string_view field) {
  const auto v = get<std::int32_t>();
  require(v >= lo && v <= hi, field);
  return v;
}

void ArchiveReader::require(bool ok, std::string_view field) const {
  if (!ok)
    throw InputError(Problem{what_, std::string(field), "",
                             "not what stigmergy saved: the bytes are corrupt, or from another version or machine"});
}

const char* ArchiveReader::take(std::size_t n) {
  require(n <= bytes_.size(), "its length (the bytes end too soon)");
  const char* p = bytes_.data();
  bytes_.remove_prefix(n);
  return p;
}

std::string save_scenario(const Scenario& s) {
  ArchiveWriter out;
  header(out, kScenarioMagic);
  Saver saver{out};
  scenario_fields(saver, const_cast<Scenario&>(s));
  return out.bytes();
}

Scenario restore_scenario(std::string_view bytes) {
  ArchiveReader in(bytes, "saved scenario");
  check_header(in, kScenarioMagic);
  Scenario s;
  Loader loader{in};
  scenario_fields(loader, s);
  in.require(in.at_end(), "its length (bytes after the end)");
  validate(s);
  return s;
}

std::string save_world(const World& w) {
  ArchiveWriter out;
  header(out, kWorldMagic);
  Saver a{out};
  a.io(w.step);
  a.io(w.time_s);
  out.put(static_cast<std::uint64_t>(w.robots.size()));
  for (std::size_t i = 0; i < w.robots.size(); ++i) {
    const RobotControl& c = w.controls[i];
    robot_fields(a, const_cast<Robot&>(w.robots[i]), const_cast<Readings&>(c.readings));
    out.put(std::string_view(c.rng.state()));
    c.controller->save(out);
  }
  Saver b{out};
  b.io_vector(w.puck_x, [&](double& x) { b.io(x); });
  b.io_vector(w.puck_y, [&](double& y) { b.io(y); });
  b.io_vector(w.puck_holder, [&](int& h) { b.io(h); });
  grid_fields(b, const_cast<CellGrid&>(w.puck_grid));
  grid_fields(b, const_cast<CellGrid&>(w.robot_grid));
  b.io(w.counters.pickups);
  b.io(w.counters.drops);
  b.io(w.counters.wall_contacts);
  b.io(w.counters.robot_contacts);
  return out.bytes();
}

World restore_world(const Scenario& s, std::string_view bytes, const RobotControllerFactory& make) {
  ArchiveReader in(bytes, "saved world");
  check_header(in, kWorldMagic);
  World w;
  w.derived = derive(s);
  Loader a{in};
  a.io(w.step);
  in.require(w.step >= 0 && w.step < kCountLimit, "step");
  a.io(w.time_s);
  in.require(w.time_s == static_cast<double>(w.step) * s.motion.dt_s, "time_s (another scenario's dt_s)");
  const auto m = in.get<std::uint64_t>();
  in.require(m == static_cast<std::uint64_t>(s.robots.count), "robots (another scenario's robot count)");
  w.robots.resize(static_cast<std::size_t>(m));
  w.controls.resize(static_cast<std::size_t>(m));
  for (int i = 0; i < static_cast<int>(m); ++i) {
    RobotControl& c = w.controls[i];
    robot_fields(a, w.robots[i], c.readings);
    in.require(c.rng.set_state(in.get_string()), "a robot's generator");
    c.controller = make ? make(i) : make_controller(s);
    c.controller->restore(in);
  }
  a.io_vector(w.puck_x, [&](double& x) { a.io(x); });
  a.io_vector(w.puck_y, [&](double& y) { a.io(y); });
  a.io_vector(w.puck_holder, [&](int& h) { a.io(h); });
  const auto n = static_cast<std::size_t>(s.pucks.count);
  in.require(w.puck_x.size() == n && w.puck_y.size() == n && w.puck_holder.size() == n,
             "pucks (another scenario's puck count)");
  grid_fields(a, w.puck_grid);
  grid_fields(a, w.robot_grid);
  in.require(grid_consistent(s, w.puck_grid, n), "the puck grid");
  in.require(grid_consistent(s, w.robot_grid, static_cast<std::size_t>(m)), "the robot grid");
  for (std::size_t i = 0; i < w.robots.size(); ++i) {
    const Robot& r = w.robots[i];
    in.require(r.held_puck >= -1 && r.held_puck < static_cast<int>(n), "a robot's held puck");
    in.require(robot_plausible(r, w.controls[i].readings, w.derived), "a robot's state");
  }
  for (int h : w.puck_holder) in.require(h >= kFloor && h < static_cast<int>(m), "a puck's holder");
  for (std::size_t p = 0; p < n; ++p)  // inside the arena, as the gripper keeps them
    in.require(w.puck_x[p] >= 0.0 && w.puck_x[p] <= s.arena.width_m && w.puck_y[p] >= 0.0 &&
                   w.puck_y[p] <= s.arena.height_m,
               "a puck's position");
  a.io(w.counters.pickups);
  a.io(w.counters.drops);
  a.io(w.counters.wall_contacts);
  a.io(w.counters.robot_contacts);
  for (std::int64_t c : {w.counters.pickups, w.counters.drops, w.counters.wall_contacts, w.counters.robot_contacts})
    in.require(c >= 0 && c < kCountLimit, "a counter");
  in.require(in.at_end(), "its length (bytes after the end)");
  // The detectors' rows are an index of the floor pucks, not state: filed afresh (their counts do not
  // depend on the order of filing); the step's scratch sized as make_world sizes it.
  w.puck_rows.reset(s.arena.width_m, s.arena.height_m, w.puck_x, w.puck_y, w.puck_holder);
  size_step_scratch(w);
  if (const std::string broken = check_invariants(s, w); !broken.empty())
    throw InputError(Problem{"saved world", "", "", fmt::format("breaks an invariant: {}", broken)});
  return w;
}

}  // namespace stigmergy
