// Figures by gnuplot from small fixed CSV files, and the picture files of `stigmergy run` and `stigmergy plot`.
#include <cairo.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <string_view>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "cli.hpp"
#include "render/csv.hpp"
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

// ---- A sweep's figures (issue 26): categories named, a median beyond the cap drawn, the claims map's columns
// named by their factors' values ----

// The texts of a gnuplot SVG with where each is anchored: tick labels, key entries, labels.
struct SvgText {
  double x = 0.0, y = 0.0;
  std::string text;
};
std::vector<SvgText> svg_texts(const std::string& svg) {
  static const std::regex text(R"re(<g transform="translate\(([-0-9.]+),([-0-9.]+)\)[^>]*>\s*<text>([^<]*)</text>)re");
  std::vector<SvgText> out;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), text); it != std::sregex_iterator(); ++it)
    out.push_back({std::stod((*it)[1]), std::stod((*it)[2]), (*it)[3]});
  return out;
}
std::vector<SvgText> svg_texts_equal(const std::string& svg, const std::string& content) {
  std::vector<SvgText> out;
  for (const SvgText& t : svg_texts(svg))
    if (t.text == content) out.push_back(t);
  return out;
}

// Where the beyond-cap markers (gnuplot's point type 9, the filled upward triangle: #gpPt8) are drawn.
std::vector<std::pair<double, double>> svg_triangles(const std::string& svg) {
  static const std::regex use(R"re(<use xlink:href='#gpPt8' transform='translate\(([-0-9.]+),([-0-9.]+)\))re");
  std::vector<std::pair<double, double>> out;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), use); it != std::sregex_iterator(); ++it)
    out.push_back({std::stod((*it)[1]), std::stod((*it)[2])});
  return out;
}

// The size an SVG of gnuplot's declares, and the size of the PNG decoded: the same terminal size.
void expect_png_as_large_as_svg(const fs::path& png, const fs::path& svg) {
  SCOPED_TRACE(png.string());
  expect_png_figure(png);
  std::smatch m;
  const std::string text = read_file(svg);
  ASSERT_TRUE(std::regex_search(text, m, std::regex(R"re(<svg\s+width="(\d+)" height="(\d+)")re")));
  cairo_surface_t* s = cairo_image_surface_create_from_png(png.c_str());
  ASSERT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(s), std::stoi(m[1]));
  EXPECT_EQ(cairo_image_surface_get_height(s), std::stoi(m[2]));
  cairo_surface_destroy(s);
}

// A grid with a controller factor, claims = true and a 10-minute cap, which no setting's median reaches.
constexpr const char* kFigureSweep =
    "name = \"figures\"\nreplicates = 2\nmax_minutes = 10\nclaims = true\n"
    "[[factor]]\nkey = \"robots.speed_mps\"\nvalues = [0.05, 0.08]\n"
    "[[factor]]\nkey = \"sensors.sector_width_deg\"\nvalues = [30, 45]\n"
    "[[factor]]\nkey = \"controller\"\nvalues = [\"random\", \"rules\", \"immune\"]\n"
    "[[factor]]\nkey = \"robots.count\"\nvalues = [1, 2]\n";

