// The scripted, headless mode of `stigmergy view --script FILE`: one action a line, run in order, one frame
// (or more) each. The whole script is read and checked before the window opens, so that a bad line stops the
// viewer with exit status 2 before anything is written.
#pragma once

#include <string>
#include <vector>

namespace stigmergy::view {

enum class ActionKind {
  kStep,        // step N: N physics steps
  kDecide,      // decide N: to the N-th next decision time
  kMinute,      // minute N: to the N-th next minute (record) time
  kSeek,        // seek T_S: (replay) to the frame at or before T_S seconds
  kSelect,      // select I: inspect robot I (0-based, as in the CSV files); select none: no robot
  kPause,
  kPlay,
  kWait,        // wait N: N frames of the script's clock (1/60 s each) while playing or paused
  kSpeed,       // speed X: the real-time factor to aim at while playing; speed max: as fast as it goes
  kDragRobot,   // drag robot I X_M Y_M
  kDragPuck,    // drag puck I X_M Y_M
  kScreenshot,  // screenshot NAME: DIR/NAME.png and DIR/NAME.json (the viewer's state)
  kRecord,      // record start / record stop: the numbered frame sequence DIR/frame-NNNNNN.png
  kQuit,
};

struct Action {
  ActionKind kind = ActionKind::kQuit;
  int line = 0;
  long count = 1;      // step, decide, minute, wait
  int index = -1;      // select (-1: none), drag
  double x_m = 0.0, y_m = 0.0;
  double value = 0.0;  // seek: seconds; speed: factor (0: max)
  std::string name;    // screenshot
};

struct ScriptContext {
  bool replay = false;
  int robots = 0;
  int pucks = 0;
  bool screenshot_dir = false;  // --screenshot-dir given
};

// The seconds of wall-clock time one frame of a script stands for: a script's play and wait are measured in
// frames, so that a script does the same on any machine.
inline constexpr double kScriptFrameS = 1.0 / 60.0;

// Parses and checks a script's text against what the viewer shows; throws InputError listing every bad line
// (the file, the line's text, why, and the line number).
std::vector<Action> parse_script(const std::string& text, const std::string& path, const ScriptContext& context);
// The same from a file (InputError when it cannot be read).
std::vector<Action> load_script(const std::string& path, const ScriptContext& context);

}  // namespace stigmergy::view
