// `stigmergy view` in its scripted, headless mode, under an Xvfb of the test's own with Mesa's software OpenGL:
// the pixels at the robots' and pucks' positions (computed here from a world stepped in process) have their
// colours, the inspector shows the selected immune robot's winner, one decision is one decision period, an
// unedited viewed run writes `stigmergy run`'s files, an edited one says so, and a replay shows the recorded
// poses at a chosen time.
#include <array>
#include <cmath>
#include <filesystem>
#include <functional>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "png_pixels.hpp"
#include "render/csv.hpp"
#include "stigmergy/clusters.hpp"
#include "stigmergy/render.hpp"
#include "view/model/live_run.hpp"
#include "view/model/recording.hpp"
#include "view/model/scene.hpp"
#include "xvfb.hpp"

#ifdef STIGMERGY_VIEW_BINARY

namespace stigmergy {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;
using testing::Png;
using testing::str;
using testing::read_file;
using testing::run_cli;
using testing::write_file;

// Where the viewer put a world point, from the state it wrote beside the screenshot.
struct Placement {
  double ppm = 0.0, x0 = 0.0, y0 = 0.0;
  explicit Placement(const nlohmann::json& state)
      : ppm(state["view"]["px_per_m"]), x0(state["view"]["x0_px"]), y0(state["view"]["y0_px"]) {}
  double x(double x_m) const { return x0 + x_m * ppm; }
  double y(double y_m) const { return y0 - y_m * ppm; }
};

// A picture's pixel at an arena point: the viewer's screenshot placed by the state beside it, or a snapshot.
using PixelAt = std::function<Rgb(double x_m, double y_m)>;
PixelAt viewer_pixels(const Png& png, const nlohmann::json& state) {
  return [&png, at = Placement(state)](double x_m, double y_m) { return png.at(at.x(x_m), at.y(y_m)); };
}
PixelAt snapshot_pixels(const Png& png, const SnapshotFrame& f) {
  return [&png, f](double x_m, double y_m) { return png.at(f.x_px(x_m), f.y_px(y_m)); };
}

// Every robot's centre has the body's colour; every floor puck that nothing covers (no robot or gripper over
// it, no other puck on it) its cluster's colour, and a held puck the singletons' grey. Returns how many pucks
// were checked.
int expect_world_pixels(const PixelAt& at, double px_per_m, const Scenario& s, const World& w) {
  view::PuckScene scene;
  view::build_puck_scene(s, w, scene);
  for (std::size_t i = 0; i < w.robots.size(); ++i)
    EXPECT_EQ(at(w.robots[i].x_m, w.robots[i].y_m), kRobotColour)
        << "robot " << i << " at " << w.robots[i].x_m << ", " << w.robots[i].y_m << " m";
  int checked = 0;
  const double covered = s.robots.radius_m + 2.0 * s.pucks.radius_m + 6.0 / px_per_m;
  for (int p = 0; p < s.pucks.count; ++p) {
    bool hidden = false;
    for (const Robot& r : w.robots) hidden = hidden || std::hypot(r.x_m - w.puck_x[p], r.y_m - w.puck_y[p]) < covered;
    if (w.puck_holder[p] == kFloor) {
      for (int q = 0; q < s.pucks.count; ++q)
        hidden = hidden || (q != p && std::hypot(w.puck_x[q] - w.puck_x[p], w.puck_y[q] - w.puck_y[p]) <
                                          1.1 * s.pucks.radius_m + 3.0 / px_per_m);
      if (hidden) continue;
      EXPECT_EQ(str(at(w.puck_x[p], w.puck_y[p])), str(cluster_colour(scene.colour[p])))
          << "puck " << p << " (colour index " << scene.colour[p] << ")";
      ++checked;
    } else {
      EXPECT_EQ(str(at(w.puck_x[p], w.puck_y[p])), str(kSingletonColour)) << "held puck " << p;
    }
  }
  return checked;
}

class ViewWindow : public testing::CliTest {
 protected:
  static void SetUpTestSuite() { xvfb_ = new testing::Xvfb; }
  static void TearDownTestSuite() {
    delete xvfb_;
    xvfb_ = nullptr;
  }
  void SetUp() override {
    CliTest::SetUp();
    ASSERT_TRUE(xvfb_->ok()) << xvfb_->error();
  }

