// The viewer's model, without a window: the live run records the minutes run_experiment records, stepping by
// decisions and minutes lands on their times exactly, edits are checked and marked, the script is parsed and
// checked line by line, the replay reader rebuilds the recorded world and refuses damaged files, and the
// scene groups pucks as the snapshots do.
#include <cmath>
#include <filesystem>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "cli.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/experiment.hpp"
#include "stigmergy/invariants.hpp"
#include "stigmergy/outputs.hpp"
#include "test_world.hpp"
#include "view/model/live_run.hpp"
#include "view/model/recording.hpp"
#include "view/model/scene.hpp"
#include "view/model/script.hpp"
#include "view/model/view_output.hpp"

namespace stigmergy {
namespace {

namespace fs = std::filesystem;
using view::LiveRun;

Scenario short_run(const std::string& controller, std::uint64_t seed, int robots = 2, int minutes = 4) {
  Scenario s = paper_scenario();
  s.controller = controller;
  s.seed = seed;
  s.robots.count = robots;
  s.measure.max_minutes = minutes;
  return s;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// Without edits the viewer's run is run_experiment's: the same minutes, counters and final world.
TEST(ViewLiveRun, RecordsTheMinutesOfRunExperiment) {
  for (const char* controller : {"random", "rules", "immune"}) {
    const Scenario s = short_run(controller, 7, 3);
    RunOptions options;
    options.check_invariants = false;
    const World* last = nullptr;
    std::vector<double> final_x;
    options.on_record = [&](const World& w, const MinuteRecord&) {
      last = &w;
      final_x.clear();
      for (const Robot& r : w.robots) final_x.push_back(r.x_m);
    };
    const RunResult expected = run_experiment(s, options);
    LiveRun live(s, false, 0);
    // Stepping in uneven pieces, as frames do, changes nothing.
    for (int k = 1; !live.finished(); k = k % 97 + 13) live.advance_steps(k);
    ASSERT_EQ(live.minutes().size(), expected.minutes.size()) << controller;
    for (std::size_t m = 0; m < expected.minutes.size(); ++m) {
      EXPECT_EQ(live.minutes()[m].minute, expected.minutes[m].minute);
      EXPECT_EQ(live.minutes()[m].clusters, expected.minutes[m].clusters) << controller << " minute " << m;
      EXPECT_EQ(live.minutes()[m].largest_cluster, expected.minutes[m].largest_cluster);
    }
    EXPECT_EQ(live.world().step, expected.steps);
    EXPECT_EQ(live.world().counters.pickups, expected.counters.pickups);
    EXPECT_EQ(live.world().counters.drops, expected.counters.drops);
    ASSERT_EQ(final_x.size(), live.world().robots.size());
    for (std::size_t i = 0; i < final_x.size(); ++i) EXPECT_EQ(live.world().robots[i].x_m, final_x[i]);
    EXPECT_FALSE(live.edited());
    EXPECT_EQ(view::view_minutes_csv(live), minutes_csv(expected.minutes));
    (void)last;
  }
}

TEST(ViewLiveRun, StopsWhereTheRunStops) {
  const Scenario s = short_run("random", 2, 2, 2);
  LiveRun live(s, false, 0);
  EXPECT_EQ(live.advance_minutes(5), 2 * 6000);  // the cap is minute 2
  EXPECT_TRUE(live.finished());
  EXPECT_EQ(live.advance_steps(10), 0);
  EXPECT_EQ(live.minutes().back().minute, 2);
}

TEST(ViewLiveRun, OneDecisionIsExactlyOneDecisionPeriod) {
  const Scenario s = short_run("immune", 3);
  LiveRun live(s, false, 0);
  const int per = live.world().derived.steps_per_decision;
  ASSERT_EQ(per, 10);
  EXPECT_EQ(live.advance_decisions(1), per);
  EXPECT_DOUBLE_EQ(live.world().time_s, s.motion.decision_period_s);
  for (int k = 0; k < 25; ++k) {
    const double t0 = live.world().time_s;
    const std::int64_t s0 = live.world().step;
    EXPECT_EQ(live.advance_decisions(1), per);
    EXPECT_EQ(live.world().step - s0, per);
    EXPECT_NEAR(live.world().time_s - t0, s.motion.decision_period_s, 1e-12);
  }
  // From between two decisions: to the next decision time.
  live.advance_steps(3);
  EXPECT_EQ(live.advance_decisions(1), per - 3);
  EXPECT_EQ(live.world().step % per, 0);
  EXPECT_EQ(live.advance_decisions(4), 4 * per);
  // A minute: to the next record.
  live.advance_minutes(1);
  EXPECT_EQ(live.world().step, 6000);
  EXPECT_EQ(live.minutes().back().minute, 1);
}

TEST(ViewLiveRun, DecisionStepsShowTheDecisionJustMadeThroughTheController) {
  const Scenario s = short_run("immune", 5);
  LiveRun live(s, false, 0);
  live.follow_network(1);
  live.advance_decisions(30);
  const RobotControl& r = live.world().controls[1];
  const ControllerState st = r.controller->state();
  // The last decision was at the previous decision time; its update is the --trace row the panel shows.
  EXPECT_NEAR(r.readings.time_s, 2.9, 1e-9);
  ASSERT_FALSE(live.network_history().last_row.empty());
  EXPECT_EQ(live.network_history().last_row.rfind("2.9", 0), 0u) << live.network_history().last_row;
  EXPECT_GE(st.winner, 1);
  const std::string row = live.network_history().last_row;
  EXPECT_NE(row.find(fmt::format(",{},", st.winner)), std::string::npos) << row;
  // The history keeps the last minute only.
  live.advance_minutes(2);
  const auto& h = live.network_history();
  ASSERT_FALSE(h.time_s.empty());
  EXPECT_LE(h.time_s.back() - h.time_s.front(), 60.0 + 1e-9);
  EXPECT_EQ(h.concentration.size(), h.time_s.size() * s.network.antibodies.size());
}

TEST(ViewLiveRun, EditsAreCheckedMarkedAndKeepTheWorldSound) {
  Scenario s = short_run("rules", 11, 3, 3);
  LiveRun live(s, true, 100);
  live.advance_steps(250);
  const World& w = live.world();
  const double R = s.robots.radius_m;
  EXPECT_NE(error_of([&] { live.move_robot(0, 0.01, 0.5); }).find("into a wall"), std::string::npos);
  EXPECT_NE(error_of([&] { live.move_robot(0, w.robots[1].x_m + R, w.robots[1].y_m); }).find("onto robot 1"),
            std::string::npos);
  EXPECT_NE(error_of([&] { live.move_robot(7, 0.5, 0.5); }).find("no robot 7"), std::string::npos);
  EXPECT_NE(error_of([&] { live.move_puck(3, -0.2, 0.5); }).find("into a wall"), std::string::npos);
  EXPECT_NE(error_of([&] { live.move_robot(0, std::nan(""), 0.5); }).find("into a wall"), std::string::npos);
  EXPECT_FALSE(live.edited());
  // A place free of robots.
  double x = 0.0, y = 0.0;
  for (double cx = 0.1; cx < 0.85 && x == 0.0; cx += 0.05)
    for (double cy = 0.1; cy < 0.85; cy += 0.05)
      if (live.robot_place_problem(0, cx, cy).empty()) {
        x = cx;
        y = cy;
        break;
      }
  ASSERT_NE(x, 0.0);
  live.move_robot(0, x, y);
  live.move_robot(0, x, y);  // one drag, moved twice between two steps: one edit
  EXPECT_TRUE(live.edited());
  EXPECT_EQ(live.edits().size(), 1u);
  EXPECT_EQ(w.robots[0].x_m, x);
  const int floor_puck = [&] {
    for (int p = 0; p < s.pucks.count; ++p)
      if (w.puck_holder[p] == kFloor) return p;
    return -1;
  }();
  live.move_puck(floor_puck, 0.3, 0.3);
  EXPECT_EQ(live.edits().size(), 2u);
  EXPECT_EQ(w.puck_x[floor_puck], 0.3);
  // Stepping on: every invariant holds (grids, holders, robots apart and inside).
  for (int k = 0; k < 3000 && !live.finished(); ++k) {
    live.step_once();
    ASSERT_EQ(check_invariants(s, w), "") << "step " << w.step;
  }
  live.advance_minutes(1);
  EXPECT_EQ(live.first_edited_minute(), 1);
  const std::string csv = view::view_minutes_csv(live);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "minute,clusters,largest_cluster,edited");
  EXPECT_NE(csv.find("\n0,49,1,0\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find(fmt::format("\n1,{},{},1\n", live.minutes()[1].clusters, live.minutes()[1].largest_cluster)),
            std::string::npos)
      << csv;
}

TEST(ViewLiveRun, AHeldPuckCannotBeDraggedAndMovesWithItsRobot) {
  Scenario s = short_run("rules", 1, 2, 30);
  LiveRun live(s, false, 0);
  const World& w = live.world();
  int holder = -1;
  for (int k = 0; k < 200000 && holder < 0 && !live.finished(); ++k) {
    live.step_once();
    for (int i = 0; i < 2; ++i)
      if (w.robots[i].held_puck >= 0 && w.robots[i].backup_steps_left == 0) holder = i;
  }
  ASSERT_GE(holder, 0);
  const int p = w.robots[holder].held_puck;
  EXPECT_NE(error_of([&] { live.move_puck(p, 0.4, 0.4); }).find("is held by robot"), std::string::npos);
  for (double cx = 0.15; cx < 0.8; cx += 0.05)
    if (live.robot_place_problem(holder, cx, 0.45).empty()) {
      live.move_robot(holder, cx, 0.45);
      break;
    }
  double gx = 0.0, gy = 0.0;
  gripper_point(w.derived, w.robots[holder], gx, gy);
  EXPECT_NEAR(w.puck_x[p], gx, 1e-12);
  EXPECT_NEAR(w.puck_y[p], gy, 1e-12);
  EXPECT_EQ(check_invariants(s, w), "");
}

TEST(ViewLiveRun, NewRunSettingsAreValidated) {
  const Scenario s = paper_scenario();
  EXPECT_EQ(view::with_changes(s, "immune", 5, 9).robots.count, 5);
  EXPECT_NE(error_of([&] { view::with_changes(s, "nonesuch", 2, 1); }).find("controller = nonesuch"), std::string::npos);
  EXPECT_NE(error_of([&] { view::with_changes(s, "rules", 0, 1); }).find("robots.count"), std::string::npos);
}

// ---- The script ----

view::ScriptContext live_context() { return {false, 2, 49, true}; }

TEST(ViewScript, ParsesEveryAction) {
  const auto a = view::parse_script(
      "# a comment\nstep 5\n\ndecide\nminute 2  # to minute 2\nselect 1\nselect none\nplay\nwait 3\nspeed 20\n"
      "speed max\npause\ndrag robot 1 0.4 0.5\ndrag puck 48 0.1 0.2\nscreenshot shot-1.a\nquit\n",
      "s.txt", live_context());
  ASSERT_EQ(a.size(), 14u);
  EXPECT_EQ(a[0].kind, view::ActionKind::kStep);
  EXPECT_EQ(a[0].count, 5);
  EXPECT_EQ(a[0].line, 2);
  EXPECT_EQ(a[1].kind, view::ActionKind::kDecide);
  EXPECT_EQ(a[1].count, 1);
  EXPECT_EQ(a[2].count, 2);
  EXPECT_EQ(a[3].index, 1);
  EXPECT_EQ(a[4].index, -1);
  EXPECT_EQ(a[7].value, 20.0);
  EXPECT_EQ(a[8].value, 0.0);
  EXPECT_EQ(a[10].kind, view::ActionKind::kDragRobot);
  EXPECT_EQ(a[10].x_m, 0.4);
  EXPECT_EQ(a[11].kind, view::ActionKind::kDragPuck);
  EXPECT_EQ(a[11].index, 48);
  EXPECT_EQ(a[12].name, "shot-1.a");
  EXPECT_EQ(a[13].kind, view::ActionKind::kQuit);
}

TEST(ViewScript, ListsEveryBadLineWithItsReason) {
  const std::string text =
      "jump 5\nstep -1\nstep 1 2\nselect 2\nplay\ndrag robot 0 0.4 0.4\npause\ndrag puck 49 0.1 0.1\n"
      "drag robot 0 x 0.1\nscreenshot ../up\nseek 3\nspeed -2\nquit now\n";
  try {
    view::parse_script(text, "s.txt", live_context());
    FAIL() << "no error";
  } catch (const InputError& e) {
    std::vector<std::string> lines;
    for (const Problem& p : e.problems()) lines.push_back(p.line());
    const std::vector<std::string> expected{
        "s.txt: jump 5: unknown action; the actions are step N, decide N, minute N, seek T_S, select I, select none, "
        "pause, play, wait N, speed X, speed max, drag robot I X_M Y_M, drag puck I X_M Y_M, screenshot NAME, "
        "record start, record stop, quit (line 1)",
        "s.txt: step -1: step: N must be a whole number in [1, 100000000] (line 2)",
        "s.txt: step 1 2: step: N must be a whole number in [1, 100000000] (line 3)",
        "s.txt: select 2: select: I must be a robot index in [0, 2) or none (line 4)",
        "s.txt: drag robot 0 0.4 0.4: drag: things are moved while paused (pause first) (line 6)",
        "s.txt: drag puck 49 0.1 0.1: drag: I must be a puck index in [0, 49) (line 8)",
        "s.txt: drag robot 0 x 0.1: drag: X_M and Y_M must be finite numbers (metres) (line 9)",
        "s.txt: screenshot ../up: screenshot: NAME must be a plain file name (letters, digits, _ . -), without .png "
        "(line 10)",
        "s.txt: seek 3: seek: only a replay (--replay DIR) can go to a time; a live run steps forward (line 11)",
        "s.txt: speed -2: speed: X must be a real-time factor in (0, 1000000], or max (line 12)",
        "s.txt: quit now: quit: takes no argument (line 13)",
    };
    EXPECT_EQ(lines, expected);
  }
}

TEST(ViewScript, KnowsWhatAReplayAndAMissingScreenshotDirCannotDo) {
  const view::ScriptContext replay{true, 2, 49, false};
  EXPECT_NE(error_of([&] { view::parse_script("decide 1\n", "s", replay); }).find("a replay has no decisions"),
            std::string::npos);
  EXPECT_NE(error_of([&] { view::parse_script("drag puck 1 0.2 0.2\n", "s", replay); }).find("cannot be edited"),
            std::string::npos);
  EXPECT_NE(error_of([&] { view::parse_script("screenshot a\n", "s", replay); }).find("needs --screenshot-dir"),
            std::string::npos);
  EXPECT_EQ(view::parse_script("seek 12.5\nstep 3\nminute 1\n", "s", replay).size(), 3u);
  EXPECT_NE(error_of([&] { view::load_script("/nonexistent/script.txt", replay); }).find("cannot be read"),
            std::string::npos);
}

// ---- What is drawn ----

TEST(ViewScene, ColoursAndStacksAsTheSnapshots) {
  // Pucks 0-2 a cluster of three, 3 and 4 on one another (a stack), 5 alone.
  testing::HandMade h = testing::hand_made(paper_scenario(), {{0.25, 0.25, 0.0}},
                                           {{0.70, 0.20}, {0.74, 0.20}, {0.78, 0.20}, {0.30, 0.75}, {0.30, 0.75}, {0.15, 0.5}});
  view::PuckScene scene;
  view::build_puck_scene(h.scenario, h.world, scene);
  EXPECT_EQ(scene.colour, cluster_colour_index(h.scenario, h.world));
  ASSERT_EQ(scene.floor.size(), 6u);
  ASSERT_EQ(scene.stacks.size(), 1u);
  EXPECT_EQ(scene.stacks[0].count, 2);
  EXPECT_EQ(scene.stacks[0].top, 4);
  for (const view::PuckDraw& d : scene.floor) EXPECT_EQ(d.lift, d.puck == 4 ? 1 : 0) << d.puck;
  EXPECT_EQ(cluster_colour(-1), kSingletonColour);
  EXPECT_EQ(cluster_colour(0), kClusterColours[0]);
  EXPECT_EQ(scene.count.clusters, 3);
  EXPECT_EQ(scene.count.largest, 3);
  // The halo: 16% of the colour over the floor.
  const Rgb halo = halo_colour(0);
  EXPECT_EQ(halo.r, static_cast<std::uint8_t>(std::lround(0.84 * 245 + 0.16 * 31)));
}

TEST(ViewScene, TransformFitsZoomsAndHitsRobotsAndPucks) {
  const Scenario s = paper_scenario();
  view::ViewTransform t;
  t.viewport_x = 0;
  t.viewport_y = 26;
  t.viewport_w = 870;
  t.viewport_h = 774;
  t.fit(s);
  EXPECT_DOUBLE_EQ(t.px_per_m, (774 - 48) / 0.9);
  EXPECT_DOUBLE_EQ(t.x_m(t.x_px(0.3)), 0.3);
  EXPECT_DOUBLE_EQ(t.y_m(t.y_px(0.7)), 0.7);
  EXPECT_NEAR(t.y_px(0.0) - t.y_px(0.9), 774 - 48, 1e-9);
  const double x0 = t.x_m(100.0), y0 = t.y_m(200.0);
  t.zoom_at(2.0, 100.0, 200.0);
  EXPECT_NEAR(t.x_m(100.0), x0, 1e-12);
  EXPECT_NEAR(t.y_m(200.0), y0, 1e-12);
  testing::HandMade h = testing::hand_made(s, {{0.25, 0.25, 0.0}, {0.6, 0.6, 1.0}}, {{0.5, 0.2}, {0.5, 0.2}});
  EXPECT_EQ(view::robot_at(h.scenario, h.world, 0.26, 0.24), 0);
  EXPECT_EQ(view::robot_at(h.scenario, h.world, 0.45, 0.45), -1);
  EXPECT_EQ(view::floor_puck_at(h.world, 0.505, 0.2, 0.015), 1);  // a stack: its top coin
  EXPECT_EQ(view::floor_puck_at(h.world, 0.55, 0.2, 0.015), -1);
}

// ---- The replay record ----

class ViewRecording : public testing::CliTest {
 protected:
  // A short recorded run of the rules controller.
  fs::path recorded(int minutes = 2) {
    const fs::path dir = scratch_ / "run";
    const testing::CliResult r =
        testing::run_cli({"run", "--controller", "rules", "--seed", "4", "--max-minutes", std::to_string(minutes),
                          "--no-figures", "--out", dir.string()},
                         scratch_);
    EXPECT_EQ(r.status, 0) << r.err;
    return dir;
  }
};

TEST_F(ViewRecording, RebuildsTheRecordedWorldAtAChosenTime) {
  const fs::path dir = recorded();
  const view::Recording rec(dir.string());
  EXPECT_EQ(rec.robots(), 2);
  EXPECT_EQ(rec.frames(), 121);  // every second of two minutes, and time 0
  EXPECT_DOUBLE_EQ(rec.period_s(), 1.0);
  EXPECT_EQ(rec.frame_at(73.5), 73);
  EXPECT_EQ(rec.frame_at(-4.0), 0);
  EXPECT_EQ(rec.frame_at(1e6), 120);
  ASSERT_EQ(rec.minutes().size(), 3u);
  // The same run stepped live: the recorded poses (to the file's micrometre) and the pucks' states.
  Scenario s = paper_scenario();
  s.controller = "rules";
  s.seed = 4;
  s.measure.max_minutes = 2;
  LiveRun live(s, false, 0);
  World w;
  for (int t : {0, 1, 37, 60, 73, 120}) {
    live.advance_steps(t * 100 - live.world().step);
    rec.world_at(rec.frame_at(t), w);
    EXPECT_DOUBLE_EQ(w.time_s, t);
    for (int i = 0; i < 2; ++i) {
      EXPECT_EQ(rec.robot_pose(rec.frame_at(t), i).x_m, w.robots[i].x_m);
      EXPECT_NEAR(w.robots[i].x_m, live.world().robots[i].x_m, 1e-6) << t;
      EXPECT_NEAR(w.robots[i].y_m, live.world().robots[i].y_m, 1e-6) << t;
      EXPECT_EQ(w.robots[i].held_puck, live.world().robots[i].held_puck) << t;
    }
    for (int p = 0; p < 49; ++p) {
      EXPECT_EQ(w.puck_holder[p], live.world().puck_holder[p]) << t << " puck " << p;
      if (w.puck_holder[p] == kFloor) {
        EXPECT_EQ(w.puck_x[p], live.world().puck_x[p]) << t << " puck " << p;
      }
    }
    if (t % 60 == 0) {
      const ClusterCount c = count_clusters(s, w);
      EXPECT_EQ(c.clusters, rec.minutes()[t / 60].clusters);
    }
  }
  // Back in time from a later frame (the checkpoints).
  rec.world_at(5, w);
  EXPECT_DOUBLE_EQ(w.time_s, 5.0);
}

TEST_F(ViewRecording, RefusesAMissingOrDamagedDirectory) {
  EXPECT_EQ(error_of([&] { view::Recording((scratch_ / "none").string()); }),
            fmt::format("--replay = {}: no such directory", (scratch_ / "none").string()));
  EXPECT_EQ(error_of([&] { view::Recording(scratch_.string()); }),
            fmt::format("{}: is missing: --replay needs a directory written by `stigmergy run --out`",
                        (scratch_ / "run.json").string()));
  const fs::path dir = recorded(1);
  const std::string trajectory = testing::read_file(dir / "trajectory.csv");
  const std::string events = testing::read_file(dir / "puck_events.csv");
  const std::string t_path = (dir / "trajectory.csv").string(), e_path = (dir / "puck_events.csv").string();
  auto with = [&](const std::string& traj, const std::string& ev) {
    testing::write_file(dir / "trajectory.csv", traj);
    testing::write_file(dir / "puck_events.csv", ev);
    return error_of([&] { view::Recording(dir.string()); });
  };
  const std::size_t row2 = trajectory.find('\n', trajectory.find('\n') + 1) + 1;  // the second data row
  std::string bad_robot = trajectory;
  bad_robot.replace(bad_robot.find(",1,", row2 - 1), 3, ",7,");
  EXPECT_EQ(with(bad_robot, events),
            fmt::format("{}, row 3: robot = 7: a robot index in [0, 2) (run.json has 2 robots)", t_path));
  std::string not_a_number = trajectory;
  not_a_number.replace(not_a_number.find(',', row2 + 6), 1, ",x");
  EXPECT_NE(with(not_a_number, events).find(fmt::format("{}, row 3", t_path)), std::string::npos);
  const std::string missing_robot = trajectory.substr(0, row2) + trajectory.substr(trajectory.find('\n', row2) + 1);
  EXPECT_EQ(with(missing_robot, events),
            fmt::format("{}: time_s = 0.00: every frame must have all 2 robots (it has 1)", t_path));
  EXPECT_NE(with(trajectory.substr(0, trajectory.size() - 9), events).find(t_path), std::string::npos);
  std::string bad_holder = events;
  bad_holder.replace(bad_holder.find(",-1\n"), 4, ",5\n");
  EXPECT_EQ(with(trajectory, bad_holder), fmt::format("{}, row 2: held_by = 5: -1 or a robot index in [0, 2)", e_path));
  const std::string few = events.substr(0, events.find('\n', events.find('\n') + 1) + 1);
  EXPECT_EQ(with(trajectory, few),
            fmt::format("{}: gives 1 of the 49 pucks at the first time (0.00 s): every puck is needed there", e_path));
  fs::remove(dir / "trajectory.csv");
  EXPECT_EQ(error_of([&] { view::Recording(dir.string()); }),
            fmt::format("{}: is missing: the run was recorded with --trajectory-period 0, which keeps no replay", t_path));
}

}  // namespace
}  // namespace stigmergy
