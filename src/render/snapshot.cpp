// Arena snapshots with Cairo (paper Fig. 5): one drawing routine, three surfaces (PNG, SVG, PDF).
// The drawing is in metres with y up, like the world; only text is placed in device space, so that glyphs
// are not mirrored.
#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>
#include <numbers>
#include <regex>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "render/cairo_util.hpp"
#include "stigmergy/clusters.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/render.hpp"
#include "stigmergy/scene_style.hpp"
#include "stigmergy/sensors.hpp"

// Fontconfig, which Cairo's text goes through, loses a few hundred bytes of its configuration for good (a
// known fault of the library, not of ours); LeakSanitizer would fail every sanitizer run that draws text.
// Defined here, in the file that draws text, so that every program that can reach fontconfig links it.
#if defined(__SANITIZE_ADDRESS__)  // GCC; Clang says so by __has_feature
#define STIGMERGY_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define STIGMERGY_ASAN 1
#endif
#endif
#if defined(STIGMERGY_ASAN)
extern "C" const char* __lsan_default_suppressions() { return "leak:libfontconfig.so\n"; }
#endif

namespace stigmergy {

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kTitleBandPx = 48.0;   // at width 800: the title line
constexpr double kBottomBandPx = 40.0;  // the scale bar and the legend
constexpr double kSideMarginPx = 24.0;
constexpr int kMinWidthPx = 200, kMaxWidthPx = 8000;  // beyond: unreadable, or a PNG of hundreds of MB
// The automatic width gives a robot this radius in pixels, from 800 up to kAutoMaxWidthPx (a 4,000 px PNG of
// a 64 m arena is a few MB and shows every pile).
constexpr double kAutoRobotPx = 3.0;
constexpr int kAutoMaxWidthPx = 4000;
// Below this radius in pixels a robot is drawn as a disc with its heading, without gripper or number, and
// the pucks without outline, coloured by the size of their cluster (a swarm: thousands of clusters).
constexpr double kSwarmRobotPx = 6.0;
void set_rgb(cairo_t* cr, Rgb c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0, alpha);
}

// The page geometry: metres to device units (pixels for PNG, points for SVG/PDF).
struct Page {
  double width = 800.0, height = 800.0;
  double unit = 1.0;             // device units per pixel of the 800-wide reference layout
  double ppm = 1.0;              // device units per metre
  double left = 0.0, top = 0.0;  // device position of the arena's (0, height) corner

  static Page of(const Scenario& s, int width_px) {
    Page p;
    p.width = width_px;
    p.unit = width_px / 800.0;
    p.left = kSideMarginPx * p.unit;
    p.top = kTitleBandPx * p.unit;
    p.ppm = (p.width - 2.0 * p.left) / s.arena.width_m;
    p.height = std::ceil(p.top + s.arena.height_m * p.ppm + kBottomBandPx * p.unit);
    return p;
  }
};

// Text centred (align 0.5) or left-aligned (0) at a device point, baseline-centred vertically.
void text_at(cairo_t* cr, double x, double y, const std::string& text, double size, Rgb colour, double align = 0.5,
             bool bold = false) {
  cairo_save(cr);
  cairo_identity_matrix(cr);
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  cairo_move_to(cr, x - align * e.x_advance - (align > 0 ? e.x_bearing * (1 - align) : 0.0),
                y - e.y_bearing - 0.5 * e.height);
  set_rgb(cr, colour);
  cairo_show_text(cr, text.c_str());
  cairo_new_path(cr);  // show_text leaves a current point, which the next arc would join with a line
  cairo_restore(cr);
}

// A circular sector around (x, y), from angle a0 to a1 (world radians, counter-clockwise), as a path.
void wedge(cairo_t* cr, double x, double y, double radius, double a0, double a1) {
  cairo_new_path(cr);
  cairo_move_to(cr, x, y);
  cairo_arc(cr, x, y, radius, a0, a1);
  cairo_close_path(cr);
}

