#include "view/gl/viewer.hpp"

#include <cairo.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <numbers>

#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <fmt/format.h>
#include <imgui.h>
#include <nlohmann/json.hpp>

#include "stigmergy/error.hpp"
#include "stigmergy/network_trace.hpp"
#include "stigmergy/outputs.hpp"
#include "stigmergy/sensors.hpp"
#include "view/gl/gl.hpp"

namespace stigmergy::view {

namespace {

namespace fs = std::filesystem;

constexpr float kPanelWidthPx = 410.0f;
constexpr float kStatusHeightPx = 26.0f;
constexpr double kMaxSpeedBudgetS = 0.030;     // stepping per frame at "as fast as it goes"
constexpr double kSpeeds[] = {0.1, 0.25, 0.5, 1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 0};
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

double wall_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string speed_name(double speed) { return speed == 0.0 ? std::string("max") : fmt::format("x{:g}", speed); }

std::string bits(unsigned epitope) {
  std::string out;
  for (int k = kSectors - 1; k >= 0; --k) out += (epitope >> k) & 1u ? '1' : '0';
  return out;
}

ImU32 im_colour(Rgb c) { return IM_COL32(c.r, c.g, c.b, 255); }

// The antibodies' colours in the scrolling plot: the cluster palette, then darker shades of it.
ImU32 antibody_colour(int i) {
  const Rgb c = kClusterColours[i % std::size(kClusterColours)];
  const double f = i < static_cast<int>(std::size(kClusterColours)) ? 1.0 : 0.6;
  return IM_COL32(static_cast<int>(c.r * f), static_cast<int>(c.g * f), static_cast<int>(c.b * f), 255);
}

cairo_status_t append_bytes(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

// The back buffer as PNG bytes (read before the swap).
std::string framebuffer_png(int w, int h) {
  std::vector<unsigned char> rgba(static_cast<std::size_t>(w) * h * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  cairo_surface_flush(surface);
  unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  for (int y = 0; y < h; ++y) {
    const unsigned char* src = rgba.data() + static_cast<std::size_t>(h - 1 - y) * w * 4;  // GL rows go up
    auto* dst = reinterpret_cast<std::uint32_t*>(data + static_cast<std::size_t>(y) * stride);
    for (int x = 0; x < w; ++x)
      dst[x] = 0xff000000u | (std::uint32_t{src[4 * x]} << 16) | (std::uint32_t{src[4 * x + 1]} << 8) | src[4 * x + 2];
  }
  cairo_surface_mark_dirty(surface);
  std::string bytes;
  const cairo_status_t status = cairo_surface_write_to_png_stream(surface, append_bytes, &bytes);
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(std::string("cairo: encoding a screenshot: ") + cairo_status_to_string(status));
  return bytes;
}

}  // namespace

Viewer::Viewer(Prepared prepared, GLFWwindow* window) : prep_(std::move(prepared)), window_(window) {
  renderer_ = std::make_unique<ArenaRenderer>();
  speed_ = prep_.options.speed;
  if (prep_.scenario) {
    new_run(*prep_.scenario);
  } else {
    set_replay_frame(0);
  }
  const Scenario& s = scenario();
  const std::vector<std::string> names = controller_names();
  controller_choice_ = static_cast<int>(std::find(names.begin(), names.end(), s.controller) - names.begin());
  robots_choice_ = s.robots.count;
  seed_choice_ = s.seed;
  // Interactively the run plays from the start; a script starts paused and says when to play.
  playing_ = !prep_.scripted;
  start_wall_s_ = wall_now();
  if (live_ && !prep_.scripted) worker_ = std::thread([this] { sim_loop(); });
}

Viewer::~Viewer() { stop_simulation(); }

void Viewer::stop_simulation() {
  stop_ = true;
  if (worker_.joinable()) worker_.join();
}

const Scenario& Viewer::scenario() const { return live_ ? live_scenario_ : prep_.recording->scenario(); }
const World& Viewer::world() const { return live_ ? shown_.world : replay_world_; }

void Viewer::publish(Shown& into) const {
  const World& w = live_->world();
  World& d = into.world;
  d.step = w.step;
  d.time_s = w.time_s;
  d.derived = w.derived;
  d.counters = w.counters;
  d.puck_x = w.puck_x;
  d.puck_y = w.puck_y;
  d.puck_holder = w.puck_holder;
  d.puck_grid = w.puck_grid;
  d.robot_grid = w.robot_grid;
  d.robots = w.robots;  // plain data, into the storage of the last copy
  // Controllers stay with the run: the window shows what each robot read at its last decision.
  d.controls.resize(w.controls.size());
  for (std::size_t i = 0; i < w.controls.size(); ++i) d.controls[i].readings = w.controls[i].readings;
  into.minutes = live_->minutes();
  into.trails = live_->trails();
  into.finished = live_->finished();
  into.single_cluster_minute = live_->minutes_to_single_cluster();
  into.edits = live_->edits().size();
  into.first_edit_s = live_->edits().empty() ? 0.0 : live_->edits().front().time_s;
  const int sel = live_->network_history().robot >= 0 ? live_->network_history().robot : followed_.load();
  into.selected = sel >= 0 && sel < static_cast<int>(w.robots.size()) ? sel : -1;
  if (into.selected >= 0) {
    const ControllerState st = w.controls[into.selected].controller->state();
    into.behaviour = std::string(st.behaviour);
    into.goal_sector = st.goal_sector;
    into.winner = st.winner;
    into.obstacle_epitope = st.obstacle_epitope;
    into.goal_epitope = st.goal_epitope;
    into.antibody_level.assign(st.antibody_level.begin(), st.antibody_level.end());
    into.antibody_concentration.assign(st.antibody_concentration.begin(), st.antibody_concentration.end());
    into.history = live_->network_history();
    into.touching = w.robots[into.selected].held_puck >= 0 && microswitch(live_scenario_, w, into.selected);
  }
}

template <typename F>
void Viewer::with_run(F&& f) {
  std::lock_guard<std::mutex> lock(mutex_);
  f(*live_);
  publish(shown_);
  std::lock_guard<std::mutex> p(publish_mutex_);
  fresh_ = false;  // what the simulation thread published before this is older
  scene_dirty_ = true;
}

// The simulation thread: steps at the speed asked (or as fast as it goes), in batches of about 10 ms under the
// lock, and hands the window a copy of the world whenever the window has taken the previous one.
void Viewer::sim_loop() {
  double last = wall_now(), owed = 0.0;
  std::int64_t published = -1;
  while (!stop_) {
    bool idle = true;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (playing_ && live_->finished()) playing_ = false;
      const double now = wall_now();
      if (playing_) {
        const double speed = speed_, dt = live_scenario_.motion.dt_s;
        // Owed steps, at most a quarter second's worth: a slow machine falls behind rather than running away.
        if (speed > 0.0) owed = std::min(owed + speed * (now - last) / dt, 1.0 + speed * 0.25 / dt);
        const double t0 = wall_now();
        while ((speed == 0.0 || owed >= 1.0) && !live_->finished()) {
          live_->step_once();
          owed -= speed > 0.0 ? 1.0 : 0.0;
          if (wall_now() - t0 > 0.010) break;
        }
        idle = speed > 0.0 && owed < 1.0;
      } else {
        owed = 0.0;
      }
      last = now;
      // The window has taken the last copy, and the world has moved since: a new copy.
      if (want_publish_ && live_->world().step != published) {
        std::lock_guard<std::mutex> p(publish_mutex_);
        publish(pending_);
        fresh_ = true;
        want_publish_ = false;
        published = live_->world().step;
      }
    }
    if (!playing_)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    else if (idle)
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    else
      std::this_thread::yield();
  }
}
int Viewer::robot_count() const { return static_cast<int>(world().robots.size()); }

void Viewer::new_run(const Scenario& s) {
  // --out: the replay record at `run`'s default period, when it divides the minute (as `run` requires).
  int trajectory_steps = 0;
  if (!prep_.options.out_dir.empty()) {
    const long steps = std::lround(kTrajectoryPeriodS / s.motion.dt_s);
    if (steps >= 1 && std::abs(static_cast<double>(steps) * s.motion.dt_s - kTrajectoryPeriodS) < 1e-9 &&
        steps_in(s.measure.record_period_s, s.motion.dt_s) % steps == 0)
      trajectory_steps = static_cast<int>(steps);
  }
  const int keep = selected_;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    live_ = std::make_unique<LiveRun>(s, !prep_.options.out_dir.empty(), trajectory_steps);
    live_scenario_ = s;
  }
  selected_ = -1;
  followed_ = -1;
  select(keep < s.robots.count ? keep : -1);
  step_debt_ = 0.0;
  scene_dirty_ = true;
  fitted_ = false;
}

void Viewer::set_replay_frame(int frame) {
  const Recording& rec = *prep_.recording;
  replay_frame_ = std::clamp(frame, 0, rec.frames() - 1);
  rec.world_at(replay_frame_, replay_world_);
  scene_dirty_ = true;
}

void Viewer::select(int robot) {
  if (robot < 0 || robot >= robot_count()) robot = -1;
  selected_ = robot;
  followed_ = robot;
  if (live_) with_run([robot](LiveRun& run) { run.follow_network(robot); });
}

void Viewer::notify(const std::string& message) {
  message_ = message;
  message_until_ = clock_s_ + 4.0;
}

void Viewer::step_by(int kind, long count) {
  if (live_) {
    with_run([&](LiveRun& run) {
      if (kind == 0) run.advance_steps(count);
      if (kind == 1) run.advance_decisions(static_cast<int>(count));
      if (kind == 2) run.advance_minutes(static_cast<int>(count));
    });
    if (shown_.finished) notify("the run has ended: one cluster, or the minute cap");
  } else {
    const Recording& rec = *prep_.recording;
    if (kind == 2) {
      const double minute = std::floor(rec.frame_time_s(replay_frame_) / rec.scenario().measure.record_period_s);
      set_replay_frame(rec.frame_at((minute + static_cast<double>(count)) * rec.scenario().measure.record_period_s));
    } else {
      set_replay_frame(replay_frame_ + static_cast<int>(count));
    }
  }
  scene_dirty_ = true;
}

int Viewer::run() {
  double last = prep_.scripted ? 0.0 : glfwGetTime();
  while (!quit_ && !glfwWindowShouldClose(window_)) {
    glfwPollEvents();
    if (prep_.options.quit_after_s > 0.0 && wall_now() - start_wall_s_ >= prep_.options.quit_after_s) break;
    double dt = 0.0;
    if (prep_.scripted) {
      dt = kScriptFrameS;
    } else {
      const double now = glfwGetTime();
      dt = std::min(now - last, 0.25);
      last = now;
    }
    clock_s_ += dt;
    if (prep_.scripted) {
      if (warmup_frames_ > 0) {
        --warmup_frames_;
      } else if (wait_frames_ > 0) {
        --wait_frames_;
        advance(dt);
      } else {
        run_script();
        if (pending_screenshot_.empty() && wait_frames_ == 0) advance(dt);
      }
    } else {
      advance(dt);
    }
    frame();
    ++total_frames_;
  }
  stop_simulation();
  if (prep_.options.stats) {
    const double wall = wall_now() - start_wall_s_;
    // The factor over the time the simulation moved: from the first frame to the last one that showed progress.
    const double moving = std::max(last_advance_wall_s_ - start_wall_s_, 1e-9);
    fmt::print("frames={} wall_s={:.2f} fps={:.1f} simulated_s={:.2f} moving_wall_s={:.2f} real_time_factor={:.2f}\n",
               total_frames_, wall, static_cast<double>(total_frames_) / std::max(wall, 1e-9), total_play_sim_s_,
               moving, total_play_sim_s_ / moving);
  }
  return exit_status_;
}

void Viewer::advance(double wall_dt_s) {
  const double t0 = wall_now();
  if (playing_ && live_ && prep_.scripted) {
    // A script steps in the frame loop: its play is so many steps per frame of its clock, the same everywhere.
    if (shown_.finished) {
      playing_ = false;
    } else {
      const double speed = speed_;
      with_run([&](LiveRun& run) {
        const double dt = run.scenario().motion.dt_s;
        if (speed > 0.0) {
          step_debt_ += speed * wall_dt_s / dt;
          const auto owed = static_cast<std::int64_t>(std::floor(step_debt_));
          step_debt_ -= static_cast<double>(owed);
          run.advance_steps(owed);
        } else {
          while (!run.finished() && wall_now() - t0 < kMaxSpeedBudgetS) run.step_once();
        }
      });
    }
  } else if (playing_ && !live_) {
    const Recording& rec = *prep_.recording;
    if (replay_frame_ >= rec.frames() - 1) {
      playing_ = false;
    } else {
      step_debt_ += (speed_ > 0.0 ? speed_.load() : 1000.0) * wall_dt_s / rec.period_s();
      const int owed = static_cast<int>(std::floor(step_debt_));
      step_debt_ -= owed;
      if (owed > 0) set_replay_frame(replay_frame_ + owed);
    }
  }
}

void Viewer::run_script() {
  const std::vector<Action>& script = prep_.script;
  while (pc_ < script.size()) {
    const Action& a = script[pc_++];
    switch (a.kind) {
      case ActionKind::kStep: step_by(0, a.count); break;
      case ActionKind::kDecide: step_by(1, a.count); break;
      case ActionKind::kMinute: step_by(2, a.count); break;
      case ActionKind::kSeek: set_replay_frame(prep_.recording->frame_at(a.value)); break;
      case ActionKind::kSelect: select(a.index); break;
      case ActionKind::kPause: playing_ = false; break;
      case ActionKind::kPlay: playing_ = true; break;
      case ActionKind::kSpeed: speed_ = a.value; break;
      case ActionKind::kWait: wait_frames_ = a.count; return;
      case ActionKind::kDragRobot:
      case ActionKind::kDragPuck:
        try {
          with_run([&](LiveRun& run) {
            if (a.kind == ActionKind::kDragRobot)
              run.move_robot(a.index, a.x_m, a.y_m);
            else
              run.move_puck(a.index, a.x_m, a.y_m);
          });
        } catch (const InputError& e) {
          std::vector<Problem> problems = e.problems();
          for (Problem& p : problems) p.where = fmt::format("{}, line {}", prep_.options.script_file, a.line);
          throw InputError(problems);
        }
        scene_dirty_ = true;
        break;
      case ActionKind::kScreenshot: pending_screenshot_ = a.name; return;
      case ActionKind::kRecord: recording_frames_ = a.value != 0.0; break;
      case ActionKind::kQuit: quit_ = true; return;
    }
  }
  quit_ = true;  // a script ends with an implicit quit
}

void Viewer::update_scene() {
  if (!scene_dirty_) return;
  build_puck_scene(scenario(), world(), scene_);
  scene_dirty_ = false;
}

void Viewer::layout() {
  glfwGetFramebufferSize(window_, &fb_w_, &fb_h_);
  const double panel = show_panel_ ? kPanelWidthPx : 0.0;
  view_.viewport_x = 0.0;
  view_.viewport_y = kStatusHeightPx;
  view_.viewport_w = std::max(1.0, fb_w_ - panel);
  view_.viewport_h = std::max(1.0, fb_h_ - static_cast<double>(kStatusHeightPx));
  if (!fitted_) {
    view_.fit(scenario());
    fitted_ = true;
  }
}

void Viewer::frame() {
  if (live_ && !prep_.scripted) {
    std::lock_guard<std::mutex> p(publish_mutex_);
    if (fresh_) {
      std::swap(shown_, pending_);
      fresh_ = false;
      scene_dirty_ = true;
    }
    want_publish_ = true;
  }
  // The rates shown, over the last half second: frames drawn, simulated seconds per real second.
  {
    const double now = wall_now(), t = world().time_s;
    const double real_dt = frame_wall_s_ > 0.0 ? now - frame_wall_s_ : 0.0;
    frame_wall_s_ = now;
    const double simulated = std::max(0.0, t - last_shown_time_s_);
    last_shown_time_s_ = t;
    total_play_sim_s_ += simulated;
    if (simulated > 0.0) last_advance_wall_s_ = now;
    rate_window_s_ += real_dt;
    rate_sim_s_ += simulated;
    ++rate_frames_;
    if (rate_window_s_ >= 0.5) {
      fps_ = rate_frames_ / rate_window_s_;
      rtf_ = rate_sim_s_ / rate_window_s_;
      rate_window_s_ = rate_sim_s_ = 0.0;
      rate_frames_ = 0;
    }
  }
  layout();
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  if (!prep_.scripted) handle_input();
  update_scene();

  DrawOptions draw;
  draw.trails = trails_ && live_ != nullptr;
  draw.halos = halos_;
  draw.selected = selected_;
  if (sensors_ && selected_ >= 0) {
    const Scenario& s = scenario();
    const World& w = world();
    draw.sectors.robot = selected_;
    if (live_) {
      // What the controller read at its last decision: the sectors that chose the action on screen.
      draw.sectors.obstacle = w.controls[selected_].readings.obstacle;
      draw.sectors.concentration = w.controls[selected_].readings.concentration;
      draw.sectors.goal_sector = shown_.selected == selected_ ? shown_.goal_sector : 0;
    } else {
      draw.sectors.obstacle = obstacle_detectors(s, w, selected_);
      draw.sectors.concentration = concentration_detectors(s, w, selected_);
    }
  }
  status_bar();
  if (show_panel_) panels();
  labels();
  if (show_help_) help_overlay();
  ImGui::Render();

  renderer_->draw(scenario(), world(), scene_, live_ ? &shown_.trails : nullptr, view_, fb_w_, fb_h_, draw);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

  if (!pending_screenshot_.empty()) {
    write_screenshot(pending_screenshot_);
    pending_screenshot_.clear();
  }
  capture_frame_if_recording();
  glfwSwapBuffers(window_);
}

std::string Viewer::screenshot_path(const std::string& file) const {
  const std::string& dir = prep_.options.screenshot_dir;
  return (dir.empty() ? fs::path(file) : fs::path(dir) / file).string();
}

void Viewer::write_screenshot(const std::string& name) {
  if (!prep_.options.screenshot_dir.empty()) fs::create_directories(prep_.options.screenshot_dir);
  write_file_atomic(screenshot_path(name + ".png"), framebuffer_png(fb_w_, fb_h_));
  write_state_json(screenshot_path(name + ".json"));
  notify(fmt::format("wrote {}", screenshot_path(name + ".png")));
}

void Viewer::capture_frame_if_recording() {
  if (!recording_frames_) return;
  if (!prep_.options.screenshot_dir.empty()) fs::create_directories(prep_.options.screenshot_dir);
  ++frame_number_;
  write_file_atomic(screenshot_path(fmt::format("frame-{:06}.png", frame_number_)), framebuffer_png(fb_w_, fb_h_));
}

// The viewer's state beside a screenshot: what is on screen, for tests and tools that read pixels back.
void Viewer::write_state_json(const std::string& path) {
  const Scenario& s = scenario();
  const World& w = world();
  nlohmann::ordered_json j;
  j["mode"] = live_ ? "live" : "replay";
  j["time_s"] = w.time_s;
  j["step"] = w.step;
  j["playing"] = playing_.load();
  j["speed"] = speed_.load();
  j["edited"] = live_ && shown_.edits > 0;
  j["controller"] = s.controller;
  j["robots"] = s.robots.count;
  j["seed"] = s.seed;
  if (live_) {
    j["finished"] = shown_.finished;
    j["minutes_recorded"] = shown_.minutes.back().minute;
  } else {
    j["replay_frame"] = replay_frame_;
  }
  j["clusters"] = scene_.count.clusters;
  j["largest_cluster"] = scene_.count.largest;
  j["window"] = {fb_w_, fb_h_};
  // A world point (x, y) is at the pixel (x0_px + x px_per_m, y0_px - y px_per_m), y down from the top.
  j["view"] = {{"px_per_m", view_.px_per_m}, {"x0_px", view_.x_px(0.0)}, {"y0_px", view_.y_px(0.0)},
               {"viewport", {view_.viewport_x, view_.viewport_y, view_.viewport_w, view_.viewport_h}}};
  if (selected_ >= 0) {
    const Robot& r = w.robots[selected_];
    nlohmann::ordered_json sel;
    sel["robot"] = selected_;
    sel["x_m"] = r.x_m;
    sel["y_m"] = r.y_m;
    sel["theta_rad"] = r.theta_rad;
    sel["held_puck"] = r.held_puck;
    if (live_ && shown_.selected == selected_) {
      sel["behaviour"] = shown_.behaviour;
      sel["backup_steps_left"] = r.backup_steps_left;
      sel["goal_sector"] = shown_.goal_sector;
      sel["winner"] = shown_.winner;
      sel["obstacle_epitope"] = bits(shown_.obstacle_epitope);
      sel["goal_epitope"] = bits(shown_.goal_epitope);
      sel["antibody_concentration"] = shown_.antibody_concentration;
      sel["readings_time_s"] = w.controls[selected_].readings.time_s;
      sel["trace_row"] = shown_.history.last_row;
    }
    j["selected"] = std::move(sel);
  } else {
    j["selected"] = nullptr;
  }
  write_file_atomic(path, j.dump(2) + "\n");
}

void Viewer::handle_input() {
  ImGuiIO& io = ImGui::GetIO();
  if (!io.WantCaptureKeyboard) {
    for (int k = 0; k < io.InputQueueCharacters.Size; ++k) key(io.InputQueueCharacters[k]);
    if (ImGui::IsKeyPressed(GLFW_KEY_F1)) show_help_ = !show_help_;
    if (ImGui::IsKeyPressed(GLFW_KEY_ESCAPE)) {
      if (show_help_) show_help_ = false;
      else select(-1);
    }
    if (ImGui::IsKeyPressed(GLFW_KEY_TAB)) show_panel_ = !show_panel_;
    const double pan = 60.0 / view_.px_per_m;
    if (ImGui::IsKeyDown(GLFW_KEY_UP)) view_.centre_y_m += pan * 0.25;
    if (ImGui::IsKeyDown(GLFW_KEY_DOWN)) view_.centre_y_m -= pan * 0.25;
    if (live_) {
      if (ImGui::IsKeyDown(GLFW_KEY_LEFT)) view_.centre_x_m -= pan * 0.25;
      if (ImGui::IsKeyDown(GLFW_KEY_RIGHT)) view_.centre_x_m += pan * 0.25;
    } else {
      const bool shift = io.KeyShift;
      if (ImGui::IsKeyPressed(GLFW_KEY_LEFT)) shift ? step_by(2, -1) : step_by(0, -1);
      if (ImGui::IsKeyPressed(GLFW_KEY_RIGHT)) shift ? step_by(2, 1) : step_by(0, 1);
      if (ImGui::IsKeyPressed(GLFW_KEY_HOME)) set_replay_frame(0);
      if (ImGui::IsKeyPressed(GLFW_KEY_END)) set_replay_frame(prep_.recording->frames() - 1);
    }
    const double cx = view_.viewport_x + 0.5 * view_.viewport_w, cy = view_.viewport_y + 0.5 * view_.viewport_h;
    if (ImGui::IsKeyPressed(GLFW_KEY_PAGE_UP)) view_.zoom_at(1.25, cx, cy);
    if (ImGui::IsKeyPressed(GLFW_KEY_PAGE_DOWN)) view_.zoom_at(0.8, cx, cy);
  }

  // The mouse over the arena.
  const double mx = io.MousePos.x, my = io.MousePos.y;
  const bool over = !io.WantCaptureMouse && mx >= view_.viewport_x && mx < view_.viewport_x + view_.viewport_w &&
                    my >= view_.viewport_y && my < view_.viewport_y + view_.viewport_h;
  const double wx = view_.x_m(mx), wy = view_.y_m(my);
  if (over && io.MouseWheel != 0.0f) view_.zoom_at(std::pow(1.15, io.MouseWheel), mx, my);
  if (over && io.MouseClicked[0]) {
    const Scenario& s = scenario();
    const World& w = world();
    // A robot under the cursor (or within a few pixels of a tiny one) is selected; while paused it is dragged.
    int robot = robot_at(s, w, wx, wy);
    if (robot < 0 && s.robots.radius_m * view_.px_per_m < 6.0) {
      const double reach = 6.0 / view_.px_per_m;
      double best = reach;
      w.robot_grid.for_each_near(wx, wy, reach, [&](int i) {
        const double d = std::hypot(w.robots[i].x_m - wx, w.robots[i].y_m - wy);
        if (d < best) best = d, robot = i;
        return true;
      });
    }
    const int puck = robot < 0 ? floor_puck_at(w, wx, wy, std::max(s.pucks.radius_m, 4.0 / view_.px_per_m)) : -1;
    if (robot >= 0) {
      select(robot);
      if (live_ && !playing_) {
        drag_ = Drag::kRobot;
        drag_index_ = robot;
        drag_dx_m_ = w.robots[robot].x_m - wx;
        drag_dy_m_ = w.robots[robot].y_m - wy;
      }
    } else if (puck >= 0 && live_ && !playing_) {
      drag_ = Drag::kPuck;
      drag_index_ = puck;
      drag_dx_m_ = w.puck_x[puck] - wx;
      drag_dy_m_ = w.puck_y[puck] - wy;
    } else {
      if (puck >= 0 && live_ && playing_) notify("pause (space) to move things");
      drag_ = Drag::kPan;
    }
  }
  if (over && (io.MouseClicked[1] || io.MouseClicked[2])) drag_ = Drag::kPan;
  const bool held = io.MouseDown[0] || io.MouseDown[1] || io.MouseDown[2];
  if (!held) {
    drag_ = Drag::kNone;
    return;
  }
  if (io.MouseDelta.x == 0.0f && io.MouseDelta.y == 0.0f) return;
  if (drag_ == Drag::kPan) {
    view_.centre_x_m -= io.MouseDelta.x / view_.px_per_m;
    view_.centre_y_m += io.MouseDelta.y / view_.px_per_m;
  } else if (drag_ == Drag::kRobot || drag_ == Drag::kPuck) {
    const double x = wx + drag_dx_m_, y = wy + drag_dy_m_;
    // A place that is not allowed (a wall, another robot) keeps the thing where it last was.
    std::string why;
    with_run([&](LiveRun& run) {
      why = drag_ == Drag::kRobot ? run.robot_place_problem(drag_index_, x, y) : run.puck_place_problem(drag_index_, x, y);
      if (!why.empty()) return;
      if (drag_ == Drag::kRobot)
        run.move_robot(drag_index_, x, y);
      else
        run.move_puck(drag_index_, x, y);
    });
    if (!why.empty()) notify(why);
  }
}

void Viewer::key(unsigned int c) {
  auto faster = [&](int direction) {
    int k = 0;
    const int n = static_cast<int>(std::size(kSpeeds));
    while (k < n && kSpeeds[k] != speed_) ++k;
    if (k == n) k = 3;  // an odd --speed: from real time
    k = std::clamp(k + direction, 0, n - 1);
    speed_ = kSpeeds[k];
    notify(fmt::format("speed {}", speed_name(speed_)));
  };
  switch (c) {
    case ' ': playing_ = !playing_; break;
    case 's': step_by(0, 1); break;
    case 'd': if (live_) step_by(1, 1); break;
    case 'm': step_by(2, 1); break;
    case ',': if (!live_) step_by(0, -1); break;
    case '.': if (!live_) step_by(0, 1); break;
    case '<': if (!live_) step_by(2, -1); break;
    case '>': if (!live_) step_by(2, 1); break;
    case '+': case '=': faster(1); break;
    case '-': faster(-1); break;
    case '0': speed_ = 0.0; notify("speed max"); break;
    case '1': speed_ = 1.0; notify("speed x1 (real time)"); break;
    case 'r': case 'R':
    case 'c': case '[': case ']':
      if (live_) {
        const Scenario s = live_scenario_;
        std::string controller = s.controller;
        int robots = s.robots.count;
        std::uint64_t seed = s.seed;
        if (c == 'R') seed += 1;
        if (c == 'c') {
          const std::vector<std::string> names = controller_names();
          const auto at = std::find(names.begin(), names.end(), controller);
          controller = at == names.end() || at + 1 == names.end() ? names.front() : *(at + 1);
        }
        if (c == '[') robots = std::max(1, robots - 1);
        if (c == ']') robots += 1;
        try {
          new_run(with_changes(s, controller, robots, seed));
          seed_choice_ = seed;
          robots_choice_ = robots;
          notify(fmt::format("new run: {}, {} robots, seed {}", controller, robots, seed));
        } catch (const InputError& e) {
          notify(e.problems().front().line());
        }
      }
      break;
    case 'n': select(robot_count() == 0 ? -1 : (selected_ + 1) % robot_count()); break;
    case 'b': select(robot_count() == 0 ? -1 : (selected_ + robot_count() - 1) % robot_count()); break;
    case 't': trails_ = !trails_; break;
    case 'h': halos_ = !halos_; break;
    case 'g': show_plots_ = !show_plots_; break;
    case 'i': sensors_ = !sensors_; break;
    case 'f': fitted_ = false; break;
    case 'p': {
      const auto stamp = std::chrono::system_clock::now().time_since_epoch();
      pending_screenshot_ = fmt::format("stigmergy-{}", std::chrono::duration_cast<std::chrono::milliseconds>(stamp).count());
      break;
    }
    case 'v':
      recording_frames_ = !recording_frames_;
      notify(recording_frames_ ? fmt::format("recording frames into {}", screenshot_path("frame-NNNNNN.png"))
                               : fmt::format("stopped after frame {}", frame_number_));
      break;
    case '?': show_help_ = !show_help_; break;
    case 'q': quit_ = true; break;
    default: break;
  }
}

void Viewer::status_bar() {
  const Scenario& s = scenario();
  const World& w = world();
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(ImVec2(static_cast<float>(view_.viewport_w), kStatusHeightPx));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(8, 4));
  ImGui::Begin("##status", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoBringToFrontOnFocus);
  const int robots = static_cast<int>(w.robots.size());
  const int minute = static_cast<int>(std::floor(w.time_s / s.measure.record_period_s + 1e-9));
  ImGui::Text("%s%s, %d robot%s, seed %llu  -  minute %d: %d cluster%s, largest %d  -  t = %.2f s",
              live_ ? "" : "replay: ", controller_display_name(s.controller).c_str(), robots, robots == 1 ? "" : "s",
              static_cast<unsigned long long>(s.seed), minute, scene_.count.clusters,
              scene_.count.clusters == 1 ? "" : "s", scene_.count.largest, w.time_s);
  ImGui::SameLine();
  ImGui::TextColored(playing_ ? ImVec4(0.17f, 0.63f, 0.17f, 1) : ImVec4(0.5f, 0.5f, 0.5f, 1), "%s",
                     playing_ ? "playing" : "paused");
  if (live_ && shown_.edits > 0) {
    ImGui::SameLine();
    ImGui::TextColored(ImVec4(0.84f, 0.15f, 0.16f, 1), "EDITED");
  }
  if (recording_frames_) {
    ImGui::SameLine();
    ImGui::TextColored(ImVec4(0.84f, 0.15f, 0.16f, 1), "REC %d", frame_number_);
  }
  ImGui::End();
  ImGui::PopStyleVar();
}