  // `stigmergy view ARGS --script (the text) --screenshot-dir shots` on the test's display.
  CliResult view(std::vector<std::string> args, const std::string& script) {
    write_file(scratch_ / "script.txt", script);
    args.insert(args.begin(), "view");
    for (const std::string& a : {std::string("--script"), (scratch_ / "script.txt").string(),
                                 std::string("--screenshot-dir"), (scratch_ / "shots").string()})
      args.push_back(a);
    return run_cli(args, scratch_, on_display());
  }
  // The viewer on the test's display. Under AddressSanitizer without leak detection: Mesa's software OpenGL,
  // which libGL loads and unloads at run time, leaves ~100 bytes that LeakSanitizer can only attribute to an
  // "<unknown module>", so no suppression can name them. Memory errors and undefined behaviour are still
  // caught, and the viewer's model is leak-checked in process (view_model_test.cpp).
  static std::string on_display() {
    return "env DISPLAY=" + xvfb_->display() + " ASAN_OPTIONS=\"${ASAN_OPTIONS:-}:detect_leaks=0\"";
  }
  nlohmann::json state(const std::string& name) {
    return nlohmann::json::parse(read_file(scratch_ / "shots" / (name + ".json")));
  }
  fs::path shot(const std::string& name) { return scratch_ / "shots" / (name + ".png"); }

  // `stigmergy run --controller C --seed S --max-minutes M --no-figures --out DIR`.
  ::testing::AssertionResult ran_into(const fs::path& dir, const std::string& controller, int seed, int minutes) {
    const CliResult r = run_cli({"run", "--controller", controller, "--seed", std::to_string(seed), "--max-minutes",
                                 std::to_string(minutes), "--no-figures", "--out", dir.string()},
                                scratch_);
    if (r.status == 0) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "stigmergy run: exit " << r.status << ": " << r.err;
  }