// Groups of floor pucks that lie almost on one another (puck_stacks), each group's members in index order.
std::vector<std::vector<int>> stacks_of(const Scenario& s, const World& w) {
  const std::vector<int> root = puck_stacks(s, w).root;
  std::vector<std::vector<int>> groups(root.size());
  for (std::size_t p = 0; p < root.size(); ++p)
    if (root[p] >= 0) groups[root[p]].push_back(static_cast<int>(p));
  std::erase_if(groups, [](const std::vector<int>& g) { return g.empty(); });
  return groups;
}

void draw_puck(cairo_t* cr, double x, double y, double r, Rgb fill, double line) {
  cairo_new_path(cr);
  cairo_arc(cr, x, y, r, 0.0, 2.0 * std::numbers::pi);
  set_rgb(cr, fill);
  cairo_fill_preserve(cr);
  set_rgb(cr, puck_outline(fill));
  cairo_set_line_width(cr, line);
  cairo_stroke(cr);
}

// The swarm drawing's colour class of a cluster of `size` pucks: -1 for a single puck.
int swarm_class(int size) {
  int c = -1;
  for (int k = 0; k < static_cast<int>(std::size(kSwarmClassLow)); ++k)
    if (size >= kSwarmClassLow[k]) c = k;
  return c;
}
Rgb swarm_colour(int c) { return c < 0 ? kSingletonColour : kSwarmClassColours[c]; }

// Per puck, the swarm colour class of its cluster (held pucks: single).
std::vector<int> swarm_classes(const Scenario& s, const World& w) {
  const std::vector<int> label = cluster_labels(s, w);
  std::vector<int> size(label.size(), 0);
  for (int l : label) ++size[l];
  std::vector<int> out(label.size());
  for (std::size_t p = 0; p < label.size(); ++p) out[p] = swarm_class(size[label[p]]);
  return out;
}

// Pucks grouped by colour index (-1 first), each group in index order: one pass, however many colours.
std::vector<std::vector<int>> by_colour(const std::vector<int>& colour, int colours) {
  std::vector<std::vector<int>> groups(colours + 1);
  for (std::size_t p = 0; p < colour.size(); ++p) groups[colour[p] + 1].push_back(static_cast<int>(p));
  return groups;
}

void draw_concentration_sectors(cairo_t* cr, const Scenario& s, const World& w, int i, const Page& page) {
  const Robot& r = w.robots[i];
  const double far = std::hypot(s.arena.width_m, s.arena.height_m);
  const double half = 0.5 * s.sensors.sector_width_deg * kDegToRad;
  const std::array<double, kSectors> D = concentration_detectors(s, w, i);
  cairo_save(cr);
  cairo_rectangle(cr, 0.0, 0.0, s.arena.width_m, s.arena.height_m);
  cairo_clip(cr);
  for (int k = 0; k < kSectors; ++k) {
    const double c = r.theta_rad + s.sensors.sector_centres_deg[k] * kDegToRad;
    wedge(cr, r.x_m, r.y_m, far, c - half, c + half);
    set_rgb(cr, kConcentrationColour, k % 2 == 0 ? 0.07 : 0.03);
    cairo_fill_preserve(cr);
    set_rgb(cr, kConcentrationColour, 0.45);
    cairo_set_line_width(cr, 0.8 * page.unit / page.ppm);
    const double dash = 4.0 * page.unit / page.ppm;
    cairo_set_dash(cr, &dash, 1, 0.0);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0.0);
  }
  cairo_restore(cr);
  // N_i (pucks counted, eq. 1) just outside the IR reach, on each sector's centre line.
  const double label_r = w.derived.ir_reach_m + kConcentrationLabelBeyondM;
  for (int k = 0; k < kSectors; ++k) {
    const double c = r.theta_rad + s.sensors.sector_centres_deg[k] * kDegToRad;
    double x = r.x_m + label_r * std::cos(c), y = r.y_m + label_r * std::sin(c);
    if (x < 0.0 || y < 0.0 || x > s.arena.width_m || y > s.arena.height_m) continue;
    cairo_user_to_device(cr, &x, &y);
    text_at(cr, x, y, fmt::format("{}", std::lround(D[k] * s.pucks.count)), 10.0 * page.unit,
            kConcentrationLabel);
  }
}