TEST_F(PlotTest, ASweepsFiguresNameTheirCategoriesAndTheClaimsMapsColumns) {
  write_file(scratch_ / "figures.toml", kFigureSweep);
  const fs::path out = scratch_ / "figures";
  const auto r =
      run_cli({"sweep", (scratch_ / "figures.toml").string(), "--out", out.string(), "--jobs", "2"}, scratch_);
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* stem : {"response-controller", "response-robots.count", "response-robots.speed_mps",
                           "response-sensors.sector_width_deg", "interaction", "claims-map"}) {
    expect_svg_figure(out / (std::string(stem) + ".svg"));
    expect_png_as_large_as_svg(out / (std::string(stem) + ".png"), out / (std::string(stem) + ".svg"));
  }

  // The controller axis names random, rules and immune, left to right, in both panels; nothing else there.
  const std::string svg = read_file(out / "response-controller.svg");
  std::vector<double> xs;
  for (const char* c : {"random", "rules", "immune"}) {
    const std::vector<SvgText> at = svg_texts_equal(svg, c);
    ASSERT_EQ(at.size(), 2u) << c;  // panels (a) and (b)
    xs.push_back(at[0].x);
  }
  EXPECT_LT(xs[0], xs[1]);
  EXPECT_LT(xs[1], xs[2]);
  for (const char* other : {"0.05", "0.08", "30", "45"}) EXPECT_TRUE(svg_texts_equal(svg, other).empty()) << other;
  const std::string gp = read_file(out / "response-controller.gp");
  EXPECT_NE(gp.find("set xtics (\"random\" 0, \"rules\" 1, \"immune\" 2)"), std::string::npos) << gp;
  EXPECT_EQ(gp.find("xtic("), std::string::npos);

  // Every median beyond the cap is a triangle at the cap, over its setting's tick; the key says what it is.
  const Csv response = read_csv((out / "response.csv").string());
  int beyond = 0;
  for (const auto& row : response.rows)
    beyond += row[response.column("factor")] == "controller" && row[response.column("median_minutes")].empty();
  ASSERT_EQ(beyond, 3) << "the test wants every controller's median beyond the 10-minute cap";
  const auto triangles = svg_triangles(svg);
  ASSERT_EQ(triangles.size(), 3u + 1u);  // and the key's
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(triangles[i].first, xs[i], 1.0);  // one line: no need to set markers side by side
    EXPECT_NEAR(triangles[i].second, triangles[0].second, 0.01);
  }
  EXPECT_EQ(svg_texts_equal(svg, "median beyond the 10-min cap").size(), 1u);

  // The claims map: each column's values under it, an outer factor's once over its block, the group numbers
  // on top; every column of claims.csv checked.
  const std::string map = read_file(out / "claims-map.svg");
  const Csv claims = read_csv((out / "claims.csv").string());
  const std::vector<std::string> factors{"robots.speed_mps", "sensors.sector_width_deg"};
  ASSERT_EQ(claims.header[1], factors[0]);
  ASSERT_EQ(claims.header[2], factors[1]);
  std::map<int, std::vector<std::string>> values;
  for (std::size_t i = 0; i < claims.rows.size(); ++i)
    values[static_cast<int>(claims.number(i, 0))] = {claims.rows[i][1], claims.rows[i][2]};
  ASSERT_EQ(values.size(), 4u);
  std::vector<double> column_x;
  for (const auto& [g, v] : values) {
    const std::vector<SvgText> number = svg_texts_equal(map, std::to_string(g));
    ASSERT_EQ(number.size(), 1u) << "group " << g;
    column_x.push_back(number[0].x);
  }
  const double column_w = column_x[1] - column_x[0];
  ASSERT_GT(column_w, 20.0);
  for (std::size_t k = 0; k < factors.size(); ++k) {
    const std::vector<SvgText> name = svg_texts_equal(map, factors[k]);
    ASSERT_EQ(name.size(), 1u) << factors[k];
    for (const auto& [g, v] : values) {
      // The block: the columns around g that share its values of this factor and the ones before it.
      int a = g, b = g;
      auto same = [&](int h) {
        return values.count(h) && std::equal(v.begin(), v.begin() + k + 1, values[h].begin());
      };
      while (same(a - 1)) --a;
      while (same(b + 1)) ++b;
      bool found = false;
      for (const SvgText& t : svg_texts_equal(map, v[k]))
        found = found || (std::abs(t.y - name[0].y) < 2.0 && t.x >= column_x[a] - column_w / 2 &&
                          t.x <= column_x[b] + column_w / 2);
      EXPECT_TRUE(found) << factors[k] << " = " << v[k] << " under group " << g;
    }
  }
  EXPECT_EQ(svg_texts_equal(map, "robots.speed_mps").size(), 1u);
  EXPECT_EQ(svg_texts_equal(map, "0.05").size(), 1u) << "the outer factor's value once over its block";
  EXPECT_EQ(svg_texts_equal(map, "30").size(), 2u) << "the inner factor's under each of its columns";
  EXPECT_EQ(svg_texts_equal(map, "group (claims.csv)").size(), 1u);

  // The report: the figures in the file's order, each caption saying what it averages over.
  const std::string html = read_file(out / "report.html");
  std::size_t at = 0;
  for (const char* stem : {"response-robots.speed_mps", "response-sensors.sector_width_deg", "response-controller",
                           "response-robots.count", "interaction", "claims-map"}) {
    const std::size_t next = html.find(std::string("alt=\"") + stem + "\"", at);
    ASSERT_NE(next, std::string::npos) << stem << " missing or out of order";
    at = next;
  }
  EXPECT_NE(html.find("It averages over robots.speed_mps, sensors.sector_width_deg and robots.count: each point "
                      "pools the runs of every value of each. One line: all runs."),
            std::string::npos);
  EXPECT_NE(html.find("Here 3 of 3 medians lie beyond the cap."), std::string::npos);
  EXPECT_NE(html.find("main_effects.csv"), std::string::npos);
}

