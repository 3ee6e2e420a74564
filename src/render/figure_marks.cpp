// Category ticks and beyond-cap markers, the same in every figure script.
#include "render/figure_marks.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "render/gnuplot.hpp"

namespace stigmergy {

namespace {

// DejaVu Sans's advance per character, in ems, a little over what gnuplot's pngcairo measured: 0.69 for
// "claim 4 (immune 2 robots)" at 12 pt, 0.64 for digits and for factor keys at 10 pt.
constexpr double kCharEm = 0.7;
constexpr double kTicGapPx = 8.0;
constexpr std::size_t kMaxTicLines = 3;
// The marker's size: gnuplot's SVG terminal draws a triangle half as large again as pngcairo does at one
// pointsize, so each gets its own (about 10 px wide in both); `format` is terminal_loop_head's loop variable.
constexpr const char* kBeyondCapSize = "(format eq \"svg\" ? 0.85 : 1.4)";

int widest_px(const std::vector<AxisTick>& ticks, double font_pt) {
  int widest = 0;
  for (const AxisTick& t : ticks) widest = std::max(widest, text_px(t.label, font_pt));
  return widest;
}

double px_per_unit(const AxisSpan& span) { return span.hi > span.lo ? span.px / (span.hi - span.lo) : span.px; }

// The closest two ticks, in pixels.
double closest_px(const std::vector<AxisTick>& ticks, const AxisSpan& span) {
  std::vector<double> at;
  for (const AxisTick& t : ticks) at.push_back(t.at);
  std::sort(at.begin(), at.end());
  double gap = INFINITY;
  for (std::size_t i = 1; i < at.size(); ++i) gap = std::min(gap, at[i] - at[i - 1]);
  return gap * px_per_unit(span);
}

// `label` in lines of at most `width_px`, broken after the characters that part a file's or a key's words;
// empty when a piece is wider still or more than kMaxTicLines are needed.
std::vector<std::string> broken(const std::string& label, double width_px, double font_pt) {
  std::vector<std::string> pieces{""};
  for (char c : label) {
    pieces.back() += c;
    if (c == '-' || c == '_' || c == '.' || c == '/' || c == ' ') pieces.emplace_back();
  }
  std::vector<std::string> lines{""};
  for (const std::string& piece : pieces) {
    if (text_px(piece, font_pt) > width_px) return {};
    if (!lines.back().empty() && text_px(lines.back() + piece, font_pt) > width_px) lines.emplace_back();
    lines.back() += piece;
  }
  if (lines.size() > kMaxTicLines) return {};
  return lines;
}

}  // namespace

int text_px(const std::string& text, double font_pt) {
  int chars = 0;
  for (unsigned char c : text) chars += (c & 0xc0) != 0x80 ? 1 : 0;  // code points, not bytes
  return static_cast<int>(std::ceil(chars * kCharEm * font_pt));
}

bool tics_fit(const std::vector<AxisTick>& ticks, const AxisSpan& span, double font_pt) {
  return ticks.size() < 2 || widest_px(ticks, font_pt) + kTicGapPx <= closest_px(ticks, span);
}

AxisTics axis_tics(const std::string& axis, const std::vector<AxisTick>& ticks, const AxisSpan& span,
                   double font_pt) {
  AxisTics out;
  const double line_px = 1.25 * font_pt;
  std::vector<std::string> labels;
  for (const AxisTick& t : ticks) labels.push_back(t.label);
  std::string rotation = " norotate";
  out.height_px = static_cast<int>(std::ceil(line_px + 6));
  if (!tics_fit(ticks, span, font_pt)) {
    const double width = closest_px(ticks, span) - kTicGapPx;
    std::size_t lines = 1;
    std::vector<std::string> all;
    for (const std::string& l : labels) {
      const std::vector<std::string> parts = broken(l, width, font_pt);
      if (parts.empty()) {
        all.clear();
        break;
      }
      lines = std::max(lines, parts.size());
      all.push_back(fmt::format("{}", fmt::join(parts, "\n")));
    }
    if (!all.empty()) {
      labels = all;
      out.lines = static_cast<int>(lines);
      out.height_px = static_cast<int>(std::ceil(static_cast<double>(lines) * line_px + 6));
    } else {  // rotated about each label's right end, which reaches left and down by its width
      rotation = " rotate by 30 right";
      double reach = 0.0;
      for (const AxisTick& t : ticks)
        reach = std::max(reach, text_px(t.label, font_pt) * std::cos(M_PI / 6) - (t.at - span.lo) * px_per_unit(span));
      out.height_px = static_cast<int>(std::ceil(widest_px(ticks, font_pt) * std::sin(M_PI / 6) + line_px + 6));
      out.overhang_px = static_cast<int>(std::ceil(reach));
    }
  }
  std::vector<std::string> items;
  for (std::size_t i = 0; i < ticks.size(); ++i)
    items.push_back(fmt::format("{} {}", gp_string(labels[i]), ticks[i].at));
  out.commands = fmt::format("  set {}tics ({}){}\n", axis, fmt::join(items, ", "), rotation);
  return out;
}

std::string shared_directory(const std::vector<std::string>& labels) {
  if (labels.size() < 2) return {};
  std::string prefix = labels.front().substr(0, labels.front().rfind('/') + 1);
  for (const std::string& l : labels)
    while (!prefix.empty() && !l.starts_with(prefix)) {  // back to the directory above
      const std::size_t slash = prefix.size() >= 2 ? prefix.rfind('/', prefix.size() - 2) : std::string::npos;
      prefix = slash == std::string::npos ? std::string() : prefix.substr(0, slash + 1);
    }
  for (const std::string& l : labels)
    if (l.size() == prefix.size()) return {};  // a label that is the directory itself
  return prefix;
}

std::string cap_line(const std::string& cap_expr) {
  return fmt::format(
      "  set arrow 101 from graph 0, first {0} to graph 1, first {0} nohead dt 2 lw 1.2 lc rgb \"#7f7f7f\" back\n"
      "  set label 102 \"cap\" at graph 1, first {0} left offset 0.5,0 font \",9\" tc rgb \"#555555\"\n",
      cap_expr);
}

std::string unset_cap_line() { return "  unset arrow 101\n  unset label 102\n"; }

std::string beyond_cap_term(const std::string& data, const std::string& x_expr, const std::string& cap_expr,
                            const std::string& low_expr, const std::string& colour) {
  return fmt::format("{} using ({}):({}):({}):({}) with yerrorbars pt {} ps {} lw 1 lc rgb \"{}\" notitle",
                     gp_string(data), x_expr, cap_expr, low_expr, cap_expr, kBeyondCapPointType, kBeyondCapSize, colour);
}

std::string beyond_cap_key_text(int cap_minutes, const std::string& what) {
  return fmt::format("{} beyond the {}-min cap", what, cap_minutes);
}

std::string beyond_cap_key(int cap_minutes, const std::string& what) {
  return fmt::format("NaN with points pt {} ps {} lc rgb \"#555555\" title {}", kBeyondCapPointType, kBeyondCapSize,
                     gp_string(beyond_cap_key_text(cap_minutes, what)));
}

std::string screen_x(int px, int width) { return fmt::format("{:.4f}", static_cast<double>(px) / width); }
std::string screen_y(int px_from_top, int height) {
  return fmt::format("{:.4f}", 1.0 - static_cast<double>(px_from_top) / height);
}

}  // namespace stigmergy