void Viewer::panels() {
  ImGui::SetNextWindowPos(ImVec2(static_cast<float>(fb_w_) - kPanelWidthPx, 0));
  ImGui::SetNextWindowSize(ImVec2(kPanelWidthPx, static_cast<float>(fb_h_)));
  ImGui::Begin("stigmergy view", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                   ImGuiWindowFlags_NoSavedSettings);
  // The plots keep the panel's foot; the rest scrolls above them.
  const float plots_h = show_plots_ ? 185.0f : 0.0f;
  const float message_h = !message_.empty() && clock_s_ < message_until_ ? 2.0f * ImGui::GetTextLineHeightWithSpacing() : 0.0f;
  ImGui::BeginChild("##scroll", ImVec2(0.0f, -(plots_h + message_h)));
  panel_run();
  panel_robot();
  ImGui::EndChild();
  if (message_h > 0.0f) {
    ImGui::Separator();
    ImGui::TextWrapped("%s", message_.c_str());
  }
  if (show_plots_) panel_plots();
  ImGui::End();
}

void Viewer::panel_run() {
  if (!ImGui::CollapsingHeader("Run", ImGuiTreeNodeFlags_DefaultOpen)) return;
  const Scenario& s = scenario();
  const World& w = world();
  if (ImGui::Button(playing_ ? "Pause" : "Play")) playing_ = !playing_;
  ImGui::SameLine();
  if (live_) {
    if (ImGui::Button("Step")) step_by(0, 1);
    ImGui::SameLine();
    if (ImGui::Button("Decision")) step_by(1, 1);
    ImGui::SameLine();
    if (ImGui::Button("Minute")) step_by(2, 1);
  } else {
    if (ImGui::Button("< Frame")) step_by(0, -1);
    ImGui::SameLine();
    if (ImGui::Button("Frame >")) step_by(0, 1);
    ImGui::SameLine();
    if (ImGui::Button("Minute >")) step_by(2, 1);
  }
  int speed_index = 0;
  while (speed_index < static_cast<int>(std::size(kSpeeds)) - 1 && kSpeeds[speed_index] != speed_) ++speed_index;
  const std::string speed_label = speed_name(kSpeeds[speed_index]);
  if (ImGui::SliderInt("speed", &speed_index, 0, static_cast<int>(std::size(kSpeeds)) - 1, speed_label.c_str()))
    speed_ = kSpeeds[speed_index];
  ImGui::Text("achieved: x%.2f real time, %.1f frames/s", rtf_, fps_);
  ImGui::Text("t = %.2f s, step %lld, minute %.0f", w.time_s, static_cast<long long>(w.step),
              std::floor(w.time_s / s.measure.record_period_s + 1e-9));
  if (live_) {
    if (shown_.finished)
      ImGui::TextColored(ImVec4(0.17f, 0.63f, 0.17f, 1), "%s",
                         shown_.single_cluster_minute
                             ? fmt::format("one cluster at minute {}", *shown_.single_cluster_minute).c_str()
                             : "the minute cap is reached");
    if (shown_.edits > 0)
      ImGui::TextColored(ImVec4(0.84f, 0.15f, 0.16f, 1), "EDITED: %zu edit%s since minute %d", shown_.edits,
                         shown_.edits == 1 ? "" : "s", static_cast<int>(shown_.first_edit_s / 60.0));
  }
  if (live_ && ImGui::TreeNode("New run (r, R, c, [ ])")) {
    const std::vector<std::string> names = controller_names();
    std::vector<const char*> items;
    for (const std::string& n : names) items.push_back(n.c_str());
    controller_choice_ = std::clamp(controller_choice_, 0, static_cast<int>(items.size()) - 1);
    ImGui::Combo("controller", &controller_choice_, items.data(), static_cast<int>(items.size()));
    ImGui::InputInt("robots", &robots_choice_);
    ImGui::InputScalar("seed", ImGuiDataType_U64, &seed_choice_);
    auto start = [&](std::uint64_t seed) {
      try {
        new_run(with_changes(live_scenario_, names[controller_choice_], robots_choice_, seed));
        seed_choice_ = seed;
        notify(fmt::format("new run: {}, {} robots, seed {}", names[controller_choice_], robots_choice_, seed));
      } catch (const InputError& e) {
        notify(e.problems().front().line());
      }
    };
    if (ImGui::Button("Reset (r: same seed)")) start(live_scenario_.seed);
    ImGui::SameLine();
    if (ImGui::Button("New seed (R)")) start(live_scenario_.seed + 1);
    ImGui::SameLine();
    if (ImGui::Button("Start")) start(seed_choice_);
    ImGui::TreePop();
  }
  if (!live_) {
    const Recording& rec = *prep_.recording;
    float t = static_cast<float>(rec.frame_time_s(replay_frame_));
    if (ImGui::SliderFloat("time (s)", &t, static_cast<float>(rec.frame_time_s(0)), static_cast<float>(rec.end_s()),
                           "%.1f"))
      set_replay_frame(rec.frame_at(t));
    ImGui::Text("frame %d of %d, every %g s; %s", replay_frame_ + 1, rec.frames(), rec.period_s(), rec.dir().c_str());
  }
  ImGui::Separator();
  ImGui::Checkbox("trails", &trails_);
  ImGui::SameLine();
  ImGui::Checkbox("halos", &halos_);
  ImGui::SameLine();
  ImGui::Checkbox("sectors", &sensors_);
  if (ImGui::Button("Screenshot (P)")) key('p');
  ImGui::SameLine();
  if (ImGui::Button(recording_frames_ ? "Stop frames (V)" : "Record frames (V)")) key('v');
  ImGui::SameLine();
  if (ImGui::Button("Help (F1)")) show_help_ = !show_help_;
}

