// Scenario files (TOML, read with toml++): every key optional over the paper's defaults.
#include <filesystem>
#include <numbers>

#include <fmt/format.h>

#include "io/scenario_reader.hpp"
#include "io/toml_reader.hpp"
#include "stigmergy/scenario.hpp"

namespace stigmergy {

namespace {

void read_poses(const toml::array& poses, ProblemList& problems, std::vector<Pose>& out) {
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const toml::table* t = poses[i].as_table();
    const std::string key = fmt::format("robots.pose[{}]", i);
    if (!t) {
      problems.add(key, show(poses[i]), "must be a table with x_m, y_m, theta_deg");
      continue;
    }
    TomlReader r(*t, key, problems);
    Pose p;
    double theta_deg = 0.0;
    p.x_m = p.y_m = std::numeric_limits<double>::quiet_NaN();
    r.read("x_m", p.x_m);
    r.read("y_m", p.y_m);
    r.read("theta_deg", theta_deg);
    r.reject_unknown();
    for (const char* k : {"x_m", "y_m"})
      if (!t->contains(k)) problems.add(key + "." + k, "missing", "each pose needs x_m and y_m (theta_deg is optional)");
    p.theta_rad = theta_deg * std::numbers::pi / 180.0;
    out.push_back(p);
  }
}

// Reports what could not be read together with what was read but is invalid, so that one attempt shows every
// problem of the file; a key already reported is not reported again.
void validate_into(const Scenario& s, ProblemList& problems) {
  try {
    validate(s);
  } catch (const InputError& e) {
    for (const Problem& p : e.problems())
      if (p.more > 0 || !problems.has_key(p.key)) problems.add(p);
  }
}

// Reads the file's table `name`, when it has one, with `read`; then reports the keys of it that nothing read.
template <class Read>
void read_table(TomlReader& top, const char* name, ProblemList& problems, Read&& read) {
  if (const toml::table* t = top.table(name)) {
    TomlReader r(*t, name, problems);
    read(r);
    r.reject_unknown();
  }
}

}  // namespace

void read_scenario_keys(const toml::table& root, Scenario& s, ProblemList& problems, std::string& network_file) {
  TomlReader top(root, "", problems);
  top.read("name", s.name);
  top.read("controller", s.controller);
  top.read("seed", s.seed);
  top.read("network", network_file);

  read_table(top, "arena", problems, [&](TomlReader& r) {
    r.read("width_m", s.arena.width_m);
    r.read("height_m", s.arena.height_m);
  });
  read_table(top, "pucks", problems, [&](TomlReader& r) {
    r.read("count", s.pucks.count);
    r.read("radius_m", s.pucks.radius_m);
    std::string layout = to_string(s.pucks.layout);
    r.read("layout", layout);
    if (layout == "grid") s.pucks.layout = PuckLayout::kGrid;
    else if (layout == "random") s.pucks.layout = PuckLayout::kRandom;
    else problems.add("pucks.layout", fmt::format("\"{}\"", layout), "one of grid, random");
  });
  read_table(top, "robots", problems, [&](TomlReader& r) {
    r.read("count", s.robots.count);
    r.read("radius_m", s.robots.radius_m);
    r.read("wheel_base_m", s.robots.wheel_base_m);
    r.read("max_wheel_speed_mps", s.robots.max_wheel_speed_mps);
    r.read("speed_mps", s.robots.speed_mps);
    if (const toml::array* poses = r.array("pose")) {
      s.robots.initial_poses.clear();
      read_poses(*poses, problems, s.robots.initial_poses);
    }
  });
  read_table(top, "sensors", problems, [&](TomlReader& r) {
    if (const toml::array* a = r.array("sector_centres_deg")) {
      if (a->size() != kSectors) {
        problems.add("sensors.sector_centres_deg", fmt::format("{} values", a->size()), "must list 5 angles (S1..S5)");
      } else {
        for (int k = 0; k < kSectors; ++k) {
          const auto v = (*a)[k].value<double>();
          if (v) s.sensors.sector_centres_deg[k] = *v;
          else problems.add(fmt::format("sensors.sector_centres_deg[{}]", k), show((*a)[k]), "must be a number");
        }
      }
    }
    r.read("sector_width_deg", s.sensors.sector_width_deg);
    r.read("ir_range_m", s.sensors.ir_range_m);
  });
  read_table(top, "gripper", problems, [&](TomlReader& r) {
    std::string capture = to_string(s.gripper.capture);
    r.read("capture", capture);
    if (!parse_capture(capture, s.gripper.capture))
      problems.add("gripper.capture", fmt::format("\"{}\"", capture), "one of mouth, window");
    r.read("scoop_tolerance_m", s.gripper.scoop_tolerance_m);
    r.read("mouth_half_width_m", s.gripper.mouth_half_width_m);
    r.read("microswitch_tolerance_m", s.gripper.microswitch_tolerance_m);
  });
  read_table(top, "motion", problems, [&](TomlReader& r) {
    r.read("dt_s", s.motion.dt_s);
    r.read("decision_period_s", s.motion.decision_period_s);
    std::string gains = "critical";
    r.read("gains", gains);
    if (gains == "classic") s.motion.gains = {10.0, 64.0, 16.0};  // Kanayama et al. 1990's usual set
    else if (gains != "critical") problems.add("motion.gains", fmt::format("\"{}\"", gains), "one of critical, classic");
    r.read("k_x", s.motion.gains.k_x);
    r.read("k_y", s.motion.gains.k_y);
    r.read("k_theta", s.motion.gains.k_theta);
    r.read("reanchor_distance_m", s.motion.reanchor_distance_m);
  });
  read_table(top, "behaviour", problems, [&](TomlReader& r) {
    r.read("turn_rate_radps", s.behaviour.turn_rate_radps);
    r.read("extra_turn_max_deg", s.behaviour.extra_turn_max_deg);
    r.read("backup_s", s.behaviour.backup_s);
    r.read("heading_tolerance_deg", s.behaviour.heading_tolerance_deg);
    r.read("turn_back_deg", s.behaviour.turn_back_deg);
    r.read("reached_heading_rad", s.behaviour.reached_heading_rad);
    r.read("corner_escape", s.behaviour.corner_escape);
    r.read("random_turn_after_backup", s.behaviour.random_turn_after_backup);
  });
  read_table(top, "measure", problems, [&](TomlReader& r) {
    r.read("cluster_distance_m", s.measure.cluster_distance_m);
    r.read("record_period_s", s.measure.record_period_s);
    r.read("max_minutes", s.measure.max_minutes);
  });
  top.reject_unknown();
}

Scenario load_scenario(const std::string& path) { return parse_scenario(read_text_file(path), path); }

Scenario parse_scenario(const std::string& text, const std::string& path) {
  const toml::table root = parse_toml_text(text, path);
  Scenario s = paper_scenario();
  s.source = path;
  s.name = std::filesystem::path(path).stem().string();
  ProblemList problems(path);
  std::string network_file;
  read_scenario_keys(root, s, problems, network_file);
  // Validation works on the Scenario, which has no lines: they are added from the file, for the keys it sets
  // (a problem with a default or an option has no line in it).
  const std::map<std::string, int> lines = key_lines(root);
  try {
    validate_into(s, problems);
    problems.throw_if_any();
    if (!network_file.empty()) {
      std::filesystem::path p(network_file);
      if (p.is_relative()) p = std::filesystem::path(path).parent_path() / p;
      s.network = load_network(p.string());
    }
    validate(s);
  } catch (const InputError& e) {
    rethrow_with_lines(e, lines, path);
  }
  return s;
}

}  // namespace stigmergy