void draw_ir_sectors(cairo_t* cr, const Scenario& s, const World& w, int i, const Page& page) {
  const Robot& r = w.robots[i];
  const double half = 0.5 * s.sensors.sector_width_deg * kDegToRad;
  const std::array<bool, kSectors> seen = obstacle_detectors(s, w, i);
  for (int k = 0; k < kSectors; ++k) {
    const double c = r.theta_rad + s.sensors.sector_centres_deg[k] * kDegToRad;
    wedge(cr, r.x_m, r.y_m, w.derived.ir_reach_m, c - half, c + half);
    set_rgb(cr, seen[k] ? kIrSeeing : kIrIdle, seen[k] ? 0.35 : 0.10);
    cairo_fill_preserve(cr);
    set_rgb(cr, seen[k] ? kIrSeeing : kIrIdle, 0.6);
    cairo_set_line_width(cr, 0.8 * page.unit / page.ppm);
    cairo_stroke(cr);
  }
}

void draw_robot(cairo_t* cr, const Scenario& s, const World& w, int i, const Page& page) {
  const Robot& r = w.robots[i];
  const double R = s.robots.radius_m, rp = s.pucks.radius_m;
  const double px = 1.0 / page.ppm * page.unit;  // one reference pixel in metres
  cairo_save(cr);
  cairo_translate(cr, r.x_m, r.y_m);
  cairo_rotate(cr, r.theta_rad);  // x forward, y to the left
  // The body: opaque, since a robot drives over the pucks it passes (SPEC 2).
  cairo_new_path(cr);
  cairo_arc(cr, 0.0, 0.0, R, 0.0, 2.0 * std::numbers::pi);
  set_rgb(cr, kRobotColour);
  cairo_fill_preserve(cr);
  set_rgb(cr, kRobotOutline);
  cairo_set_line_width(cr, 1.6 * px);
  cairo_stroke(cr);
  // Heading: from off the centre to the rim, so that the centre keeps the body's colour.
  cairo_move_to(cr, kHeadingFrom * R, 0.0);
  cairo_line_to(cr, kHeadingTo * R, 0.0);
  cairo_set_line_width(cr, 2.2 * px);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_stroke(cr);
  cairo_restore(cr);
  // The held puck sits at the scoop centre g = R + r_puck ahead (SPEC 2), drawn in world coordinates like
  // every other puck.
  if (r.held_puck >= 0) draw_puck(cr, w.puck_x[r.held_puck], w.puck_y[r.held_puck], rp, kSingletonColour, 1.0 * px);
  cairo_save(cr);
  cairo_translate(cr, r.x_m, r.y_m);
  cairo_rotate(cr, r.theta_rad);
  const double gx = w.derived.scoop_reach_m;
  // The U-shaped gripper around g, open to the front: two arms joined by a half ring behind the puck.
  const double half_gap = rp + kGripperGapM, arm = kGripperArm * rp;
  cairo_move_to(cr, gx + arm, half_gap);
  cairo_line_to(cr, gx, half_gap);
  cairo_arc(cr, gx, 0.0, half_gap, 0.5 * std::numbers::pi, 1.5 * std::numbers::pi);
  cairo_line_to(cr, gx + arm, -half_gap);
  set_rgb(cr, kGripperColour);
  cairo_set_line_width(cr, 3.0 * px);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_stroke(cr);
  cairo_restore(cr);
  // Its number behind the centre, upright.
  double lx = r.x_m - kNumberBehind * R * r.cos_theta, ly = r.y_m - kNumberBehind * R * r.sin_theta;
  cairo_user_to_device(cr, &lx, &ly);
  text_at(cr, lx, ly, fmt::format("{}", i + 1), std::min(0.42 * R * page.ppm, 13.0 * page.unit), kRobotOutline, 0.5,
          true);
}

