#include "stigmergy/outputs.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "stigmergy/error.hpp"

namespace stigmergy {

nlohmann::ordered_json to_json(const Network& n) {
  nlohmann::ordered_json j = {{"name", n.name},
                              {"source", n.source},
                              {"alpha", n.alpha},
                              {"beta", n.beta},
                              {"euler_step", n.euler_step},
                              {"sub_iterations", n.sub_iterations},
                              {"level_min", n.level_min},
                              {"level_max", n.level_max},
                              {"squash_offset", n.squash_offset},
                              {"selection_threshold", n.selection_threshold}};
  auto& list = j["antibody"] = nlohmann::ordered_json::array();
  for (const Antibody& a : n.antibodies)
    list.push_back({{"paratope_type", to_string(a.paratope_type)},
                    {"paratope", a.paratope},
                    {"action", to_string(a.action)},
                    {"idiotope_type", to_string(a.idiotope_type)},
                    {"idiotope", a.idiotope},
                    {"natural_death", a.natural_death}});
  return j;
}

nlohmann::ordered_json to_json(const Scenario& s) {
  nlohmann::ordered_json j = {{"name", s.name}, {"source", s.source}, {"controller", s.controller}, {"seed", s.seed}};
  j["arena"] = {{"width_m", s.arena.width_m}, {"height_m", s.arena.height_m}};
  j["pucks"] = {{"count", s.pucks.count}, {"radius_m", s.pucks.radius_m}, {"layout", to_string(s.pucks.layout)}};
  j["robots"] = {{"count", s.robots.count},
                 {"radius_m", s.robots.radius_m},
                 {"wheel_base_m", s.robots.wheel_base_m},
                 {"max_wheel_speed_mps", s.robots.max_wheel_speed_mps},
                 {"speed_mps", s.robots.speed_mps}};
  if (!s.robots.initial_poses.empty()) {
    auto& poses = j["robots"]["pose"] = nlohmann::ordered_json::array();
    for (const Pose& p : s.robots.initial_poses)
      poses.push_back({{"x_m", p.x_m}, {"y_m", p.y_m}, {"theta_deg", p.theta_rad * 180.0 / 3.14159265358979323846}});
  }
  j["sensors"] = {{"sector_centres_deg", s.sensors.sector_centres_deg},
                  {"sector_width_deg", s.sensors.sector_width_deg},
                  {"ir_range_m", s.sensors.ir_range_m}};
  j["gripper"] = {{"capture", to_string(s.gripper.capture)},
                  {"scoop_tolerance_m", s.gripper.scoop_tolerance_m},
                  {"mouth_half_width_m", s.gripper.mouth_half_width_m},
                  {"microswitch_tolerance_m", s.gripper.microswitch_tolerance_m}};
  j["motion"] = {{"dt_s", s.motion.dt_s},
                 {"decision_period_s", s.motion.decision_period_s},
                 {"k_x", s.motion.gains.k_x},
                 {"k_y", s.motion.gains.k_y},
                 {"k_theta", s.motion.gains.k_theta},
                 {"reanchor_distance_m", s.motion.reanchor_distance_m}};
  j["behaviour"] = {{"turn_rate_radps", s.behaviour.turn_rate_radps},
                    {"extra_turn_max_deg", s.behaviour.extra_turn_max_deg},
                    {"backup_s", s.behaviour.backup_s},
                    {"heading_tolerance_deg", s.behaviour.heading_tolerance_deg},
                    {"turn_back_deg", s.behaviour.turn_back_deg},
                    {"reached_heading_rad", s.behaviour.reached_heading_rad},
                    {"corner_escape", s.behaviour.corner_escape},
                    {"random_turn_after_backup", s.behaviour.random_turn_after_backup}};
  j["measure"] = {{"cluster_distance_m", s.measure.cluster_distance_m},
                  {"record_period_s", s.measure.record_period_s},
                  {"max_minutes", s.measure.max_minutes}};
  if (s.controller == "immune") j["network"] = to_json(s.network);
  return j;
}

std::string minutes_csv(const std::vector<MinuteRecord>& minutes) {
  std::string out = "minute,clusters,largest_cluster\n";
  for (const MinuteRecord& m : minutes) out += fmt::format("{},{},{}\n", m.minute, m.clusters, m.largest_cluster);
  return out;
}

void append_pucks_csv(std::string& out, const World& w, int minute) {
  for (std::size_t p = 0; p < w.puck_x.size(); ++p)
    fmt::format_to(std::back_inserter(out), "{},{},{},{},{}\n", minute, p, w.puck_x[p], w.puck_y[p], w.puck_holder[p]);
}

bool prepare_output_dir(const std::string& dir, const char* option) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InputError(Problem{option, "", dir, "a file is in the way: the output must be a directory"});
  const bool created = fs::create_directories(dir, ec);
  if (ec) throw InputError(Problem{option, "", dir, fmt::format("cannot create the directory: {}", ec.message())});
  // access() is not enough: root passes it on a read-only file system; a real file is the only sure test.
  const std::string probe = (fs::path(dir) / ".stigmergy-write-test").string();
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int e = errno;
    if (created) fs::remove(dir, ec);
    throw InputError(Problem{option, "", dir, fmt::format("the directory is not writable: {}", std::strerror(e))});
  }
  ::close(fd);
  ::unlink(probe.c_str());
  return created;
}

int write_durably(int fd, const std::string& bytes) {
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return n < 0 ? errno : ENOSPC;
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return ::fsync(fd) != 0 ? errno : 0;
}

void write_file_atomic(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError(Problem{path, "", "", fmt::format("cannot be written: {}", std::strerror(errno))});
  // Durable before the rename, so that a crash never leaves an empty file under the final name.
  int error = write_durably(fd, content);
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) {
    ::unlink(tmp.c_str());
    throw InputError(Problem{path, "", "", fmt::format("write failed: {}", std::strerror(error))});
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    throw InputError(Problem{path, "", "", fmt::format("cannot be renamed into place: {}", std::strerror(e))});
  }
}

}  // namespace stigmergy