void Viewer::panel_robot() {
  if (selected_ < 0) {
    if (ImGui::CollapsingHeader("Robot", ImGuiTreeNodeFlags_DefaultOpen)) ImGui::TextDisabled("click a robot (or n)");
    return;
  }
  const Scenario& s = scenario();
  const World& w = world();
  const Robot& r = w.robots[selected_];
  const std::string title = fmt::format("Robot {} (index {})###robot", selected_ + 1, selected_);
  if (!ImGui::CollapsingHeader(title.c_str(), ImGuiTreeNodeFlags_DefaultOpen)) return;
  ImGui::Text("pose  x %.4f m  y %.4f m  heading %.1f deg", r.x_m, r.y_m, r.theta_rad * kRadToDeg);
  if (live_) {
    ImGui::Text("speed v %.4f m/s  omega %.3f rad/s", r.v_mps, r.omega_radps);
  } else if (replay_frame_ > 0) {
    const Pose b = prep_.recording->robot_pose(replay_frame_ - 1, selected_);
    const double dt = prep_.recording->frame_time_s(replay_frame_) - prep_.recording->frame_time_s(replay_frame_ - 1);
    ImGui::Text("speed %.4f m/s (over the last frame)", std::hypot(r.x_m - b.x_m, r.y_m - b.y_m) / dt);
  }
  if (r.held_puck >= 0)
    ImGui::Text("holds puck %d", r.held_puck);
  else
    ImGui::Text("holds no puck");
  if (!live_) {
    const auto O = obstacle_detectors(s, w, selected_);
    const auto D = concentration_detectors(s, w, selected_);
    ImGui::Text("IR bits (now)  %d%d%d%d%d", O[0], O[1], O[2], O[3], O[4]);
    ImGui::Text("D_i (now)      %.3f %.3f %.3f %.3f %.3f", D[0], D[1], D[2], D[3], D[4]);
    return;
  }
  const Readings& in = w.controls[selected_].readings;
  if (shown_.selected != selected_) return;  // the simulation thread has not copied this robot's state yet
  ImGui::Text("last decision at t = %.2f s:", in.time_s);
  ImGui::Text("IR bits O1..O5");
  for (int k = 0; k < kSectors; ++k) {
    ImGui::SameLine();
    ImGui::TextColored(in.obstacle[k] ? ImVec4(0.84f, 0.15f, 0.16f, 1) : ImVec4(0.27f, 0.51f, 0.71f, 1), "%d",
                       in.obstacle[k] ? 1 : 0);
  }
  for (int k = 0; k < kSectors; ++k) {
    const std::string label = fmt::format("S{}{}  D={:.3f}  N={}", k + 1, k + 1 == shown_.goal_sector ? " goal" : "",
                                          in.concentration[k], std::lround(in.concentration[k] * s.pucks.count));
    ImGui::ProgressBar(static_cast<float>(in.concentration[k]), ImVec2(-1, 0), label.c_str());
  }
  ImGui::Text("goal sector %s   microswitch: %s%s",
              shown_.goal_sector ? fmt::format("S{}", shown_.goal_sector).c_str() : "none", in.holding ? "holding" : "open",
              shown_.touching ? ", touching another puck" : "");
  if (r.backup_steps_left > 0)
    ImGui::TextColored(ImVec4(0.84f, 0.15f, 0.16f, 1), "Rule 2: backing up, %.2f s left",
                       r.backup_steps_left * s.motion.dt_s);
  else
    ImGui::Text("behaviour: %s", shown_.behaviour.c_str());
  if (!shown_.antibody_concentration.empty()) panel_network(selected_);
}

