#include "view/model/script.hpp"

#include <cmath>
#include <cstdlib>
#include <regex>
#include <sstream>

#include <fmt/format.h>

#include "render/csv.hpp"
#include "stigmergy/error.hpp"

namespace stigmergy::view {

namespace {

constexpr const char* kActions =
    "step N, decide N, minute N, seek T_S, select I, select none, pause, play, wait N, speed X, speed max, "
    "drag robot I X_M Y_M, drag puck I X_M Y_M, screenshot NAME, record start, record stop, quit";

std::vector<std::string> words_of(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

bool parse_long(const std::string& s, long& out) {
  if (s.empty() || s.size() > 12) return false;
  char* end = nullptr;
  out = std::strtol(s.c_str(), &end, 10);
  return *end == '\0';
}

bool parse_double(const std::string& s, double& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return *end == '\0' && std::isfinite(out);
}

}  // namespace

std::vector<Action> parse_script(const std::string& text, const std::string& path, const ScriptContext& context) {
  std::vector<Problem> problems;
  std::vector<Action> actions;
  std::istringstream in(text);
  int number = 0;
  bool playing = false;
  for (std::string raw; std::getline(in, raw);) {
    ++number;
    std::string line = raw.substr(0, raw.find('#'));
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::vector<std::string> w = words_of(line);
    if (w.empty()) continue;
    std::string shown = w[0];
    for (std::size_t k = 1; k < w.size(); ++k) shown += " " + w[k];
    auto bad = [&](const std::string& why) { problems.push_back({path, shown, "", fmt::format("{} (line {})", why, number)}); };
    Action a;
    a.line = number;
    const std::string& verb = w[0];
    auto count_arg = [&](long lo, long hi, const char* what) {
      if (w.size() == 1) return true;  // N defaults to 1
      if (w.size() != 2 || !parse_long(w[1], a.count) || a.count < lo || a.count > hi) {
        bad(fmt::format("{}: {} must be a whole number in [{}, {}]", verb, what, lo, hi));
        return false;
      }
      return true;
    };
    if (verb == "step" || verb == "decide" || verb == "minute") {
      a.kind = verb == "step" ? ActionKind::kStep : verb == "decide" ? ActionKind::kDecide : ActionKind::kMinute;
      if (!count_arg(1, 100000000, "N")) continue;
      if (context.replay && a.kind == ActionKind::kDecide) {
        bad("decide: a replay has no decisions (it steps by frames: step N, minute N, seek T_S)");
        continue;
      }
    } else if (verb == "wait") {
      a.kind = ActionKind::kWait;
      if (!count_arg(1, 1000000, "N (frames)")) continue;
    } else if (verb == "seek") {
      a.kind = ActionKind::kSeek;
      if (w.size() != 2 || !parse_double(w[1], a.value) || a.value < 0) {
        bad("seek: T_S must be a time in seconds from 0");
        continue;
      }
      if (!context.replay) {
        bad("seek: only a replay (--replay DIR) can go to a time; a live run steps forward");
        continue;
      }
    } else if (verb == "select") {
      a.kind = ActionKind::kSelect;
      long i = -1;
      if (w.size() == 2 && w[1] == "none") {
        a.index = -1;
      } else if (w.size() != 2 || !parse_long(w[1], i) || i < 0 || i >= context.robots) {
        bad(fmt::format("select: I must be a robot index in [0, {}) or none", context.robots));
        continue;
      } else {
        a.index = static_cast<int>(i);
      }
    } else if (verb == "pause" || verb == "play" || verb == "quit") {
      a.kind = verb == "pause" ? ActionKind::kPause : verb == "play" ? ActionKind::kPlay : ActionKind::kQuit;
      if (w.size() != 1) {
        bad(fmt::format("{}: takes no argument", verb));
        continue;
      }
      if (a.kind == ActionKind::kPause) playing = false;
      if (a.kind == ActionKind::kPlay) playing = true;
    } else if (verb == "speed") {
      a.kind = ActionKind::kSpeed;
      if (w.size() == 2 && w[1] == "max") {
        a.value = 0.0;
      } else if (w.size() != 2 || !parse_double(w[1], a.value) || a.value <= 0 || a.value > 1e6) {
        bad("speed: X must be a real-time factor in (0, 1000000], or max");
        continue;
      }
    } else if (verb == "drag") {
      const bool robot = w.size() > 1 && w[1] == "robot";
      a.kind = robot ? ActionKind::kDragRobot : ActionKind::kDragPuck;
      long i = -1;
      const int limit = robot ? context.robots : context.pucks;
      if (w.size() != 5 || (w[1] != "robot" && w[1] != "puck")) {
        bad("drag: drag robot I X_M Y_M, or drag puck I X_M Y_M");
        continue;
      }
      if (!parse_long(w[2], i) || i < 0 || i >= limit) {
        bad(fmt::format("drag: I must be a {} index in [0, {})", w[1], limit));
        continue;
      }
      a.index = static_cast<int>(i);
      if (!parse_double(w[3], a.x_m) || !parse_double(w[4], a.y_m)) {
        bad("drag: X_M and Y_M must be finite numbers (metres)");
        continue;
      }
      if (context.replay) {
        bad("drag: a replay shows what was recorded and cannot be edited");
        continue;
      }
      if (playing) {
        bad("drag: things are moved while paused (pause first)");
        continue;
      }
    } else if (verb == "record") {
      a.kind = ActionKind::kRecord;
      if (w.size() != 2 || (w[1] != "start" && w[1] != "stop")) {
        bad("record: record start, or record stop");
        continue;
      }
      if (!context.screenshot_dir) {
        bad("record: needs --screenshot-dir DIR to write the frames into");
        continue;
      }
      a.value = w[1] == "start" ? 1.0 : 0.0;
    } else if (verb == "screenshot") {
      a.kind = ActionKind::kScreenshot;
      static const std::regex kName(R"([A-Za-z0-9_][A-Za-z0-9_.-]*)");
      if (w.size() != 2 || !std::regex_match(w[1], kName) || w[1].size() > 200) {
        bad("screenshot: NAME must be a plain file name (letters, digits, _ . -), without .png");
        continue;
      }
      if (!context.screenshot_dir) {
        bad("screenshot: needs --screenshot-dir DIR to write NAME.png into");
        continue;
      }
      a.name = w[1];
    } else {
      bad(fmt::format("unknown action; the actions are {}", kActions));
      continue;
    }
    actions.push_back(a);
  }
  if (!problems.empty()) throw InputError(problems);
  return actions;
}

std::vector<Action> load_script(const std::string& path, const ScriptContext& context) {
  return parse_script(read_whole_file(path), path, context);
}

}  // namespace stigmergy::view