// A robot of a swarm: its disc and heading (the gripper and the number would be a pixel or two).
void draw_swarm_robot(cairo_t* cr, const Scenario& s, const World& w, int i, const Page& page) {
  const Robot& r = w.robots[i];
  const double R = s.robots.radius_m;
  const double px = 1.0 / page.ppm * page.unit;
  cairo_new_path(cr);
  cairo_arc(cr, r.x_m, r.y_m, R, 0.0, 2.0 * std::numbers::pi);
  set_rgb(cr, kRobotOutline);
  cairo_fill(cr);
  cairo_move_to(cr, r.x_m, r.y_m);
  cairo_line_to(cr, r.x_m + 1.6 * R * r.cos_theta, r.y_m + 1.6 * R * r.sin_theta);
  set_rgb(cr, kRobotOutline);
  cairo_set_line_width(cr, std::max(0.5 * px, 0.35 * R));
  cairo_stroke(cr);
  if (r.held_puck >= 0) {
    cairo_new_path(cr);
    cairo_arc(cr, w.puck_x[r.held_puck], w.puck_y[r.held_puck], s.pucks.radius_m, 0.0, 2.0 * std::numbers::pi);
    set_rgb(cr, kSingletonColour);
    cairo_fill(cr);
  }
}

// How far a legend label of text_at()'s font at `size` advances: the keys are laid out right to left.
double label_width(cairo_t* cr, const std::string& label, double size) {
  cairo_save(cr);
  cairo_set_font_size(cr, size);
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_text_extents_t e;
  cairo_text_extents(cr, label.c_str(), &e);
  cairo_restore(cr);
  return e.x_advance;
}

// A key to the colours at height y, laid out right to left from the arena's right edge: each label with its
// swatch to its left, a puck as the drawing has it (a swarm's pucks are plain discs, the others outlined).
class ColourKey {
 public:
  ColourKey(cairo_t* cr, const Page& page, double y, bool swarm)
      : cr_(cr), page_(page), y_(y), swarm_(swarm), r_((swarm ? 6.0 : 7.0) * page.unit),
        gap_((swarm ? 14.0 : 16.0) * page.unit), x_(page.width - page.left) {}

  void add(const std::string& label, Rgb fill) {
    x_ -= label_width(cr_, label, size_);
    text_at(cr_, x_, y_, label, size_, kInk, 0.0);
    x_ -= r_ + 5.0 * page_.unit;
    if (swarm_) {
      cairo_new_path(cr_);
      cairo_arc(cr_, x_, y_, r_, 0.0, 2.0 * std::numbers::pi);
      set_rgb(cr_, fill);
      cairo_fill(cr_);
    } else {
      cairo_save(cr_);
      cairo_identity_matrix(cr_);
      draw_puck(cr_, x_, y_, r_, fill, 1.0 * page_.unit);
      cairo_restore(cr_);
    }
    x_ -= r_ + gap_;
  }

 private:
  cairo_t* cr_;
  const Page& page_;
  double y_;
  bool swarm_;
  double size_ = 12.0 * page_.unit, r_, gap_, x_;
};

// The key of the swarm drawing: single pucks and the cluster sizes by colour.
void draw_swarm_key(cairo_t* cr, const Page& page, double y) {
  ColourKey key(cr, page, y, true);
  key.add("single", kSingletonColour);
  const int classes = static_cast<int>(std::size(kSwarmClassLow));
  for (int c = classes - 1; c >= 0; --c) {
    const std::string label = c + 1 < classes ? fmt::format("{}-{}", kSwarmClassLow[c], kSwarmClassLow[c + 1] - 1)
                                              : fmt::format("{}+", kSwarmClassLow[c]);
    key.add(label, swarm_colour(c));
  }
  key.add("pucks per cluster:", kFloorColour);
}