void Viewer::panel_network(int) {
  const Scenario& s = scenario();
  const Shown& st = shown_;
  ImGui::Separator();
  const int n = static_cast<int>(st.antibody_concentration.size());
  const std::string winner =
      st.winner > 0 ? fmt::format("{} ({})", st.winner, to_string(s.network.antibodies[st.winner - 1].action)) : "none";
  ImGui::Text("immune network: winner %s", winner.c_str());
  ImGui::Text("epitopes: obstacle %s  goal %s", bits(st.obstacle_epitope).c_str(), bits(st.goal_epitope).c_str());
  for (int i = 0; i < n; ++i) {
    const Antibody& ab = s.network.antibodies[i];
    const std::string label = fmt::format("{:2} {:8} {} a={:.3f} A={:.3f}", i + 1, to_string(ab.action), ab.paratope,
                                          st.antibody_concentration[i], st.antibody_level[i]);
    const bool won = i + 1 == st.winner;
    if (won) ImGui::PushStyleColor(ImGuiCol_PlotHistogram, ImVec4(0.84f, 0.15f, 0.16f, 1));
    ImGui::ProgressBar(static_cast<float>(st.antibody_concentration[i]), ImVec2(-1, 0), label.c_str());
    if (won) ImGui::PopStyleColor();
  }
  // The last minute of a_i, one line per antibody, the winner's thickest.
  const NetworkHistory& h = shown_.history;
  const ImVec2 size(ImGui::GetContentRegionAvail().x, 90.0f);
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(p0, ImVec2(p0.x + size.x, p0.y + size.y), IM_COL32(250, 250, 250, 255));
  dl->AddRect(p0, ImVec2(p0.x + size.x, p0.y + size.y), IM_COL32(160, 160, 160, 255));
  const double now = world().time_s;
  const std::size_t k = h.time_s.size();
  if (k >= 2 && h.antibodies == n) {
    for (int i = 0; i < n; ++i) {
      std::vector<ImVec2> pts;
      pts.reserve(k);
      for (std::size_t t = 0; t < k; ++t) {
        const float x = p0.x + size.x * static_cast<float>(1.0 - (now - h.time_s[t]) / 60.0);
        const float y = p0.y + size.y * (1.0f - static_cast<float>(h.concentration[t * n + i]));
        pts.emplace_back(x, y);
      }
      dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), antibody_colour(i), 0,
                      i + 1 == st.winner ? 2.5f : 1.0f);
    }
  }
  ImGui::Dummy(size);
  for (int i = 0; i < n; ++i) {
    if (i > 0) ImGui::SameLine(0.0f, 4.0f);
    ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(antibody_colour(i)), "%d", i + 1);
  }
  ImGui::TextDisabled("a_i over the last minute (right: now)");
  ImGui::TextDisabled("--trace row:");
  ImGui::PushTextWrapPos(0.0f);
  ImGui::TextUnformatted(h.last_row.empty() ? "(no update yet)" : h.last_row.c_str());
  ImGui::PopTextWrapPos();
}

