// What every figure script of ours draws the same way, for any figure code to call (the sweep's figures; the
// calibration's should too): an axis that names its categories, and a value the cap hid drawn at the cap.
#pragma once

#include <string>
#include <vector>

namespace stigmergy {

// A labelled position on an axis: a category at its index, or a factor's value where it lies.
struct AxisTick {
  double at = 0.0;
  std::string label;
};

// About how many pixels `text` takes at `font_pt` in DejaVu Sans (gnuplot's cairo terminals at 72 dpi):
// enough to decide whether labels fit side by side, not to place them.
int text_px(const std::string& text, double font_pt);

// The extent of an axis: its range in data units and its length in pixels.
struct AxisSpan {
  double lo = 0.0, hi = 1.0;
  int px = 600;
};

// `set xtics (...)` (or x2tics: `axis`) naming each tick, explicitly: the labels must not come from a plot's
// `using ...:xtic(strcol(...))`, which gnuplot evaluates for the rows a selector rejects too, so that at their
// NaN positions they overwrite the real labels (the figures of issue 26 named other factors' values or
// nothing). Labels too wide to stand side by side are broken into up to three lines after a '-', '_', '.',
// '/' or space, and rotated by 30 degrees when even that does not fit.
struct AxisTics {
  std::string commands;  // "  set xtics (...) ...\n"
  int height_px = 0;     // what the labels take below (or above) the axis
  int overhang_px = 0;   // how far a label reaches left of the axis's start
  int lines = 1;         // of the longest label: gnuplot sets the axis's label one line below the ticks
                         // whatever their height, so a caller moves it down by lines - 1
};
AxisTics axis_tics(const std::string& axis, const std::vector<AxisTick>& ticks, const AxisSpan& span,
                   double font_pt = 12);

// Whether the labels stand side by side on one line each.
bool tics_fit(const std::vector<AxisTick>& ticks, const AxisSpan& span, double font_pt = 12);

// The directory every label starts with ("networks/" of "networks/a.toml" and "networks/b.toml"), or "":
// the figures name files without it and say it once in the axis's label.
std::string shared_directory(const std::vector<std::string>& labels);

// A value beyond the cap (a median the runs did not reach) is drawn at the cap as a filled triangle pointing
// up, with its interval's known lower end as a bar below it: never left out. The cap itself is a dashed line.
constexpr int kBeyondCapPointType = 9;  // gnuplot's filled upward triangle (#gpPt8 in an SVG)

// The dashed line at y = cap across the plot and a "cap" label just right of it (tags 101, 102; undone by
// unset_cap_line()).
std::string cap_line(const std::string& cap_expr);
std::string unset_cap_line();

// The plot term of the markers, inside terminal_loop_head's loop (whose `format` sizes them): `x_expr` is the
// x of a row beyond the cap (NaN otherwise), `low_expr` the lower end of its interval (the cap when unknown).
std::string beyond_cap_term(const std::string& data, const std::string& x_expr, const std::string& cap_expr,
                            const std::string& low_expr, const std::string& colour);

// The key's entry saying what the marker means, and its text.
std::string beyond_cap_key(int cap_minutes, const std::string& what = "median");
std::string beyond_cap_key_text(int cap_minutes, const std::string& what = "median");

// A position in pixels of a figure (from its left, or from its top) as gnuplot's screen coordinate, for
// `set lmargin at screen ...`, `set key at screen ...`: the layouts are worked out in pixels.
std::string screen_x(int px, int width);
std::string screen_y(int px_from_top, int height);

}  // namespace stigmergy
