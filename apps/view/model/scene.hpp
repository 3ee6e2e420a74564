// What the viewer draws, as plain data built from a const World (no GL): the pucks coloured by cluster and
// grouped into stacks by the snapshots' scene style (stigmergy/scene_style.hpp), and the mapping between the
// arena's metres and the window's pixels. The renderer uploads these arrays as they are.
#pragma once

#include <cstdint>
#include <vector>

#include "stigmergy/clusters.hpp"
#include "stigmergy/scene_style.hpp"

namespace stigmergy::view {

struct PuckDraw {
  int puck = 0;
  int colour = -1;  // index into kClusterColours (cluster_colour), -1: a singleton (grey)
  int lift = 0;     // its place in a stack, 0 for the bottom coin
};

struct StackLabel {
  int top = 0;    // the top coin's puck
  int count = 0;  // pucks in the stack (> 1)
};

struct PuckScene {
  std::vector<PuckDraw> floor;      // the floor pucks, each stack's coins bottom first
  std::vector<StackLabel> stacks;   // stacks of two or more
  std::vector<int> colour;          // per puck: its colour index, -1 singleton (held pucks too)
  ClusterCount count;
};

// The cluster colours and stacks of the world's floor pucks (its puck grid must be current).
void build_puck_scene(const Scenario& s, const World& w, PuckScene& out);

// Metres to window pixels (x right, y down) and back: the arena's point (centre_x_m, centre_y_m) at the centre
// of the viewport, `px_per_m` pixels per metre.
struct ViewTransform {
  double viewport_x = 0.0, viewport_y = 0.0, viewport_w = 1.0, viewport_h = 1.0;  // window pixels
  double px_per_m = 1.0;
  double centre_x_m = 0.0, centre_y_m = 0.0;

  double x_px(double x_m) const { return viewport_x + 0.5 * viewport_w + (x_m - centre_x_m) * px_per_m; }
  double y_px(double y_m) const { return viewport_y + 0.5 * viewport_h - (y_m - centre_y_m) * px_per_m; }
  double x_m(double x_px) const { return centre_x_m + (x_px - viewport_x - 0.5 * viewport_w) / px_per_m; }
  double y_m(double y_px) const { return centre_y_m - (y_px - viewport_y - 0.5 * viewport_h) / px_per_m; }

  // The whole arena in the viewport with a margin of `margin_px` on every side.
  void fit(const Scenario& s, double margin_px = 24.0);
  // Zoom by `factor` keeping the arena point under the window pixel (x_px, y_px) where it is.
  void zoom_at(double factor, double x_px, double y_px);
};

// The robot (or -1) whose disc covers the arena point (x, y), the nearest if several.
int robot_at(const Scenario& s, const World& w, double x_m, double y_m);
// The floor puck (or -1) under (x, y), the top coin of a stack first, within `reach_m` of its centre.
int floor_puck_at(const World& w, double x_m, double y_m, double reach_m);

}  // namespace stigmergy::view
