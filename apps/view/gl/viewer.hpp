// The window's state and its frame: the run (live or replayed), the view, the panels, the keys, the script.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <string>
#include <vector>

#include "view/options.hpp"
#include "view/gl/arena_renderer.hpp"
#include "view/model/live_run.hpp"
#include "view/model/recording.hpp"
#include "view/model/scene.hpp"
#include "view/model/script.hpp"

struct GLFWwindow;

namespace stigmergy::view {

// What main() checked before the window opened.
struct Prepared {
  ViewOptions options;
  std::optional<Scenario> scenario;       // live
  std::unique_ptr<Recording> recording;   // replay
  std::vector<Action> script;
  bool scripted = false;
  bool created_screenshot_dir = false;  // made by prepare(): removed again if the window cannot open
  int width_px = 1280, height_px = 800;
};

// What a frame shows of a live run: a copy made between steps, so that the window draws and inspects while the
// simulation thread steps on (at 10,000 robots one step can take longer than many frames).
struct Shown {
  World world;  // robots without their controllers, pucks, grids, time, counters
  std::vector<MinuteRecord> minutes;
  Trails trails;
  bool finished = false;
  std::optional<int> single_cluster_minute;
  std::size_t edits = 0;
  double first_edit_s = 0.0;
  // The selected robot's controller, network history and microswitch.
  int selected = -1;
  std::string behaviour = "idle";
  int goal_sector = 0, winner = 0;
  unsigned obstacle_epitope = 0, goal_epitope = 0;
  std::vector<double> antibody_level, antibody_concentration;
  NetworkHistory history;
  bool touching = false;
};

class Viewer {
 public:
  Viewer(Prepared prepared, GLFWwindow* window);
  ~Viewer();
  // Runs until the window closes, `q`, or the script's end; returns the exit status.
  int run();
  // The run on screen at the end (for --out, after run()), or null in a replay.
  const LiveRun* live_run() const { return live_.get(); }

 private:
  const Scenario& scenario() const;
  const World& world() const;
  int robot_count() const;

  void frame();
  void advance(double wall_dt_s);
  void sim_loop();                 // the simulation thread of an interactive live run
  void publish(Shown& into) const;  // with mutex_ held
  void stop_simulation();
  // Runs f(run) under the lock and shows the result at once (the window's own changes to the run).
  template <typename F>
  void with_run(F&& f);
  void run_script();
  void handle_input();
  void key(unsigned int c);
  void panels();
  void panel_run();
  void panel_robot();
  void panel_network(int robot);
  void panel_plots();
  void status_bar();
  void help_overlay();
  void labels();
  void update_scene();
  void layout();
  void select(int robot);
  void new_run(const Scenario& s);
  void set_replay_frame(int frame);
  void step_by(int kind, long count);  // 0 physics steps (frames), 1 decisions, 2 minutes
  void notify(const std::string& message);
  void write_screenshot(const std::string& name);
  void write_state_json(const std::string& path);
  void capture_frame_if_recording();
  std::string screenshot_path(const std::string& file) const;

  Prepared prep_;
  GLFWwindow* window_;
  std::unique_ptr<ArenaRenderer> renderer_;
  // The live run: stepped by the simulation thread (interactive) or by the frame loop (a script), always under
  // mutex_; the frame draws `shown_`.
  std::unique_ptr<LiveRun> live_;
  Scenario live_scenario_;
  mutable std::mutex mutex_;
  std::thread worker_;
  std::atomic<bool> stop_{false};
  std::mutex publish_mutex_;
  Shown pending_;            // the simulation thread's latest copy, under publish_mutex_
  bool fresh_ = false;       // pending_ is newer than shown_
  std::atomic<bool> want_publish_{true};
  Shown shown_;
  World replay_world_;
  int replay_frame_ = 0;
  PuckScene scene_;
  bool scene_dirty_ = true;
  ViewTransform view_;
  bool fitted_ = false;
  int fb_w_ = 0, fb_h_ = 0;
  int selected_ = -1;
  std::atomic<int> followed_{-1};  // the robot whose controller the copies take (selected_, for the other thread)

  std::atomic<bool> playing_{false};
  std::atomic<double> speed_{1.0};  // 0: as fast as it goes
  double step_debt_ = 0.0;       // physics steps (live) or frames (replay) owed to the clock
  bool quit_ = false;
  int exit_status_ = 0;

  // Interaction.
  enum class Drag { kNone, kRobot, kPuck, kPan };
  Drag drag_ = Drag::kNone;
  int drag_index_ = -1;
  double drag_dx_m_ = 0.0, drag_dy_m_ = 0.0;
  bool show_help_ = false, show_panel_ = true, show_plots_ = true, trails_ = true, halos_ = true, sensors_ = true;
  bool recording_frames_ = false;
  int frame_number_ = 0;
  std::string message_;
  double message_until_ = 0.0;

  // New-run settings in the panel.
  int controller_choice_ = 0;
  int robots_choice_ = 2;
  unsigned long long seed_choice_ = 1;

  // Script.
  std::size_t pc_ = 0;
  long wait_frames_ = 0;
  std::string pending_screenshot_;
  int warmup_frames_ = 2;

  // Measured.
  double clock_s_ = 0.0;        // the frame clock: real, or the script's frames
  double rate_window_s_ = 0.0, rate_sim_s_ = 0.0;
  int rate_frames_ = 0;
  double fps_ = 0.0, rtf_ = 0.0;
  long total_frames_ = 0;
  double total_play_sim_s_ = 0.0;     // simulated seconds shown advancing
  double last_advance_wall_s_ = 0.0;  // when the shown time last moved
  double last_shown_time_s_ = 0.0;
  double frame_wall_s_ = 0.0;  // when the last frame began
  double start_wall_s_ = 0.0;
};

}  // namespace stigmergy::view