// The curves of minutes.csv so far, at the panel's foot.
void Viewer::panel_plots() {
  ImGui::Separator();
  ImGui::Text("Clusters against minutes (g)");
  std::vector<float> clusters, largest;
  const std::vector<MinuteRecord>& minutes = live_ ? shown_.minutes : prep_.recording->minutes();
  const double now_min = world().time_s / scenario().measure.record_period_s + 1e-9;
  for (const MinuteRecord& m : minutes) {
    if (m.minute > now_min) break;
    clusters.push_back(static_cast<float>(m.clusters));
    largest.push_back(static_cast<float>(m.largest_cluster));
  }
  const float top = static_cast<float>(scenario().pucks.count);
  const std::string c = clusters.empty() ? "" : fmt::format("clusters: {}", clusters.back());
  const std::string l = largest.empty() ? "" : fmt::format("largest: {}", largest.back());
  ImGui::PlotLines("##clusters", clusters.data(), static_cast<int>(clusters.size()), 0, c.c_str(), 0.0f, top,
                   ImVec2(ImGui::GetContentRegionAvail().x, 62));
  ImGui::PlotLines("##largest", largest.data(), static_cast<int>(largest.size()), 0, l.c_str(), 0.0f, top,
                   ImVec2(ImGui::GetContentRegionAvail().x, 62));
  ImGui::TextDisabled("a point per recorded minute, 0 to %d", scenario().pucks.count);
}

