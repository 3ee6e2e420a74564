// Rules 1 and 2 at every physics step (SPEC 3), without a puck query while neither can fire (issue 2: speed).
// Between two steps a scoop centre moves by about a millimetre, and the floor pucks only change when one is
// taken (which cannot bring a puck nearer) or laid down (lay_puck forgets the clearances near it). So one
// measurement of the nearest floor puck tells for many steps that the scoop is empty and the microswitch
// open, exactly: both answers are those of puck_in_scoop and microswitch.
#pragma once

#include "stigmergy/world.hpp"

namespace stigmergy {

struct NearestPuck {
  int puck = -1;     // -1: no floor puck within the reach
  double d2 = 0.0;   // its squared distance, or the reach squared
};

// The floor puck nearest to (x, y) within reach_m of it; equal distances go to the lowest index.
NearestPuck nearest_floor_puck(const World& w, double x_m, double y_m, double reach_m);

// Capture::kMouth (docs/model.md, "The capture model"). The farthest from the scoop centre a floor puck taken
// in this step can lie, from the robot's motion since its scoop frame (mouth_reach, with a rounding margin).
double mouth_capture_reach(const World& w, const Robot& r);
// The floor puck the robot takes in this step: one whose path in the robot's frame crossed the mouth from
// ahead, or that fits neatly; the nearest to g of them (a stack: the lowest index), or -1. Looks no farther
// than reach_m from g.
int puck_through_mouth(const World& w, const Robot& r, double gx, double gy, double reach_m);
// The same, and in the same pass over the floor the squared distance from g to the nearest floor puck within
// measure_m of it (measure_m squared if none): what the gripper clearance records.
struct MouthScan {
  int puck = -1;
  double nearest2 = 0.0;
};
MouthScan scan_mouth(const World& w, const Robot& r, double gx, double gy, double reach_m, double measure_m);

// Forgets the robot's clearance if its scoop centre now lies a puck cell or more from where it was measured
// (no slack reaches that far, so no query is lost). Called for every robot in each gripper stage before its
// first drop (the robots do not move within the stage): every clearance in use then has its centre within a
// puck cell of its robot's scoop centre, which lay_puck relies on to find the clearances a puck laid breaks.
void forget_strayed_clearance(const World& w, Robot& r);

// Rule 1's question: puck_in_scoop(s, w, robot), asked through the robot's clearance.
int scoop_through_clearance(const Scenario& s, World& w, int robot);

// Rule 2's question: microswitch(s, w, robot), asked through the robot's clearance.
bool microswitch_through_clearance(const Scenario& s, World& w, int robot);

}  // namespace stigmergy