  static testing::Xvfb* xvfb_;
};

testing::Xvfb* ViewWindow::xvfb_ = nullptr;

Scenario paper(const std::string& controller, std::uint64_t seed, int max_minutes = 1440) {
  Scenario s = paper_scenario();
  s.controller = controller;
  s.seed = seed;
  s.measure.max_minutes = max_minutes;
  return s;
}

TEST_F(ViewWindow, RobotsAndPucksHaveTheirColoursWhereTheWorldPutsThem) {
  const CliResult r = view({"--controller", "rules", "--seed", "3"}, "step 1500\nscreenshot a\nstep 2345\nscreenshot b\n");
  ASSERT_EQ(r.status, 0) << r.err;
  view::LiveRun live(paper("rules", 3), false, 0);
  for (const char* name : {"a", "b"}) {
    live.advance_steps(std::string(name) == "a" ? 1500 : 2345);
    const nlohmann::json st = state(name);
    EXPECT_EQ(st["step"], live.world().step);
    const Png png(shot(name));
    ASSERT_TRUE(png.ok());
    EXPECT_EQ(png.width(), 1280);
    EXPECT_EQ(png.height(), 800);
    EXPECT_GE(expect_world_pixels(viewer_pixels(png, st), Placement(st).ppm, live.scenario(), live.world()), 25)
        << name;
    EXPECT_EQ(st["clusters"], count_clusters(live.scenario(), live.world()).clusters);
    // The walls around the floor, as in the snapshots.
    const Placement at(st);
    EXPECT_EQ(str(png.at(at.x(0.0) - 2.0, at.y(0.45))), str(Rgb{47, 47, 47}));
    EXPECT_EQ(str(png.at(at.x(0.45), at.y(0.9) - 2.0)), str(Rgb{47, 47, 47}));
  }
}

// The viewer and the snapshots take their colours from one place, the scene style (stigmergy/scene_style.hpp):
// the same world drawn by both has at every robot, puck, wall and some bare floor the same pixel, the palette's.
TEST_F(ViewWindow, DrawsWithTheSnapshotsSceneStyle) {
  const CliResult r = view({"--controller", "rules", "--seed", "3"}, "step 1500\nscreenshot a\n");
  ASSERT_EQ(r.status, 0) << r.err;
  view::LiveRun live(paper("rules", 3), false, 0);
  std::vector<std::array<double, 2>> path;  // where the viewer's trails go
  for (int k = 0; k < 1500; ++k) {
    live.advance_steps(1);
    for (const Robot& robot : live.world().robots) path.push_back({robot.x_m, robot.y_m});
  }
  const Scenario& s = live.scenario();
  const World& w = live.world();
  const Png viewed(shot("a"));
  const nlohmann::json st = state("a");
  const SnapshotFrame frame = snapshot_frame(s);
  const Png snapped(render_snapshot(s, w, 0, ImageFormat::kPng));
  ASSERT_TRUE(viewed.ok() && snapped.ok());
  const PixelAt in_view = viewer_pixels(viewed, st), in_snapshot = snapshot_pixels(snapped, frame);
  EXPECT_GE(expect_world_pixels(in_view, Placement(st).ppm, s, w), 25);
  EXPECT_GE(expect_world_pixels(in_snapshot, frame.px_per_m, s, w), 25);
  // The walls, two pixels outside the floor, in both.
  const double two_view_px = 2.0 / Placement(st).ppm, two_snapshot_px = 2.0 / frame.px_per_m;
  EXPECT_EQ(str(in_view(-two_view_px, 0.45)), str(kWallColour));
  EXPECT_EQ(str(in_snapshot(-two_snapshot_px, 0.45)), str(kWallColour));
  EXPECT_EQ(str(in_view(0.45, s.arena.height_m + two_view_px)), str(kWallColour));
  EXPECT_EQ(str(in_snapshot(0.45, s.arena.height_m + two_snapshot_px)), str(kWallColour));
  // Bare floor: the first point of a grid away from every puck's halo and every robot's path.
  const double clear_of_pucks = 0.5 * s.measure.cluster_distance_m + s.pucks.radius_m + 0.01;
  const double clear_of_paths = s.robots.radius_m + 0.05;
  int floor_points = 0;
  for (double x = 0.05; x < s.arena.width_m && floor_points < 3; x += 0.05)
    for (double y = 0.05; y < s.arena.height_m && floor_points < 3; y += 0.05) {
      bool clear = true;
      for (int p = 0; p < s.pucks.count; ++p)
        clear = clear && std::hypot(w.puck_x[p] - x, w.puck_y[p] - y) > clear_of_pucks;
      for (const auto& [px, py] : path) clear = clear && std::hypot(px - x, py - y) > clear_of_paths;
      if (!clear) continue;
      EXPECT_EQ(str(in_view(x, y)), str(kFloorColour)) << x << ", " << y;
      EXPECT_EQ(str(in_snapshot(x, y)), str(kFloorColour)) << x << ", " << y;
      ++floor_points;
    }
  EXPECT_EQ(floor_points, 3);
}

TEST_F(ViewWindow, TheSelectedImmuneRobotShowsItsWinner) {
  const CliResult r = view({"--controller", "immune", "--seed", "5"}, "select 1\ndecide 40\nscreenshot w\n");
  ASSERT_EQ(r.status, 0) << r.err;
  view::LiveRun live(paper("immune", 5), false, 0);
  live.follow_network(1);
  live.advance_decisions(40);
  const ControllerState expected = live.world().controls[1].controller->state();
  const nlohmann::json sel = state("w")["selected"];
  ASSERT_TRUE(sel.is_object());
  EXPECT_EQ(sel["robot"], 1);
  EXPECT_GE(expected.winner, 1);
  EXPECT_EQ(sel["winner"], expected.winner);
  EXPECT_EQ(sel["behaviour"], std::string(expected.behaviour));
  EXPECT_EQ(sel["goal_sector"], expected.goal_sector);
  EXPECT_EQ(sel["trace_row"], live.network_history().last_row);
  EXPECT_EQ(sel["antibody_concentration"].get<std::vector<double>>(),
            std::vector<double>(expected.antibody_concentration.begin(), expected.antibody_concentration.end()));
  EXPECT_DOUBLE_EQ(sel["readings_time_s"].get<double>(), live.world().controls[1].readings.time_s);
  // The selected robot is ringed in orange, its centre keeps the body's colour.
  const Png png(shot("w"));
  const Placement at(state("w"));
  const Robot& robot = live.world().robots[1];
  EXPECT_EQ(png.at(at.x(robot.x_m), at.y(robot.y_m)), kRobotColour);
  // The ring: 3 px wide, 5 px outside the body (arena_renderer.cpp).
  const double ring = paper_scenario().robots.radius_m * at.ppm + 5.0 - 1.5;
  EXPECT_EQ(str(png.at(at.x(robot.x_m) + ring, at.y(robot.y_m))), str(Rgb{255, 140, 0}));
}

TEST_F(ViewWindow, RecordsANumberedFrameSequence) {
  const CliResult r = view({"--seed", "3"}, "record start\nplay\nwait 4\nrecord stop\nwait 3\n");
  ASSERT_EQ(r.status, 0) << r.err;
  int frames = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(scratch_ / "shots")) {
    const std::string name = e.path().filename().string();
    EXPECT_EQ(name.rfind("frame-", 0), 0u) << name;
    ++frames;
  }
  EXPECT_EQ(frames, 5);  // the frame of `record start`, the four waited, none after `record stop`
  const Png first(scratch_ / "shots" / "frame-000001.png"), last(scratch_ / "shots" / "frame-000005.png");
  ASSERT_TRUE(first.ok());
  ASSERT_TRUE(last.ok());
  EXPECT_EQ(first.width(), 1280);
}

