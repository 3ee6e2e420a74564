// Figures by gnuplot from small fixed CSV files, and the picture files of `stigmergy run` and `stigmergy plot`.
#include <cairo.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <set>
#include <string_view>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "cli.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/render.hpp"

namespace stigmergy {
namespace {

namespace fs = std::filesystem;
using testing::read_file;
using testing::run_cli;
using testing::write_file;

class PlotTest : public testing::CliTest {};

// A PNG that cairo loads and that holds more than one colour (not a blank canvas).
void expect_png_figure(const fs::path& path) {
  SCOPED_TRACE(path.string());
  ASSERT_TRUE(fs::exists(path));
  const std::string bytes = read_file(path);
  ASSERT_GE(bytes.size(), 8u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  ASSERT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
  cairo_surface_flush(s);
  const int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s);
  const int stride = cairo_image_surface_get_stride(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  std::set<std::uint32_t> colours;
  for (int y = 0; y < h && colours.size() < 3; y += 3)
    for (int x = 0; x < w && colours.size() < 3; x += 3) {
      std::uint32_t word;
      std::memcpy(&word, data + y * stride + x * 4, 4);
      colours.insert(word & 0xffffffu);
    }
  EXPECT_GT(w, 100);
  EXPECT_GT(h, 100);
  EXPECT_GE(colours.size(), 3u) << "blank figure";
  cairo_surface_destroy(s);
}

void expect_svg_figure(const fs::path& path) {
  SCOPED_TRACE(path.string());
  ASSERT_TRUE(fs::exists(path));
  const std::string text = read_file(path);
  EXPECT_TRUE(text.starts_with("<?xml") || text.starts_with("<svg")) << text.substr(0, 40);
  EXPECT_NE(text.find("</svg>"), std::string::npos);
  EXPECT_NE(text.find("<path"), std::string::npos);  // something drawn
}

int gnuplot_in(const fs::path& dir, const std::string& script) {
  const std::string command = "cd '" + dir.string() + "' && gnuplot " + script + " >/dev/null 2>&1";
  return std::system(command.c_str());
}

constexpr const char* kMinutesCsv =
    "minute,clusters,largest_cluster\n0,49,1\n1,41,4\n2,33,6\n3,24,9\n4,15,17\n5,9,28\n6,4,40\n7,1,49\n";

TEST_F(PlotTest, RunCurvesFromAFixedCsvAndTheirScriptRedrawsThem) {
  write_file(scratch_ / "minutes.csv", kMinutesCsv);
  write_run_figures(scratch_.string());
  expect_png_figure(scratch_ / "curves.png");
  expect_svg_figure(scratch_ / "curves.svg");
  const std::string gp = read_file(scratch_ / "curves.gp");
  EXPECT_NE(gp.find("\"minutes.csv\""), std::string::npos);
  EXPECT_EQ(gp.find(scratch_.string()), std::string::npos) << "the script must read its data by a relative path";
  // The kept script, run by hand in its directory, draws the same figure.
  const std::string png = read_file(scratch_ / "curves.png"), svg = read_file(scratch_ / "curves.svg");
  fs::remove(scratch_ / "curves.png");
  fs::remove(scratch_ / "curves.svg");
  ASSERT_EQ(gnuplot_in(scratch_, "curves.gp"), 0);
  EXPECT_EQ(read_file(scratch_ / "curves.png"), png);
  EXPECT_EQ(read_file(scratch_ / "curves.svg").size(), svg.size());
}

// curves.csv as `stigmergy reproduce` writes it (two controllers, two robot counts, a few minutes).
std::string small_curves_csv() {
  std::string csv =
      "controller,robots,minute,running,clusters_mean,clusters_median,clusters_p10,clusters_p90,largest_mean,"
      "largest_median,largest_p10,largest_p90\n";
  for (const char* c : {"rules", "immune"})
    for (int r : {1, 2})
      for (int m = 0; m <= 10; ++m) {
        const double med = std::max(1.0, 49.0 - m * (r + (c[0] == 'i' ? 4.0 : 2.0)));
        csv +=
            fmt::format("{},{},{},4,{},{},{},{},{},{},{},{}\n", c, r, m, med, med, std::max(1.0, med - 4),
                        std::min(49.0, med + 5), 50 - med, 50 - med, std::max(1.0, 46 - med), std::min(49.0, 55 - med));
      }
  return csv;
}

TEST_F(PlotTest, ReproduceFiguresFromAFixedCsvOnePerMeasure) {
  write_file(scratch_ / "curves.csv", small_curves_csv());
  write_reproduce_figures(scratch_.string());
  for (const char* name : {"clusters", "largest"}) {
    expect_png_figure(scratch_ / (std::string(name) + ".png"));
    expect_svg_figure(scratch_ / (std::string(name) + ".svg"));
    const std::string gp = read_file(scratch_ / (std::string(name) + ".gp"));
    EXPECT_NE(gp.find("\"curves.csv\""), std::string::npos);
    EXPECT_NE(gp.find("filledcurves"), std::string::npos);  // the 10-90% band
    EXPECT_NE(gp.find("immune navigator"), std::string::npos);
    EXPECT_EQ(gp.find("sample_runs.csv"), std::string::npos) << "no per-run file: no thin lines";
  }
  const std::string png = read_file(scratch_ / "largest.png");
  fs::remove(scratch_ / "largest.png");
  ASSERT_EQ(gnuplot_in(scratch_, "largest.gp"), 0);
  EXPECT_EQ(read_file(scratch_ / "largest.png"), png);
}

TEST_F(PlotTest, ReproduceFiguresDrawThinLinesWhenPerRunCurvesExist) {
  write_file(scratch_ / "curves.csv", small_curves_csv());
  std::string runs = "controller,robots,run,minute,clusters,largest_cluster\n";
  for (int run = 0; run < 2; ++run) {
    for (int m = 0; m <= 10; ++m) runs += fmt::format("immune,2,{},{},{},{}\n", run, m, 49 - 4 * m - run, 1 + 4 * m);
    runs += "\n";
  }
  write_file(scratch_ / "sample_runs.csv", runs);
  write_reproduce_figures(scratch_.string());
  EXPECT_NE(read_file(scratch_ / "clusters.gp").find("sample_runs.csv"), std::string::npos);
  expect_png_figure(scratch_ / "clusters.png");
}

TEST_F(PlotTest, CurvesCsvWithoutTheNeededColumnsIsBadInput) {
  write_file(scratch_ / "curves.csv", "controller,robots,minute\nrules,1,0\n");
  EXPECT_THROW(write_reproduce_figures(scratch_.string()), InputError);
}

TEST_F(PlotTest, RunWritesSnapshotsAndPlotRedrawsThemIdentically) {
  const fs::path out = scratch_ / "run";
  const auto r = run_cli({"run", "--controller", "random", "--robots", "2", "--seed", "5", "--max-minutes", "3",
                          "--out", out.string(), "--snapshots", "0,2,40", "--snapshot-formats", "png,svg,pdf"},
                         scratch_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("snapshot at minute 40 not drawn"), std::string::npos) << r.err;
  for (const char* name : {"minutes.csv", "pucks.csv", "robots.csv", "trajectory.csv", "puck_events.csv", "run.json",
                           "curves.gp", "curves.png", "curves.svg", "report.html", "snapshot-00.png", "snapshot-00.svg",
                           "snapshot-00.pdf", "snapshot-02.png", "snapshot-02.svg"})
    EXPECT_TRUE(fs::exists(out / name)) << name;
  EXPECT_FALSE(fs::exists(out / "snapshot-40.png"));
  EXPECT_TRUE(read_file(out / "robots.csv").starts_with(kRobotsCsvHeader));
  EXPECT_TRUE(read_file(out / "trajectory.csv").starts_with(kTrajectoryCsvHeader));
  expect_png_figure(out / "snapshot-02.png");
  expect_png_figure(out / "curves.png");

  // From the files alone, the same pictures, byte for byte: the CSV files keep every coordinate exactly.
  const std::string snapshot = read_file(out / "snapshot-02.png");
  const std::string curves = read_file(out / "curves.png");
  fs::remove(out / "snapshot-02.png");
  fs::remove(out / "curves.png");
  fs::remove(out / "report.html");
  const auto p = run_cli({"plot", out.string(), "--snapshot-formats", "png"}, scratch_);
  ASSERT_EQ(p.status, 0) << p.err;
  EXPECT_EQ(read_file(out / "snapshot-02.png"), snapshot);
  EXPECT_EQ(read_file(out / "curves.png"), curves);
  EXPECT_TRUE(fs::exists(out / "report.html"));

  // Other minutes on request; one the run never reached is a note, not an error.
  const auto q = run_cli({"plot", out.string(), "--snapshots", "1,9", "--snapshot-sensors"}, scratch_);
  ASSERT_EQ(q.status, 0) << q.err;
  EXPECT_TRUE(fs::exists(out / "snapshot-01.png"));
  EXPECT_NE(q.err.find("minute 9 not drawn"), std::string::npos) << q.err;
}

TEST_F(PlotTest, ReportIsSelfContainedAndSmall) {
  const fs::path out = scratch_ / "run";
  const auto r = run_cli({"run", "--controller", "random", "--seed", "2", "--max-minutes", "2", "--out", out.string(),
                          "--snapshots", "0,2"},
                         scratch_);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string html = read_file(out / "report.html");
  EXPECT_LT(html.size(), 5u << 20);
  EXPECT_TRUE(html.starts_with("<!DOCTYPE html>"));
  EXPECT_NE(html.find("data:image/png;base64,"), std::string::npos);      // the snapshots
  EXPECT_NE(html.find("data:image/svg+xml;base64,"), std::string::npos);  // the curves
  EXPECT_NE(html.find("id=\"replay-data\""), std::string::npos);
  for (const char* external : {"src=\"http", "href=\"http", "src=\"//", "<link", "@import", "url(http"})
    EXPECT_EQ(html.find(external), std::string::npos) << external;
}

// The images report.html embeds, decoded from their data URIs, in page order.
std::vector<std::string> embedded_pngs(const std::string& html) {
  static constexpr std::string_view kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::vector<std::string> out;
  const std::string tag = "data:image/png;base64,";
  for (std::size_t at = html.find(tag); at != std::string::npos; at = html.find(tag, at + 1)) {
    std::string bytes;
    unsigned bits = 0, value = 0;
    for (std::size_t i = at + tag.size(); i < html.size() && kAlphabet.find(html[i]) != std::string::npos; ++i) {
      value = value << 6 | static_cast<unsigned>(kAlphabet.find(html[i]));
      bits += 6;
      if (bits >= 8) {
        bits -= 8;
        bytes += static_cast<char>(value >> bits & 0xff);
      }
    }
    out.push_back(bytes);
  }
  return out;
}

// A PNG's width and height from its header (the IHDR chunk, big-endian at bytes 16-23).
std::pair<int, int> png_size(const std::string& png) {
  auto word = [&](std::size_t at) {
    unsigned v = 0;
    for (std::size_t k = 0; k < 4; ++k) v = v << 8 | static_cast<unsigned char>(png.at(at + k));
    return static_cast<int>(v);
  };
  return {word(16), word(20)};
}

// Issue 11: 4,000 px swarm snapshots made a report of 21.6 MB. A snapshot wider than 1,600 px is embedded
// scaled down to that width (the file beside the report keeps its size, and the caption links it); a
// narrower one is embedded as its own bytes.
TEST_F(PlotTest, ReportEmbedsWideSnapshotsScaledDown) {
  const fs::path out = scratch_ / "run";
  const auto r = run_cli({"run", "--controller", "random", "--seed", "2", "--max-minutes", "1", "--out", out.string(),
                          "--snapshots", "0,1", "--snapshot-width", "3000"},
                         scratch_);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string full = read_file(out / "snapshot-01.png");
  ASSERT_EQ(png_size(full).first, 3000);
  std::vector<std::string> images = embedded_pngs(read_file(out / "report.html"));
  ASSERT_EQ(images.size(), 2u);
  const auto [w, h] = png_size(images[1]);
  EXPECT_EQ(w, 1600);
  EXPECT_EQ(h, static_cast<int>(std::lround(png_size(full).second * (1600.0 / 3000.0))));
  EXPECT_LT(images[1].size(), full.size());
  EXPECT_NE(read_file(out / "report.html").find("<a href=\"snapshot-01.png\">"), std::string::npos);
  const fs::path image = scratch_ / "embedded.png";  // a PNG Cairo reads, with a drawing in it
  write_file(image, images[1]);
  expect_png_figure(image);

  const auto p = run_cli({"plot", out.string(), "--snapshot-width", "1000"}, scratch_);
  ASSERT_EQ(p.status, 0) << p.err;
  images = embedded_pngs(read_file(out / "report.html"));
  ASSERT_EQ(images.size(), 2u);
  EXPECT_EQ(images[1], read_file(out / "snapshot-01.png"));
  EXPECT_EQ(png_size(images[1]).first, 1000);
}

TEST_F(PlotTest, SnapshotsWithoutOutIsBadInput) {
  const auto r = run_cli({"run", "--max-minutes", "1", "--snapshots", "0"}, scratch_);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--snapshots"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
}

TEST_F(PlotTest, BadPictureOptionsAreBadInputBeforeAnythingIsWritten) {
  const fs::path out = scratch_ / "never";
  for (const std::vector<std::string>& extra : {std::vector<std::string>{"--snapshots", "-1"},
                                                {"--snapshot-formats", "gif"},
                                                {"--trajectory-period", "0.005"},
                                                {"--trajectory-period", "7"}}) {
    std::vector<std::string> args{"run", "--max-minutes", "1", "--out", out.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = run_cli(args, scratch_);
    EXPECT_EQ(r.status, 2) << extra[0] << " " << extra[1] << ": " << r.err;
    EXPECT_NE(r.err.find(extra[0]), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(PlotTest, PlotOfADirectoryWithoutOutputsIsBadInput) {
  const auto r = run_cli({"plot", scratch_.string()}, scratch_);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("minutes.csv"), std::string::npos) << r.err;
}

TEST_F(PlotTest, MissingGnuplotNamesItsPackage) {
  write_file(scratch_ / "minutes.csv", kMinutesCsv);
  write_file(scratch_ / "run.json", "{\"controller\": \"random\", \"robots\": 1, \"seed\": 1}\n");
  // The binary by its full path, with a PATH where no gnuplot can be found.
  const std::string command = "PATH=/nonexistent '" + std::string(STIGMERGY_BINARY) + "' plot '" + scratch_.string() +
                              "' >/dev/null 2>'" + (scratch_ / "err.txt").string() + "'";
  const int raw = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(raw));
  EXPECT_EQ(WEXITSTATUS(raw), 2);
  EXPECT_NE(read_file(scratch_ / "err.txt").find("gnuplot-nox"), std::string::npos) << read_file(scratch_ / "err.txt");
  EXPECT_FALSE(fs::exists(scratch_ / "curves.png"));
}

// README: --no-figures skips the figures and the report (issue 23: report.html was written all the same).
TEST_F(PlotTest, RunWithoutFiguresNeedsNoGnuplotAndWritesNoReport) {
  const fs::path out = scratch_ / "run";
  const std::string command = "PATH=/nonexistent '" + std::string(STIGMERGY_BINARY) +
                              "' run --max-minutes 1 --no-figures --out '" + out.string() + "' >/dev/null 2>&1";
  const int raw = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(raw));
  EXPECT_EQ(WEXITSTATUS(raw), 0);
  EXPECT_TRUE(fs::exists(out / "run.json"));
  EXPECT_FALSE(fs::exists(out / "report.html"));
  EXPECT_FALSE(fs::exists(out / "curves.png"));
}

// A run with its figures, then one without into the same directory: the first one's report and curves go,
// since they would show another run than the files beside them.
TEST_F(PlotTest, RunWithoutFiguresRemovesAnEarlierRunsReport) {
  const fs::path out = scratch_ / "run";
  ASSERT_EQ(run_cli({"run", "--max-minutes", "1", "--out", out.string()}, scratch_).status, 0);
  ASSERT_TRUE(fs::exists(out / "report.html"));
  ASSERT_TRUE(fs::exists(out / "curves.png"));
  const testing::CliResult r = run_cli({"run", "--max-minutes", "1", "--seed", "2", "--no-figures", "--out", out.string()}, scratch_);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(out / "run.json"));
  for (const char* name : {"report.html", "curves.png", "curves.svg", "curves.gp"})
    EXPECT_FALSE(fs::exists(out / name)) << name;
}

}  // namespace
}  // namespace stigmergy