void Viewer::labels() {
  const Scenario& s = scenario();
  const World& w = world();
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  const ImVec2 clip0(static_cast<float>(view_.viewport_x), static_cast<float>(view_.viewport_y));
  const ImVec2 clip1(static_cast<float>(view_.viewport_x + view_.viewport_w),
                     static_cast<float>(view_.viewport_y + view_.viewport_h));
  dl->PushClipRect(clip0, clip1, true);
  auto visible = [&](double x, double y) { return x >= clip0.x && x < clip1.x && y >= clip0.y && y < clip1.y; };
  // Robot numbers behind the centre, once robots are big enough to carry them (as the snapshots number them).
  const double R_px = s.robots.radius_m * view_.px_per_m;
  if (R_px >= 9.0) {
    int shown = 0;
    for (int i = 0; i < static_cast<int>(w.robots.size()) && shown < 3000; ++i) {
      const Robot& r = w.robots[i];
      const double x = view_.x_px(r.x_m - kNumberBehind * s.robots.radius_m * r.cos_theta);
      const double y = view_.y_px(r.y_m - kNumberBehind * s.robots.radius_m * r.sin_theta);
      if (!visible(x, y)) continue;
      const std::string text = fmt::format("{}", i + 1);
      const ImVec2 size = ImGui::CalcTextSize(text.c_str());
      dl->AddText(ImVec2(static_cast<float>(x) - 0.5f * size.x, static_cast<float>(y) - 0.5f * size.y),
                  im_colour(kRobotOutline), text.c_str());
      ++shown;
    }
  }
  // A stack's count beside its top coin.
  if (s.pucks.radius_m * view_.px_per_m >= 5.0) {
    int shown = 0;
    for (const StackLabel& st : scene_.stacks) {
      if (shown >= 2000) break;
      const double lift = kStackLiftPx * (st.count - 1);
      const double x = view_.x_px(w.puck_x[st.top] + kStackLabelOffset * s.pucks.radius_m) + lift;
      const double y = view_.y_px(w.puck_y[st.top] + kStackLabelOffset * s.pucks.radius_m) - lift;
      if (!visible(x, y)) continue;
      dl->AddText(ImVec2(static_cast<float>(x), static_cast<float>(y) - 7.0f), im_colour(kInk),
                  fmt::format("x{}", st.count).c_str());
      ++shown;
    }
  }
  // The selected robot's N_i, just outside its IR reach on each sector's centre line.
  if (sensors_ && selected_ >= 0) {
    const Robot& r = w.robots[selected_];
    const std::array<double, kSectors> D =
        live_ ? w.controls[selected_].readings.concentration : concentration_detectors(s, w, selected_);
    const double label_r = w.derived.ir_reach_m + kConcentrationLabelBeyondM;
    for (int k = 0; k < kSectors; ++k) {
      const double c = r.theta_rad + s.sensors.sector_centres_deg[k] * std::numbers::pi / 180.0;
      const double x = r.x_m + label_r * std::cos(c), y = r.y_m + label_r * std::sin(c);
      if (x < 0.0 || y < 0.0 || x > s.arena.width_m || y > s.arena.height_m) continue;
      const std::string text = fmt::format("{}", std::lround(D[k] * s.pucks.count));
      const ImVec2 size = ImGui::CalcTextSize(text.c_str());
      dl->AddText(ImVec2(static_cast<float>(view_.x_px(x)) - 0.5f * size.x, static_cast<float>(view_.y_px(y)) - 0.5f * size.y),
                  im_colour(kConcentrationLabel), text.c_str());
    }
  }
  dl->PopClipRect();
}