TEST_F(ViewWindow, OneDecisionIsOneDecisionPeriod) {
  const CliResult r = view({"--controller", "immune", "--seed", "2"},
                           "step 3\nscreenshot a\ndecide 1\nscreenshot b\ndecide\nscreenshot c\ndecide 5\nscreenshot d\n");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(state("a")["step"], 3);
  EXPECT_EQ(state("b")["step"], 10);
  EXPECT_EQ(state("c")["step"], 20);
  EXPECT_EQ(state("d")["step"], 70);
  EXPECT_NEAR(state("c")["time_s"].get<double>() - state("b")["time_s"].get<double>(), 0.1, 1e-12);
  EXPECT_NEAR(state("d")["time_s"].get<double>() - state("c")["time_s"].get<double>(), 0.5, 1e-12);
}

TEST_F(ViewWindow, AnUneditedViewedRunWritesTheFilesOfStigmergyRun) {
  const fs::path ran = scratch_ / "ran", viewed = scratch_ / "viewed";
  ASSERT_TRUE(ran_into(ran, "immune", 6, 3));
  // Played at x50 for a while (uneven steps per frame), paused, stepped: the same run all the same.
  const CliResult b = view({"--controller", "immune", "--seed", "6", "--max-minutes", "3", "--out", viewed.string()},
                           "speed 50\nplay\nwait 100\npause\nstep 77\ndecide 3\nminute 10\n");
  ASSERT_EQ(b.status, 0) << b.err;
  for (const char* file : {"minutes.csv", "pucks.csv", "robots.csv", "trajectory.csv", "puck_events.csv"})
    EXPECT_EQ(read_file(viewed / file), read_file(ran / file)) << file;
  const nlohmann::json run_json = nlohmann::json::parse(read_file(viewed / "run.json"));
  EXPECT_EQ(run_json["edited"], false);
  EXPECT_EQ(run_json["written_by"], "stigmergy view");
  EXPECT_EQ(run_json["steps"], nlohmann::json::parse(read_file(ran / "run.json"))["steps"]);
}

// Interactively the simulation runs in a thread of its own, paced by the real clock: as fast as it goes, it
// still records run's minutes, whatever the frames did meanwhile.
TEST_F(ViewWindow, TheSimulationThreadRecordsTheSameRun) {
  const fs::path ran = scratch_ / "ran", viewed = scratch_ / "viewed";
  ASSERT_TRUE(ran_into(ran, "rules", 9, 2));
  const CliResult b = run_cli({"view", "--controller", "rules", "--seed", "9", "--max-minutes", "2", "--speed", "0",
                               "--quit-after", "4", "--stats", "--out", viewed.string()},
                              scratch_, on_display());
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_NE(b.out.find("frames="), std::string::npos) << b.out;
  const nlohmann::json j = nlohmann::json::parse(read_file(viewed / "run.json"));
  ASSERT_EQ(j["finished"], true) << "the run did not reach its cap in 4 s";
  for (const char* file : {"minutes.csv", "pucks.csv", "robots.csv", "trajectory.csv", "puck_events.csv"})
    EXPECT_EQ(read_file(viewed / file), read_file(ran / file)) << file;
}