// From fixed CSV files: a median beyond the cap is drawn at the cap, for a categorical and a numeric factor;
// an interval open above ends at the cap; the script alone redraws the picture.
TEST_F(PlotTest, AMedianBeyondTheCapIsAMarkerAtTheCapNeverAbsent) {
  write_file(scratch_ / "design.csv", "point,controller,robots.count\n0,rules,1\n1,rules,2\n2,immune,1\n3,immune,2\n");
  write_file(scratch_ / "points.csv", "point,rmst_tau_minutes\n0,60\n1,60\n2,60\n3,60\n");
  write_file(scratch_ / "response.csv",
             "factor,value,x,group,runs,completed,share_completed,median_minutes,median_ci_low,median_ci_high,"
             "rmst_minutes,rmst_ci_low,rmst_ci_high\n"
             "controller,rules,0,all,8,6,0.75,20,15,30,25,20,30\n"
             "controller,immune,1,all,8,1,0.125,,45,,58,55,60\n"
             "robots.count,1,1,controller = rules,4,3,0.75,30,20,,35,25,45\n"
             "robots.count,2,2,controller = rules,4,3,0.75,12,10,14,15,12,18\n"
             "robots.count,1,1,controller = immune,4,0,0,,,,60,60,60\n"
             "robots.count,2,2,controller = immune,4,1,0.25,,40,,55,50,60\n");
  write_sweep_figures(scratch_.string());
  // controller: immune's median is beyond; rules' is not.
  const std::string c = read_file(scratch_ / "response-controller.svg");
  const auto ct = svg_triangles(c);
  ASSERT_EQ(ct.size(), 2u);  // immune's, and the key's
  ASSERT_EQ(svg_texts_equal(c, "immune").size(), 2u);
  EXPECT_NEAR(ct[0].first, svg_texts_equal(c, "immune")[0].x, 1.0);
  EXPECT_EQ(svg_texts_equal(c, "median beyond the 60-min cap").size(), 1u);
  // robots.count (numeric): immune's two are beyond, each at its value, side by side with rules' slot.
  const std::string n = read_file(scratch_ / "response-robots.count.svg");
  const auto nt = svg_triangles(n);
  ASSERT_EQ(nt.size(), 3u);
  const double x1 = svg_texts_equal(n, "1").front().x, x2 = svg_texts_equal(n, "2").front().x;
  EXPECT_NEAR(nt[0].first, x1, 13.0);
  EXPECT_NEAR(nt[1].first, x2, 13.0);
  EXPECT_NE(nt[0].first, x1) << "set beside the first line's place";
  EXPECT_NEAR(nt[0].second, nt[1].second, 0.01);
  // Open intervals end at the cap; the cap is in view.
  const std::string gp = read_file(scratch_ / "response-robots.count.gp");
  EXPECT_NE(gp.find("cap = 60"), std::string::npos);
  EXPECT_NE(gp.find("or_else(\"median_ci_high\", cap)"), std::string::npos);
  EXPECT_NE(gp.find("set yrange [0:cap * 1.08]"), std::string::npos);
  // No claims.csv, no effects.csv, no interaction.csv: those figures are not drawn.
  EXPECT_FALSE(fs::exists(scratch_ / "claims-map.svg"));
  EXPECT_FALSE(fs::exists(scratch_ / "interaction.svg"));
  // The kept script redraws the same picture.
  const std::string png = read_file(scratch_ / "response-robots.count.png");
  fs::remove(scratch_ / "response-robots.count.png");
  ASSERT_EQ(gnuplot_in(scratch_, "response-robots.count.gp"), 0);
  EXPECT_EQ(read_file(scratch_ / "response-robots.count.png"), png);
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

TEST_F(PlotTest, RunWithoutFiguresNeedsNoGnuplot) {
  const fs::path out = scratch_ / "run";
  const std::string command = "PATH=/nonexistent '" + std::string(STIGMERGY_BINARY) +
                              "' run --max-minutes 1 --no-figures --out '" + out.string() + "' >/dev/null 2>&1";
  const int raw = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(raw));
  EXPECT_EQ(WEXITSTATUS(raw), 0);
  EXPECT_TRUE(fs::exists(out / "report.html"));
  EXPECT_FALSE(fs::exists(out / "curves.png"));
}

}  // namespace
}  // namespace stigmergy
