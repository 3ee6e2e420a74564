#include "options.hpp"

#include <cstdio>

#include <fmt/format.h>

#include "stigmergy/error.hpp"

namespace stigmergy::view {

void ViewOptions::add_to(CLI::App& app) {
  scenario.add_to(app);
  CLI::Option* replay =
      app.add_option("--replay", replay_dir,
                     "Replay a finished `stigmergy run --out` directory (trajectory.csv, puck_events.csv) instead of "
                     "running")
          ->type_name("DIR");
  for (const char* name : {"--scenario", "--controller", "--robots", "--seed", "--network", "--max-minutes", "--set"})
    if (CLI::Option* o = app.get_option_no_throw(name)) replay->excludes(o);
  app.add_option("--script", script_file,
                 "Run the actions of FILE (step N, decide N, minute N, select I, pause, play, drag robot|puck I X Y, "
                 "screenshot NAME, quit; see README) and exit: the headless, scripted mode")
      ->type_name("FILE");
  app.add_option("--screenshot-dir", screenshot_dir,
                 "Where screenshots (P, or the script's screenshot NAME) and frame sequences (V) go; default: the "
                 "current directory")
      ->type_name("DIR");
  CLI::Option* out = app.add_option("--out", out_dir,
                                    "On exit, write the run's minutes.csv, pucks.csv, robots.csv, trajectory.csv, "
                                    "puck_events.csv and run.json here, as `stigmergy run --out` does (an edited "
                                    "run says so)")
                         ->type_name("DIR");
  replay->excludes(out);
  app.add_option("--window", window, "Window size in pixels (default 1280x800)")->type_name("WxH");
  app.add_option("--speed", speed, "Real-time factor to aim at while playing (default 1; 0: as fast as it goes)")
      ->type_name("X");
  app.add_flag("--stats", stats, "On exit, print frames per second and the real-time factor achieved");
  app.add_option("--quit-after", quit_after_s, "Quit after S seconds of real time (with --stats: a measurement)")
      ->type_name("S");
}

void ViewOptions::window_size(int& width_px, int& height_px) const {
  int w = 0, h = 0;
  char extra = 0;
  if (std::sscanf(window.c_str(), "%dx%d%c", &w, &h, &extra) != 2 || w < 320 || h < 240 || w > 8192 || h > 8192)
    throw InputError(Problem{"--window", "", window, "WIDTHxHEIGHT in pixels, from 320x240 to 8192x8192"});
  width_px = w;
  height_px = h;
}

}  // namespace stigmergy::view
