// Snapshots: a hand-made world drawn and read back pixel by pixel.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "png_pixels.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/render.hpp"
#include "test_world.hpp"

namespace stigmergy {
namespace {

using testing::hand_made;
using testing::HandMade;
using testing::Png;

// Robot 1 at the lower left facing +x; robot 2 at the upper right facing +y, holding puck 6. Pucks 0-2 are a
// cluster of three (largest: first colour), 3 and 4 lie on one another (a stack, the second colour), 5 alone.
HandMade scene() {
  HandMade h =
      hand_made(paper_scenario(), {{0.25, 0.25, 0.0}, {0.65, 0.6, 0.5 * std::numbers::pi}},
                {{0.70, 0.20}, {0.74, 0.20}, {0.78, 0.20}, {0.30, 0.75}, {0.30, 0.75}, {0.15, 0.50}, {0.0, 0.0}});
  testing::hold_puck(h.world, 1, 6);
  return h;
}

::testing::AssertionResult same(Rgb got, Rgb want) {
  if (got == want) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "rgb(" << +got.r << "," << +got.g << "," << +got.b << ") instead of rgb("
                                       << +want.r << "," << +want.g << "," << +want.b << ")";
}

TEST(Snapshot, PngHasTheFramesSizeAndTheColoursOfWhatIsWhere) {
  const HandMade h = scene();
  const SnapshotFrame f = snapshot_frame(h.scenario);
  const Png png(render_snapshot(h.scenario, h.world, 7, ImageFormat::kPng));
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png.width(), 800);
  EXPECT_EQ(png.height(), static_cast<int>(std::ceil(f.height)));
  EXPECT_GT(png.height(), png.width());  // the title and the legend add bands to the square arena
  auto at = [&](double x_m, double y_m) { return png.at(f.x_px(x_m), f.y_px(y_m)); };
  // The largest cluster in the first colour; its middle puck has neighbours on both sides.
  EXPECT_TRUE(same(at(0.74, 0.20), kClusterColours[0]));
  EXPECT_TRUE(same(at(0.15, 0.50), kSingletonColour));
  // Robot centres keep the body's colour (the heading line starts off the centre).
  EXPECT_TRUE(same(at(0.25, 0.25), kRobotColour));
  EXPECT_TRUE(same(at(0.65, 0.60), kRobotColour));
  // The held puck, at the scoop centre R + r_puck ahead of robot 2, is a cluster of its own (SPEC 6).
  EXPECT_TRUE(same(at(0.65, 0.60 + 0.036 + 0.015), kSingletonColour));
  EXPECT_TRUE(same(at(0.45, 0.45), kFloorColour));
  EXPECT_TRUE(same(at(0.85, 0.85), kFloorColour));
  // Outside the walls: the page's white; on a wall: dark.
  EXPECT_TRUE(same(png.at(4, f.top + 100), Rgb{255, 255, 255}));
  const Rgb wall = png.at(f.left - 2, f.top + 100);
  EXPECT_LT(wall.r + wall.g + wall.b, 3 * 80);
}

TEST(Snapshot, AStackIsItsOwnClusterAndIsDrawnOffset) {
  const HandMade h = scene();
  const std::vector<int> colour = cluster_colour_index(h.scenario, h.world);
  ASSERT_EQ(colour.size(), 7u);
  EXPECT_EQ(colour[0], 0);
  EXPECT_EQ(colour[2], 0);
  EXPECT_EQ(colour[3], 1);  // two stacked pucks: a cluster of two, the second largest
  EXPECT_EQ(colour[4], 1);
  EXPECT_EQ(colour[5], -1);
  EXPECT_EQ(colour[6], -1);  // held
  const SnapshotFrame f = snapshot_frame(h.scenario);
  const Png png(render_snapshot(h.scenario, h.world, 0, ImageFormat::kPng));
  // The upper coin sits 2.5 px up and to the right; both coins have the stack's colour.
  EXPECT_TRUE(same(png.at(f.x_px(0.30), f.y_px(0.75)), kClusterColours[1]));
  EXPECT_TRUE(same(png.at(f.x_px(0.30) + 2.5, f.y_px(0.75) - 2.5), kClusterColours[1]));
}

TEST(Snapshot, SvgAndPdfAreWritten) {
  const HandMade h = scene();
  const std::string svg = render_snapshot(h.scenario, h.world, 0, ImageFormat::kSvg);
  EXPECT_TRUE(svg.starts_with("<?xml") || svg.starts_with("<svg")) << svg.substr(0, 40);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  const std::string pdf = render_snapshot(h.scenario, h.world, 0, ImageFormat::kPdf);
  EXPECT_TRUE(pdf.starts_with("%PDF-"));
  EXPECT_NE(pdf.find("%%EOF"), std::string::npos);
}

TEST(Snapshot, SensorsAddSectorsAndLeaveTheRobotCentres) {
  HandMade h = scene();
  SnapshotStyle style;
  style.sensors = true;
  const std::string plain = render_snapshot(h.scenario, h.world, 0, ImageFormat::kPng);
  const std::string sensed = render_snapshot(h.scenario, h.world, 0, ImageFormat::kPng, style);
  EXPECT_NE(plain, sensed);
  const SnapshotFrame f = snapshot_frame(h.scenario, style);
  const Png png(sensed);
  EXPECT_TRUE(same(png.at(f.x_px(0.25), f.y_px(0.25)), kRobotColour));
  // Inside robot 1's IR reach (R + ir_range = 0.108 m) straight ahead: tinted, no longer the bare floor.
  EXPECT_FALSE(same(png.at(f.x_px(0.25 + 0.08), f.y_px(0.25)), kFloorColour));
}

TEST(Snapshot, DrawingReadsTheWorldOnly) {
  HandMade h = scene();
  const std::vector<double> x = h.world.puck_x, y = h.world.puck_y;
  const std::vector<int> holder = h.world.puck_holder;
  const double theta = h.world.robots[1].theta_rad;
  SnapshotStyle style;
  style.sensors = true;
  (void)render_snapshot(h.scenario, h.world, 0, ImageFormat::kSvg, style);
  EXPECT_EQ(h.world.puck_x, x);
  EXPECT_EQ(h.world.puck_y, y);
  EXPECT_EQ(h.world.puck_holder, holder);
  EXPECT_EQ(h.world.robots[1].theta_rad, theta);
  EXPECT_EQ(h.world.step, 0);
}

TEST(Snapshot, RenderingIsDeterministic) {
  const HandMade h = scene();
  EXPECT_EQ(render_snapshot(h.scenario, h.world, 3, ImageFormat::kPng),
            render_snapshot(h.scenario, h.world, 3, ImageFormat::kPng));
}

TEST(Snapshot, FileNamesSortByMinute) {
  EXPECT_EQ(snapshot_file_name(0, ImageFormat::kPng), "snapshot-00.png");
  EXPECT_EQ(snapshot_file_name(6, ImageFormat::kSvg), "snapshot-06.svg");
  EXPECT_EQ(snapshot_file_name(16, ImageFormat::kPdf), "snapshot-16.pdf");
  EXPECT_EQ(snapshot_file_name(120, ImageFormat::kPng), "snapshot-120.png");
}

TEST(Snapshot, FormatListsAreChecked) {
  const std::vector<ImageFormat> all = parse_image_formats("pdf,png,svg,png", "--snapshot-formats");
  EXPECT_EQ(all, (std::vector<ImageFormat>{ImageFormat::kPdf, ImageFormat::kPng, ImageFormat::kSvg}));
  EXPECT_THROW(parse_image_formats("png,jpeg", "--snapshot-formats"), InputError);
  EXPECT_THROW(parse_image_formats("", "--snapshot-formats"), InputError);
  try {
    parse_image_formats("gif", "--snapshot-formats");
  } catch (const InputError& e) {
    EXPECT_EQ(e.problems().at(0).where, "--snapshot-formats");
  }
}

}  // namespace
}  // namespace stigmergy