void draw_legend(cairo_t* cr, const Scenario& s, const Page& page) {
  const double y = page.top + s.arena.height_m * page.ppm + 0.5 * kBottomBandPx * page.unit;
  // Scale bar: 10 cm, at the arena's left edge.
  cairo_save(cr);
  cairo_identity_matrix(cr);
  // The longest round length up to a sixth of the arena's width.
  double bar_m = 0.01;
  for (double len : {0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0})
    if (len <= s.arena.width_m / 6.0) bar_m = len;
  const double x0 = page.left, x1 = page.left + bar_m * page.ppm, tick = 4.0 * page.unit;
  cairo_move_to(cr, x0, y - tick);
  cairo_line_to(cr, x0, y + tick);
  cairo_move_to(cr, x0, y);
  cairo_line_to(cr, x1, y);
  cairo_move_to(cr, x1, y - tick);
  cairo_line_to(cr, x1, y + tick);
  set_rgb(cr, kInk);
  cairo_set_line_width(cr, 1.5 * page.unit);
  cairo_stroke(cr);
  cairo_restore(cr);
  const double size = 12.0 * page.unit;
  text_at(cr, x1 + 8.0 * page.unit, y,
          bar_m < 1.0 ? fmt::format("{:g} cm", bar_m * 100.0) : fmt::format("{:g} m", bar_m), size, kInk, 0.0);
  // The key to the colours, right-aligned at the arena's right edge.
  if (s.robots.radius_m * page.ppm < kSwarmRobotPx) {
    draw_swarm_key(cr, page, y);
    return;
  }
  ColourKey key(cr, page, y, false);
  key.add("single puck", kSingletonColour);
  key.add("3rd", kClusterColours[2]);
  key.add("2nd", kClusterColours[1]);
  key.add("clusters: largest", kClusterColours[0]);
}

void draw(cairo_t* cr, const Scenario& s, const World& w, int minute, const SnapshotStyle& style, const Page& page) {
  set_rgb(cr, {255, 255, 255});
  cairo_paint(cr);

  const ClusterCount count = count_clusters(s, w);
  const int robots = static_cast<int>(w.robots.size());
  text_at(cr, page.left, 0.5 * kTitleBandPx * page.unit,
          fmt::format("{}, {} robot{}, seed {}  —  minute {}: {} cluster{}, largest {}",
                      controller_display_name(s.controller), robots, robots == 1 ? "" : "s", s.seed, minute,
                      count.clusters, count.clusters == 1 ? "" : "s", count.largest),
          15.0 * page.unit, kInk, 0.0, true);

  // World frame: metres, y up, the arena's origin at its bottom-left corner.
  cairo_translate(cr, page.left, page.top + s.arena.height_m * page.ppm);
  cairo_scale(cr, page.ppm, -page.ppm);
  const double px = page.unit / page.ppm;

  cairo_rectangle(cr, 0.0, 0.0, s.arena.width_m, s.arena.height_m);
  set_rgb(cr, kFloorColour);
  cairo_fill(cr);

  if (style.sensors)
    for (int i = 0; i < robots; ++i) draw_concentration_sectors(cr, s, w, i, page);

  // A swarm (robots a few pixels wide): pucks coloured by the size of their cluster, robots as discs.
  const bool swarm = s.robots.radius_m * page.ppm < kSwarmRobotPx;
  // Each cluster's single-linkage reach (half the cluster distance around each puck) as one faint region:
  // touching halos are what makes pucks one cluster. One path per colour, filled once, so that overlaps do
  // not darken.
  const std::vector<int> colour = swarm ? swarm_classes(s, w) : cluster_colour_index(s, w);
  const int colours = colour.empty() ? 0 : *std::max_element(colour.begin(), colour.end()) + 1;
  const std::vector<std::vector<int>> groups = by_colour(colour, colours);
  auto fill_of = [&](int c) { return swarm ? swarm_colour(c) : cluster_colour(c); };
  const double halo = 0.5 * s.measure.cluster_distance_m;
  for (int c = 0; c < colours; ++c) {
    cairo_new_path(cr);
    for (int p : groups[c + 1]) {
      cairo_new_sub_path(cr);
      cairo_arc(cr, w.puck_x[p], w.puck_y[p], halo, 0.0, 2.0 * std::numbers::pi);
    }
    cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
    set_rgb(cr, fill_of(c), swarm ? kSwarmHaloAlpha : kHaloAlpha);
    cairo_fill(cr);
  }

  const double rp = s.pucks.radius_m;
  if (swarm) {
    // Floor pucks as plain discs, one path per colour (a pile's pucks overlap: the pile shows as a blot).
    for (int c = -1; c < colours; ++c) {
      cairo_new_path(cr);
      for (int p : groups[c + 1]) {
        if (w.puck_holder[p] != kFloor) continue;
        cairo_new_sub_path(cr);
        cairo_arc(cr, w.puck_x[p], w.puck_y[p], rp, 0.0, 2.0 * std::numbers::pi);
      }
      set_rgb(cr, fill_of(c));
      cairo_fill(cr);
    }
  } else {
    // Floor pucks; a stack is drawn as offset coins with its count, since its pucks would hide one another.
    for (const std::vector<int>& stack : stacks_of(s, w)) {
      const double step = kStackLiftPx * px;
      for (std::size_t k = 0; k < stack.size(); ++k) {
        const int p = stack[k];
        const double lift = static_cast<double>(k) * step;
        draw_puck(cr, w.puck_x[p] + lift, w.puck_y[p] + lift, rp, cluster_colour(colour[p]), 1.0 * px);
      }
      if (stack.size() > 1) {
        const int top = stack.back();
        const double lift = static_cast<double>(stack.size() - 1) * step;
        double x = w.puck_x[top] + lift + kStackLabelOffset * rp, y = w.puck_y[top] + lift + kStackLabelOffset * rp;
        cairo_user_to_device(cr, &x, &y);
        text_at(cr, x, y, fmt::format("×{}", stack.size()), 11.0 * page.unit, kInk, 0.0, true);
      }
    }
  }

  // Walls: outside the floor, so that the floor is exactly the arena.
  const double wall = kWallPx * px;
  cairo_rectangle(cr, -0.5 * wall, -0.5 * wall, s.arena.width_m + wall, s.arena.height_m + wall);
  set_rgb(cr, kWallColour);
  cairo_set_line_width(cr, wall);
  cairo_stroke(cr);

  if (style.sensors)
    for (int i = 0; i < robots; ++i) draw_ir_sectors(cr, s, w, i, page);
  for (int i = 0; i < robots; ++i) (swarm ? draw_swarm_robot : draw_robot)(cr, s, w, i, page);

  cairo_identity_matrix(cr);
  draw_legend(cr, s, page);
}

}  // namespace

