// The shared pieces of our figure scripts against hand-worked cases: category ticks that fit, break or
// rotate; the directory a set of files shares; the beyond-cap marker's term and key.
#include "render/figure_marks.hpp"

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace stigmergy {
namespace {

TEST(FigureMarks, CategoriesThatFitAreNamedOnOneLine) {
  const std::vector<AxisTick> ticks{{0, "random"}, {1, "rules"}, {2, "immune"}};
  const AxisTics t = axis_tics("x", ticks, {-0.5, 2.5, 600});  // 200 px a category
  EXPECT_EQ(t.commands, "  set xtics (\"random\" 0, \"rules\" 1, \"immune\" 2) norotate\n");
  EXPECT_EQ(t.lines, 1);
  EXPECT_EQ(t.overhang_px, 0);
  EXPECT_TRUE(tics_fit(ticks, {-0.5, 2.5, 600}));
  // At 40 px a category "random" (6 characters, about 51 px at 12 pt) no longer fits.
  EXPECT_FALSE(tics_fit(ticks, {-0.5, 2.5, 120}));
}

TEST(FigureMarks, LongCategoriesBreakAfterTheirWordsOrRotate) {
  // 26 characters of about 8.4 px: 219 px, in 170 px a category: two lines, broken after a '-'.
  const std::vector<AxisTick> files{{0, "tsankova-topalov-1999.toml"}, {1, "b.toml"}};
  const AxisTics t = axis_tics("x", files, {-0.5, 1.5, 340});
  EXPECT_EQ(t.commands, "  set xtics (\"tsankova-topalov-\\n1999.toml\" 0, \"b.toml\" 1) norotate\n");
  EXPECT_EQ(t.lines, 2);
  EXPECT_GT(t.height_px, axis_tics("x", {{0, "a"}, {1, "b"}}, {-0.5, 1.5, 300}).height_px);
  // A word wider than the room has no place to break: rotated, and reaching left of the axis's start.
  const std::vector<AxisTick> words{{0, "supercalifragilistic"}, {1, "expialidocious"}};
  const AxisTics r = axis_tics("x", words, {-0.5, 1.5, 120});
  EXPECT_NE(r.commands.find("rotate by 30 right"), std::string::npos) << r.commands;
  EXPECT_EQ(r.lines, 1);
  EXPECT_GT(r.overhang_px, 0);
  EXPECT_GT(r.height_px, 60);
}

TEST(FigureMarks, TheDirectoryFilesShareIsSaidOnce) {
  EXPECT_EQ(shared_directory({"networks/a.toml", "networks/b.toml"}), "networks/");
  EXPECT_EQ(shared_directory({"../networks/x/a.toml", "../networks/y/b.toml"}), "../networks/");
  EXPECT_EQ(shared_directory({"a.toml", "b.toml"}), "");
  EXPECT_EQ(shared_directory({"/x/a", "y/b"}), "");
  EXPECT_EQ(shared_directory({"networks/", "networks/a.toml"}), "");  // a label that is the directory itself
  EXPECT_EQ(shared_directory({"networks/a.toml"}), "");                // one file: its name as it is
}

TEST(FigureMarks, ABeyondCapMarkerIsATriangleAtTheCapWithItsKey) {
  const std::string term = beyond_cap_term("response.csv", "beyond(\"all\", column(\"x\")) + 0", "cap",
                                           "or_else(\"median_ci_low\", cap)", "#1f77b4");
  EXPECT_NE(term.find("using (beyond(\"all\", column(\"x\")) + 0):(cap):(or_else(\"median_ci_low\", cap)):(cap) "
                      "with yerrorbars pt 9"),
            std::string::npos)
      << term;
  EXPECT_NE(term.find("notitle"), std::string::npos);
  EXPECT_EQ(beyond_cap_key_text(120), "median beyond the 120-min cap");
  EXPECT_NE(beyond_cap_key(120).find("pt 9"), std::string::npos);
  EXPECT_NE(beyond_cap_key(120).find("title \"median beyond the 120-min cap\""), std::string::npos);
  EXPECT_NE(cap_line("cap").find("first cap to graph 1, first cap nohead"), std::string::npos);
}

}  // namespace
}  // namespace stigmergy