void Viewer::help_overlay() {
  ImGui::SetNextWindowPos(ImVec2(static_cast<float>(view_.viewport_x + 0.5 * view_.viewport_w),
                                 static_cast<float>(view_.viewport_y + 0.5 * view_.viewport_h)),
                          ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowBgAlpha(0.94f);
  ImGui::Begin("Keys (F1 or ? to close)", &show_help_,
               ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoCollapse);
  static const char* const kKeys[][2] = {
      {"space", "play / pause"},
      {"s", "one physics step (replay: one frame)"},
      {"d", "one decision (to the next decision time)"},
      {"m", "one minute (to the next record)"},
      {", .  < >  left right, shift+left right", "replay: a frame back / on, a minute back / on"},
      {"home end", "replay: the start / the end"},
      {"+ -", "faster / slower (x0.1 ... x1000, max)"},
      {"1  0", "real time / as fast as it goes"},
      {"r  R", "reset with the same seed / the next seed"},
      {"c", "next controller (a new run)"},
      {"[ ]", "one robot fewer / more (a new run)"},
      {"click", "select a robot; while paused, drag a robot or a puck"},
      {"drag empty floor, right drag", "pan"},
      {"wheel, page up / down", "zoom"},
      {"arrows", "pan (live)"},
      {"f", "fit the arena"},
      {"n  b  esc", "next / previous robot / none"},
      {"t  h  i", "trails / halos / sectors of the selected robot"},
      {"g", "the plots of clusters and largest cluster"},
      {"p", "screenshot (PNG and JSON into --screenshot-dir)"},
      {"v", "start / stop a numbered frame sequence"},
      {"tab", "hide / show the panel"},
      {"F1  ?", "this help"},
      {"q", "quit (writes --out)"},
  };
  if (ImGui::BeginTable("keys", 2, ImGuiTableFlags_RowBg)) {
    for (const auto& row : kKeys) {
      ImGui::TableNextRow();
      ImGui::TableSetColumnIndex(0);
      ImGui::TextUnformatted(row[0]);
      ImGui::TableSetColumnIndex(1);
      ImGui::TextUnformatted(row[1]);
    }
    ImGui::EndTable();
  }
  ImGui::End();
}

}  // namespace stigmergy::view