std::string controller_display_name(const std::string& controller) {
  if (controller == "random") return "random walk";
  if (controller == "rules") return "Rules 1-5";
  if (controller == "immune") return "immune navigator";
  return controller;
}

const char* extension(ImageFormat format) {
  switch (format) {
    case ImageFormat::kPng:
      return "png";
    case ImageFormat::kSvg:
      return "svg";
    case ImageFormat::kPdf:
      return "pdf";
  }
  return "png";
}

std::vector<ImageFormat> parse_image_formats(const std::string& list, const std::string& option) {
  std::vector<ImageFormat> out;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string name = list.substr(start, comma - start);
    ImageFormat f;
    if (name == "png")
      f = ImageFormat::kPng;
    else if (name == "svg")
      f = ImageFormat::kSvg;
    else if (name == "pdf")
      f = ImageFormat::kPdf;
    else
      throw InputError(Problem{option, "", list, "a comma-separated list of png, svg, pdf"});
    if (std::find(out.begin(), out.end(), f) == out.end()) out.push_back(f);
    start = comma + 1;
  }
  return out;
}

std::string snapshot_file_name(int minute, ImageFormat format) {
  return fmt::format("snapshot-{:02}.{}", minute, extension(format));
}

std::vector<int> snapshot_minutes_in(const std::string& dir, const std::vector<ImageFormat>& formats) {
  std::vector<std::string> extensions;
  for (ImageFormat f : formats) extensions.emplace_back(extension(f));
  const std::regex name_of_one(fmt::format(R"(snapshot-(\d+)\.({}))", fmt::join(extensions, "|")));
  std::set<int> minutes;
  for (const std::filesystem::directory_entry& e : std::filesystem::directory_iterator(dir)) {
    std::smatch m;
    const std::string name = e.path().filename().string();
    if (std::regex_match(name, m, name_of_one)) minutes.insert(std::stoi(m[1].str()));
  }
  return {minutes.begin(), minutes.end()};
}

