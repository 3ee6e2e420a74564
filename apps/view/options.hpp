// The options of `stigmergy view`, shared by the `stigmergy` binary (which parses them, so that --help and
// syntax errors behave as in every other subcommand, then hands over to stigmergy-view) and by stigmergy-view.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "../stigmergy/commands.hpp"

namespace stigmergy::view {

struct ViewOptions {
  cli::ScenarioOptions scenario;
  std::string replay_dir;
  std::string script_file;
  std::string screenshot_dir;
  std::string out_dir;
  std::string window = "1280x800";
  double speed = 1.0;  // the real-time factor to aim at; 0: as fast as the machine goes
  bool stats = false;
  double quit_after_s = 0.0;  // > 0: quit after this many seconds of real time (measurements, demos)

  void add_to(CLI::App& app);
  // The window's size from --window; throws InputError naming the option.
  void window_size(int& width_px, int& height_px) const;
};

}  // namespace stigmergy::view