TEST_F(ViewWindow, AnEditedRunSaysSoInEverythingItWrites) {
  view::LiveRun live(paper("rules", 8, 2), false, 0);
  live.advance_steps(200);
  double x = 0.0, y = 0.0;
  for (double cx = 0.2; cx < 0.8 && x == 0.0; cx += 0.1)
    if (live.robot_place_problem(0, cx, 0.5).empty()) x = cx, y = 0.5;
  ASSERT_NE(x, 0.0);
  const fs::path out = scratch_ / "edited";
  const CliResult r = view({"--controller", "rules", "--seed", "8", "--max-minutes", "2", "--out", out.string()},
                           fmt::format("step 200\ndrag robot 0 {} {}\ndrag puck 3 0.12 0.13\nscreenshot e\nminute 2\n",
                                       x, y));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(state("e")["edited"], true);
  live.move_robot(0, x, y);
  const Png png(shot("e"));
  const Placement at(state("e"));
  EXPECT_EQ(png.at(at.x(x), at.y(y)), kRobotColour);
  const nlohmann::json j = nlohmann::json::parse(read_file(out / "run.json"));
  EXPECT_EQ(j["edited"], true);
  ASSERT_EQ(j["edits"].size(), 2u);
  EXPECT_EQ(j["edits"][0]["what"], "robot");
  EXPECT_EQ(j["edits"][0]["step"], 200);
  EXPECT_EQ(j["edits"][0]["x_m"], x);
  EXPECT_EQ(j["edits"][1]["what"], "puck");
  const std::string minutes = read_file(out / "minutes.csv");
  EXPECT_EQ(minutes.substr(0, minutes.find('\n')), "minute,clusters,largest_cluster,edited");
  EXPECT_NE(minutes.find("\n0,49,1,0\n"), std::string::npos) << minutes;
  EXPECT_NE(minutes.find(",1\n"), std::string::npos) << minutes;
}

TEST_F(ViewWindow, ADragOntoAnotherRobotStopsTheScriptWithExit2) {
  view::LiveRun live(paper("random", 1), false, 0);
  const Robot& other = live.world().robots[1];
  const CliResult r = view({"--seed", "1"}, fmt::format("drag robot 0 {} {}\n", other.x_m, other.y_m));
  EXPECT_EQ(r.status, 2);
  const std::string script = (scratch_ / "script.txt").string();
  EXPECT_EQ(r.err.substr(0, r.err.find(':', r.err.find(script) + script.size() + 8)),
            fmt::format("stigmergy: error: {}, line 1", script));
  EXPECT_NE(r.err.find("onto robot 1"), std::string::npos) << r.err;
}

TEST_F(ViewWindow, AReplayShowsTheRecordedPosesAtAChosenTime) {
  const fs::path dir = scratch_ / "run";
  ASSERT_TRUE(ran_into(dir, "rules", 4, 2));
  // The pucks' colours are read from a screenshot without the selected robot's sectors, which tint what they
  // cover.
  const CliResult r =
      view({"--replay", dir.string()}, "seek 73.5\nselect 0\nscreenshot r\nselect none\nscreenshot p\nminute 1\nscreenshot s\n");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(state("r")["mode"], "replay");
  EXPECT_DOUBLE_EQ(state("r")["time_s"].get<double>(), 73.0);
  EXPECT_DOUBLE_EQ(state("s")["time_s"].get<double>(), 120.0);
  // The rows of trajectory.csv at 73.00 s, read here from the file itself.
  const Csv traj = read_csv((dir / "trajectory.csv").string());
  const Png png(shot("r"));
  const Placement at(state("r"));
  int found = 0;
  for (std::size_t row = 0; row < traj.rows.size(); ++row) {
    if (traj.rows[row][0] != "73.00") continue;
    const double x = traj.number(row, 2), y = traj.number(row, 3);
    EXPECT_EQ(png.at(at.x(x), at.y(y)), kRobotColour) << "robot " << traj.rows[row][1];
    if (traj.rows[row][1] == "0") {
      EXPECT_NEAR(state("r")["selected"]["x_m"].get<double>(), x, 1e-6);
      EXPECT_NEAR(state("r")["selected"]["y_m"].get<double>(), y, 1e-6);
    }
    ++found;
  }
  EXPECT_EQ(found, 2);
  // The pucks as the recording has them then.
  const view::Recording rec(dir.string());
  World w;
  rec.world_at(rec.frame_at(73.0), w);
  const Png unselected(shot("p"));
  EXPECT_GE(expect_world_pixels(viewer_pixels(unselected, state("p")), Placement(state("p")).ppm, rec.scenario(), w),
            25);
}

TEST_F(ViewWindow, AWindowNeedsADisplay) {
  CliResult r = run_cli({"view"}, scratch_, "env -u DISPLAY");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "stigmergy: error: no display: set DISPLAY or use xvfb-run\n");
  r = run_cli({"view"}, scratch_, "env DISPLAY=:7919");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind("stigmergy: error: no display: set DISPLAY or use xvfb-run (DISPLAY=:7919", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

}  // namespace
}  // namespace stigmergy

#endif  // STIGMERGY_VIEW_BINARY