int snapshot_width_px(const Scenario& s, const SnapshotStyle& style) {
  if (style.width_px > 0) return std::clamp(style.width_px, kMinWidthPx, kMaxWidthPx);
  // Auto: 800, or wide enough for a robot of kAutoRobotPx, up to kAutoMaxWidthPx.
  const double margins = 2.0 * kSideMarginPx;
  const double wanted = kAutoRobotPx / s.robots.radius_m * s.arena.width_m + margins;
  return static_cast<int>(std::clamp(std::ceil(wanted), 800.0, static_cast<double>(kAutoMaxWidthPx)));
}

SnapshotFrame snapshot_frame(const Scenario& s, const SnapshotStyle& style) {
  const Page page = Page::of(s, snapshot_width_px(s, style));
  return {page.width, page.height, page.left, page.top, page.ppm, s.arena.height_m};
}

std::string render_snapshot(const Scenario& s, const World& w, int minute, ImageFormat format,
                            const SnapshotStyle& style) {
  const Page page = Page::of(s, snapshot_width_px(s, style));
  std::string bytes;
  SurfacePtr surface;
  switch (format) {
    case ImageFormat::kPng:
      surface.reset(
          cairo_image_surface_create(CAIRO_FORMAT_RGB24, static_cast<int>(page.width), static_cast<int>(page.height)));
      break;
    case ImageFormat::kSvg:
      surface.reset(cairo_svg_surface_create_for_stream(append_bytes, &bytes, page.width, page.height));
      break;
    case ImageFormat::kPdf:
      surface.reset(cairo_pdf_surface_create_for_stream(append_bytes, &bytes, page.width, page.height));
      break;
  }
  {
    ContextPtr cr(cairo_create(surface.get()));
    draw(cr.get(), s, w, minute, style, page);
    check_cairo(cairo_status(cr.get()), "drawing a snapshot");
  }
  if (format == ImageFormat::kPng)
    check_cairo(cairo_surface_write_to_png_stream(surface.get(), append_bytes, &bytes), "encoding a PNG");
  cairo_surface_finish(surface.get());
  check_cairo(cairo_surface_status(surface.get()), "writing a snapshot");
  return bytes;
}

SnapshotPixels render_snapshot_pixels(const Scenario& s, const World& w, int minute, const SnapshotStyle& style) {
  const Page page = Page::of(s, std::clamp(style.width_px, kMinWidthPx, kMaxWidthPx));
  SnapshotPixels out;
  out.width = static_cast<int>(page.width);
  out.height = static_cast<int>(page.height);
  SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, out.width, out.height));
  {
    ContextPtr cr(cairo_create(surface.get()));
    draw(cr.get(), s, w, minute, style, page);
    check_cairo(cairo_status(cr.get()), "drawing a snapshot");
  }
  cairo_surface_flush(surface.get());
  check_cairo(cairo_surface_status(surface.get()), "drawing a snapshot");
  // CAIRO_FORMAT_RGB24: one native-endian 32-bit word per pixel, 0x00RRGGBB, rows `stride` bytes apart.
  const unsigned char* data = cairo_image_surface_get_data(surface.get());
  const int stride = cairo_image_surface_get_stride(surface.get());
  out.rgba.resize(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height) * 4);
  std::uint8_t* p = out.rgba.data();
  for (int y = 0; y < out.height; ++y) {
    const unsigned char* row = data + static_cast<std::ptrdiff_t>(y) * stride;
    for (int x = 0; x < out.width; ++x) {
      std::uint32_t word;
      std::memcpy(&word, row + 4 * x, 4);
      *p++ = static_cast<std::uint8_t>(word >> 16);
      *p++ = static_cast<std::uint8_t>(word >> 8);
      *p++ = static_cast<std::uint8_t>(word);
      *p++ = 255;
    }
  }
  return out;
}

}  // namespace stigmergy
