// The low-level controller (SPEC 5, Kanayama et al. 1990), wheel saturation and exact unicycle arcs (SPEC 1),
// against hand-computed steps.
#include "motion/tracking.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "test_world.hpp"

namespace stigmergy {
namespace {

using testing::robot_at;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kVr = 0.05;  // v_r, m/s
constexpr double kTol = 1e-12;

TEST(Tracking, ErrorAndCommandOnAStraightReference) {
  // Robot at (0.2, 0.3) heading +x; the cart left (0.2, 0.31) along +x at t0 = 0. At t = 0.1 s it is at
  // (0.205, 0.31): e_x = 0.005 ahead, e_y = 0.01 to the left, e_theta = 0.
  // v = v_r cos 0 + K_x e_x = 0.05 + 10 * 0.005 = 0.1;  omega = v_r (K_y e_y + K_theta sin 0) = 0.05 * 4 = 0.2.
  const Robot r = robot_at(0.2, 0.3, 0.0);
  const Command c = track_from({0.2, 0.31, 0.0}, 0.0, 0.0);
  const TrackingError e = tracking_error(r, c, kVr, 0.1);
  EXPECT_NEAR(e.e_x, 0.005, kTol);
  EXPECT_NEAR(e.e_y, 0.01, kTol);
  EXPECT_NEAR(e.sin_e_theta, 0.0, kTol);
  EXPECT_NEAR(e.cos_e_theta, 1.0, kTol);
  const Velocity u = kanayama(TrackingGains{}, kVr, e);
  EXPECT_NEAR(u.v_mps, 0.1, kTol);
  EXPECT_NEAR(u.omega_radps, 0.2, kTol);
  // Kanayama's classic gains (10, 64, 16): omega = 0.05 * 64 * 0.01 = 0.032.
  EXPECT_NEAR(kanayama({10.0, 64.0, 16.0}, kVr, e).omega_radps, 0.032, kTol);
}

TEST(Tracking, ErrorInTheRobotFrameWithATurnedReference) {
  // Robot at (0.3, 0.4) heading +y (90 deg); reference anchored there at t0 = 1 s, heading 120 deg. At
  // t = 1.2 s the cart has gone 0.01 m: (0.3 - 0.005, 0.4 + 0.0086603). World offset (-0.005, 0.0086603);
  // in the robot frame (x along +y, y along -x): e_x = 0.0086603, e_y = 0.005; e_theta = 30 deg.
  // v = 0.05 cos 30 + 10 * 0.0086603 = 0.0433013 + 0.0866025 = 0.1299038;
  // omega = 0.05 (400 * 0.005 + 40 * sin 30) = 0.05 * (2 + 20) = 1.1.
  const Robot r = robot_at(0.3, 0.4, 90.0 * kDeg);
  const Command c = track_from({0.3, 0.4, 90.0 * kDeg}, 120.0 * kDeg, 1.0);
  const TrackingError e = tracking_error(r, c, kVr, 1.2);
  EXPECT_NEAR(e.e_x, 0.00866025403784, 1e-12);
  EXPECT_NEAR(e.e_y, 0.005, kTol);
  EXPECT_NEAR(e.sin_e_theta, 0.5, kTol);
  EXPECT_NEAR(e.cos_e_theta, 0.86602540378444, 1e-12);
  const Velocity u = kanayama(TrackingGains{}, kVr, e);
  EXPECT_NEAR(u.v_mps, 0.12990381056767, 1e-12);
  EXPECT_NEAR(u.omega_radps, 1.1, kTol);
}

TEST(Tracking, HeadingErrorIsWrapped) {
  // Robot heading -170 deg, reference 170 deg: e_theta = wrap(340 deg) = -20 deg, not +340; at the anchor
  // time the cart is on the robot (e_x = e_y = 0): v = 0.05 cos 20 = 0.0469846, omega = 0.05 * 40 * sin(-20)
  // = -0.6840403 (turn clockwise, the short way).
  const Robot r = robot_at(0.5, 0.5, -170.0 * kDeg);
  const Command c = track_from({0.5, 0.5, 0.0}, 170.0 * kDeg, 3.0);
  const TrackingError e = tracking_error(r, c, kVr, 3.0);
  EXPECT_NEAR(e.e_x, 0.0, kTol);
  EXPECT_NEAR(e.e_y, 0.0, kTol);
  EXPECT_NEAR(e.sin_e_theta, -0.34202014332567, 1e-12);
  EXPECT_NEAR(e.cos_e_theta, 0.93969262078591, 1e-12);
  const Velocity u = kanayama(TrackingGains{}, kVr, e);
  EXPECT_NEAR(u.v_mps, 0.04698463103930, 1e-12);
  EXPECT_NEAR(u.omega_radps, -0.68404028665134, 1e-12);
}

constexpr double kWheelBase = 0.053, kMaxWheel = 0.13;

TEST(Tracking, SaturateWheelsScalesBothAndKeepsCurvature) {
  // (0.1, 4): wheels 0.1 +- 4 * 0.053 / 2 = 0.206 and -0.006; scale 0.13 / 0.206 = 0.6310680:
  // v = 0.0631068, omega = 2.5242718, curvature omega / v = 40 as before, fastest wheel exactly 0.13.
  const Velocity u = saturate_wheels({0.1, 4.0}, kWheelBase, kMaxWheel);
  EXPECT_NEAR(u.v_mps, 0.1 * 0.13 / 0.206, kTol);
  EXPECT_NEAR(u.omega_radps, 4.0 * 0.13 / 0.206, kTol);
  EXPECT_NEAR(u.omega_radps / u.v_mps, 40.0, 1e-9);
  EXPECT_NEAR(u.v_mps + 0.5 * u.omega_radps * kWheelBase, kMaxWheel, kTol);
  // A turn on the spot at 10 rad/s needs 0.265 m/s per wheel: limited to 0.13 * 2 / 0.053 = 4.9056604 rad/s.
  const Velocity turn = saturate_wheels({0.0, 10.0}, kWheelBase, kMaxWheel);
  EXPECT_EQ(turn.v_mps, 0.0);
  EXPECT_NEAR(turn.omega_radps, 0.26 / 0.053, kTol);
  // Backwards too fast: -0.2 -> -0.13.
  EXPECT_NEAR(saturate_wheels({-0.2, 0.0}, kWheelBase, kMaxWheel).v_mps, -0.13, kTol);
}

TEST(Tracking, SaturateWheelsLeavesFeasibleCommandsAlone) {
  // (0.05, 0.5): wheels 0.06325 and 0.03675; and exactly at the limit (0.13, 0).
  const Velocity a = saturate_wheels({0.05, 0.5}, kWheelBase, kMaxWheel);
  EXPECT_EQ(a.v_mps, 0.05);
  EXPECT_EQ(a.omega_radps, 0.5);
  const Velocity b = saturate_wheels({0.13, 0.0}, kWheelBase, kMaxWheel);
  EXPECT_EQ(b.v_mps, 0.13);
  EXPECT_EQ(b.omega_radps, 0.0);
}

TEST(Tracking, IntegrateArcHandWorked) {
  // From (0.2, 0.3) heading 0, v = 0.05, omega = 1 for 0.5 s: an arc of radius 0.05 through 0.5 rad.
  // x = 0.2 + 0.05 sin 0.5 = 0.2 + 0.05 * 0.4794255 = 0.2239713; y = 0.3 + 0.05 (1 - cos 0.5) = 0.3 + 0.05 *
  // 0.1224174 = 0.3061209.
  Robot r = robot_at(0.2, 0.3, 0.0);
  integrate_arc(r, {0.05, 1.0}, 0.5);
  EXPECT_NEAR(r.x_m, 0.22397127693021, 1e-12);
  EXPECT_NEAR(r.y_m, 0.30612087190548, 1e-12);
  EXPECT_NEAR(r.theta_rad, 0.5, kTol);
  EXPECT_NEAR(r.cos_theta, std::cos(0.5), kTol);
  EXPECT_NEAR(r.sin_theta, std::sin(0.5), kTol);
  EXPECT_EQ(r.v_mps, 0.05);
  EXPECT_EQ(r.omega_radps, 1.0);
}

TEST(Tracking, IntegrateArcMatchesTheExactArcFormula) {
  // x(t) = x0 + (v / omega)(sin(theta0 + omega t) - sin theta0), y(t) = y0 - (v / omega)(cos(theta0 +
  // omega t) - cos theta0), for small and large turns per step, both signs, any starting heading.
  struct Case {
    double theta0, v, omega, dt;
  };
  for (const Case& k : {Case{0.4, 0.05, 1.0, 0.01}, Case{-2.0, 0.13, -4.9, 0.01}, Case{1.0, 0.05, 3.0, 0.2},
                        Case{2.5, -0.05, 0.7, 0.01}, Case{-0.3, 0.08, -6.0, 0.1}}) {
    SCOPED_TRACE(::testing::Message() << "theta0 " << k.theta0 << " omega " << k.omega << " dt " << k.dt);
    Robot r = robot_at(0.4, 0.5, k.theta0);
    integrate_arc(r, {k.v, k.omega}, k.dt);
    const double rho = k.v / k.omega, theta = k.theta0 + k.omega * k.dt;
    EXPECT_NEAR(r.x_m, 0.4 + rho * (std::sin(theta) - std::sin(k.theta0)), 1e-13);
    EXPECT_NEAR(r.y_m, 0.5 - rho * (std::cos(theta) - std::cos(k.theta0)), 1e-13);
    EXPECT_NEAR(r.theta_rad, std::remainder(theta, 2.0 * std::numbers::pi), 1e-13);
    EXPECT_NEAR(r.cos_theta, std::cos(theta), 1e-13);
    EXPECT_NEAR(r.sin_theta, std::sin(theta), 1e-13);
  }
}

TEST(Tracking, IntegrateArcStraightLine) {
  // omega = 0, heading 30 deg, 0.05 m/s for 0.01 s: (0.0005 cos 30, 0.0005 sin 30) = (0.00043301, 0.00025).
  Robot r = robot_at(0.2, 0.3, 30.0 * kDeg);
  integrate_arc(r, {0.05, 0.0}, 0.01);
  EXPECT_NEAR(r.x_m, 0.2 + 0.000433012701892, 1e-15);
  EXPECT_NEAR(r.y_m, 0.30025, 1e-15);
  EXPECT_NEAR(r.theta_rad, 30.0 * kDeg, 1e-15);
}

TEST(Tracking, IntegrateArcTurnOnTheSpot) {
  // v = 0, omega = 2: the centre stays put to the last bit; the heading turns by 0.02 rad.
  Robot r = robot_at(0.2, 0.3, 1.0);
  integrate_arc(r, {0.0, 2.0}, 0.01);
  EXPECT_EQ(r.x_m, 0.2);
  EXPECT_EQ(r.y_m, 0.3);
  EXPECT_NEAR(r.theta_rad, 1.02, kTol);
}

TEST(Tracking, HeadingWrapsIntoMinusPiToPi) {
  // 3.13 + 2 * 0.01 = 3.15 > pi: wrapped to 3.15 - 2 pi = -3.1331853, with cos and sin to match.
  Robot r = robot_at(0.2, 0.3, 3.13);
  integrate_arc(r, {0.0, 2.0}, 0.01);
  EXPECT_NEAR(r.theta_rad, 3.15 - 2.0 * std::numbers::pi, kTol);
  EXPECT_NEAR(r.cos_theta, std::cos(3.15), kTol);
  EXPECT_NEAR(r.sin_theta, std::sin(3.15), kTol);
}

TEST(Tracking, FullCircleClosesAndTheHeadingStaysAUnitVector) {
  // omega = 2 pi / (1000 dt) closes a circle of radius v / omega in 1000 steps; 100
  // circles later the robot is back where it started and (cos, sin) still has length 1 and matches theta.
  constexpr int kStepsPerCircle = 1000;
  constexpr double dt = 0.01;
  const double omega = 2.0 * std::numbers::pi / (kStepsPerCircle * dt);
  Robot r = robot_at(0.45, 0.45, 0.3);
  for (int k = 0; k < 100 * kStepsPerCircle; ++k) integrate_arc(r, {0.05, omega}, dt);
  EXPECT_NEAR(r.x_m, 0.45, 1e-9);
  EXPECT_NEAR(r.y_m, 0.45, 1e-9);
  EXPECT_NEAR(r.theta_rad, 0.3, 1e-9);
  EXPECT_NEAR(r.cos_theta * r.cos_theta + r.sin_theta * r.sin_theta, 1.0, 1e-14);
  EXPECT_NEAR(r.cos_theta, std::cos(r.theta_rad), 1e-9);
  EXPECT_NEAR(r.sin_theta, std::sin(r.theta_rad), 1e-9);
}

}  // namespace
}  // namespace stigmergy
