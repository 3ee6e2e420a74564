// `stigmergy calibrate` through the real binary: its files and figures end to end; the determinism contracts
// (--jobs 1 against 2, a SIGKILL then --resume, mpirun -np 2 against --jobs 1: the same bytes but for the CPU
// seconds); common random numbers (a run of a calibration is `stigmergy run` with its setting, parameters and
// replicate's seed, the same for every particle); early rejection counted; and every bad calibration file, with
// exit status 2, exactly its lines and nothing written.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <cairo.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "calibration_bad_files.hpp"
#include "cli.hpp"
#include "experiment/sweep_journal.hpp"
#include "render/csv.hpp"

namespace {

namespace fs = std::filesystem;
using stigmergy::testing::CliResult;
using stigmergy::testing::read_file;
using stigmergy::testing::write_file;

// Two settings, three targets, short runs: about 200 runs of 15 simulated minutes. The rules' target comes first, and misses most: its
// setting is simulated first, and the immune navigator's only for the particles it leaves within epsilon.
constexpr const char* kSmall =
    "name = \"small\"\nseed = 5\nreplicates = 2\nmax_minutes = 15\n"
    "[abc]\npopulation = 8\ngenerations = 3\nquantile = 0.5\nmin_acceptance = 0.05\n"
    "[[parameter]]\nkey = \"robots.speed_mps\"\nrange = { from = 0.04, to = 0.1 }\n"
    "[[parameter]]\nkey = \"gripper.microswitch_tolerance_m\"\nrange = { from = 0.004, to = 0.015, scale = \"log\" }\n"
    "[[target]]\nname = \"rules-clusters-15\"\nstatistic = \"clusters_at\"\n"
    "setting = { controller = \"rules\", robots = 2 }\nminute = 15\nobserved = 22\nscale = 4\n"
    "[[target]]\nname = \"immune-clusters-8\"\nstatistic = \"clusters_at\"\n"
    "setting = { controller = \"immune\", robots = 2 }\nminute = 8\nobserved = 14\nscale = 3\n"
    "[[target]]\nname = \"immune-median\"\nstatistic = \"median_minutes\"\n"
    "setting = { controller = \"immune\", robots = 2 }\nobserved = 14\nscale = 3\n";

// KEY=VALUE for --set, the value in 17 significant digits: read back, the same double.
std::string fmt_double(double x, const std::string& key) { return fmt::format("{}={:.17g}", key, x); }

// One median target well inside the cap: from generation 1 on, the runs stop where no median within epsilon can
// lie (20 + 5 sqrt(epsilon) minutes, setting_horizon), far before the cap of 60.
constexpr const char* kHorizon =
    "name = \"horizon\"\nseed = 3\nreplicates = 2\nmax_minutes = 60\n[abc]\npopulation = 6\ngenerations = 2\n"
    "[[parameter]]\nkey = \"robots.speed_mps\"\nrange = { from = 0.04, to = 0.1 }\n"
    "[[target]]\nname = \"immune-median\"\nstatistic = \"median_minutes\"\n"
    "setting = { controller = \"immune\", robots = 2 }\nobserved = 20\nscale = 5\n";

// The journal's runs without their timing (and so without their lines' checksums), sorted: the same runs, with the same records, whatever the order they
// finished in.
std::vector<std::string> journalled_runs(const fs::path& journal) {
  std::istringstream in(read_file(journal));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> runs;
  while (std::getline(in, line)) {
    nlohmann::json j = nlohmann::json::parse(line);
    j.erase("wall_s");
    j.erase("cpu_s");
    j.erase("check");
    runs.push_back(j.dump());
  }
  std::sort(runs.begin(), runs.end());
  return runs;
}

// The runs of generation 1 that were stopped before the cap, reaching no single cluster.
int stopped_at_the_horizon(const fs::path& journal) {
  std::istringstream in(read_file(journal));
  std::string line;
  std::getline(in, line);
  int stopped = 0;
  while (std::getline(in, line)) {
    const nlohmann::json j = nlohmann::json::parse(line);
    if (j.at("generation") == 1 && j.at("minutes_to_single_cluster").is_null() && j.at("minutes_recorded") < 60)
      ++stopped;
  }
  return stopped;
}

const std::vector<std::string> kFiles{"particles.csv", "posterior.csv", "posterior_summary.csv", "targets.csv",
                                      "calibrated.toml"};

// generations.csv without its last column, the CPU seconds (a measurement, the one part that differs).
std::string without_cpu(const std::string& csv) {
  std::istringstream in(csv);
  std::string out;
  for (std::string line; std::getline(in, line);) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

// An SVG's text, its tags removed (a label broken over lines reads as its pieces in order, with no space).
std::string svg_text(const std::string& svg) {
  std::string out;
  bool in_tag = false;
  for (char c : svg) {
    if (c == '<') in_tag = true;
    else if (c == '>') in_tag = false;
    else if (!in_tag && !std::isspace(static_cast<unsigned char>(c))) out += c;
  }
  return out;
}

// The PNG decodes (cairo) to the size its SVG declares: the same terminal size, a picture, not an empty file.
void expect_png_of_the_svgs_size(const fs::path& png, const fs::path& svg) {
  SCOPED_TRACE(png.string());
  const std::string text = read_file(svg);
  const std::size_t w = text.find("width=\""), h = text.find("height=\"");
  ASSERT_NE(w, std::string::npos);
  ASSERT_NE(h, std::string::npos);
  cairo_surface_t* s = cairo_image_surface_create_from_png(png.c_str());
  ASSERT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(s), std::stoi(text.substr(w + 7)));
  EXPECT_EQ(cairo_image_surface_get_height(s), std::stoi(text.substr(h + 8)));
  cairo_surface_destroy(s);
}

#ifdef STIGMERGY_MPIEXEC
std::string mpirun(int ranks) {
  std::string words = std::string("'") + STIGMERGY_MPIEXEC + "' --oversubscribe -np " + std::to_string(ranks);
  if (::geteuid() == 0) words += " --allow-run-as-root";
  return words;
}
#endif

class CalibrateCli : public stigmergy::testing::CliTest {
 protected:
  fs::path file(const std::string& name, const std::string& text) {
    const fs::path p = scratch_ / name;
    write_file(p, text);
    return p;
  }
  CliResult calibrate(const fs::path& f, const std::string& out, std::vector<std::string> extra = {},
                      const std::string& prefix = "") {
    std::vector<std::string> args{"calibrate", f.string(), "--out", (scratch_ / out).string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return stigmergy::testing::run_cli(args, scratch_, prefix);
  }
  void expect_same_files(const std::string& a, const std::string& b) {
    for (const std::string& name : kFiles)
      EXPECT_EQ(read_file(scratch_ / a / name), read_file(scratch_ / b / name)) << name << " differs";
    EXPECT_EQ(journalled_runs(scratch_ / a / ".journal.jsonl"), journalled_runs(scratch_ / b / ".journal.jsonl"));
    EXPECT_EQ(without_cpu(read_file(scratch_ / a / "generations.csv")),
              without_cpu(read_file(scratch_ / b / "generations.csv")));
  }
};

TEST_F(CalibrateCli, WritesItsFilesAndFiguresTheSameForOneAndTwoWorkers) {
  const CliResult r = calibrate(file("small.toml", kSmall), "out", {"--jobs", "2"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("calibrate: 3 generations (stopped by generations), the posterior is generation 2"),
            std::string::npos)
      << r.out;
  const fs::path dir = scratch_ / "out";
  for (const char* f : {"particles.csv", "generations.csv", "posterior.csv", "posterior_summary.csv", "targets.csv",
                        "calibrated.toml", "targets.png", "targets.svg", "targets.gp", "marginals.png", "marginals.svg",
                        "marginals.gp", "pairs.png", "pairs.svg", "pairs.gp", "progress.png", "progress.svg",
                        "progress.gp", "report.html", ".journal.jsonl"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  // The figures follow the sweep's rules (issue 26): the targets figure names every target on its axis, the
  // marginals have one key beside their panels (not one over each), and each PNG is the picture of its SVG.
  for (const char* stem : {"targets", "marginals", "pairs", "progress"})
    expect_png_of_the_svgs_size(dir / (std::string(stem) + ".png"), dir / (std::string(stem) + ".svg"));
  const std::string targets_svg = svg_text(read_file(dir / "targets.svg"));
  for (const char* target : {"rules-clusters-15", "immune-clusters-8", "immune-median"})
    EXPECT_NE(targets_svg.find(target), std::string::npos) << target << " is not named on the targets' axis";
  const std::string marginals_svg = read_file(dir / "marginals.svg");
  for (const char* entry : {"generation 0 (from the prior)", "generation 2 (the posterior)"}) {
    std::size_t count = 0;
    for (std::size_t at = marginals_svg.find(entry); at != std::string::npos; at = marginals_svg.find(entry, at + 1))
      ++count;
    EXPECT_EQ(count, 1u) << entry << ": the marginals' key is drawn once, beside the panels";
  }
  const std::string report = read_file(dir / "report.html");
  EXPECT_NE(report.find("is a finding of the paper the posterior reproduces"), std::string::npos);
  EXPECT_NE(report.find("a parameter the targets identify"), std::string::npos);
  const stigmergy::Csv particles = stigmergy::read_csv((dir / "particles.csv").string());
  EXPECT_EQ(particles.header,
            (std::vector<std::string>{"generation", "particle", "weight", "distance", "robots.speed_mps",
                                      "gripper.microswitch_tolerance_m", "rules-clusters-15", "immune-clusters-8",
                                      "immune-median"}));
  EXPECT_EQ(particles.rows.size(), 3u * 8u);
  const stigmergy::Csv generations = stigmergy::read_csv((dir / "generations.csv").string());
  EXPECT_EQ(generations.header, (std::vector<std::string>{"generation", "epsilon", "proposed", "accepted",
                                                          "acceptance_rate", "ess", "complete", "runs", "runs_saved",
                                                          "cpu_s"}));
  ASSERT_EQ(generations.rows.size(), 3u);
  EXPECT_EQ(generations.rows[0][1], "inf");
  // Generation 0 accepts its 8 proposals, each with 2 settings x 2 replicates; later ones reject some early.
  EXPECT_EQ(generations.rows[0][7], "32");
  EXPECT_EQ(generations.rows[0][8], "0");
  long saved = 0;
  for (std::size_t g = 0; g < generations.rows.size(); ++g) saved += std::stol(generations.rows[g][8]);
  EXPECT_GT(saved, 0) << "no run saved by early rejection";
  const stigmergy::Csv posterior = stigmergy::read_csv((dir / "posterior.csv").string());
  EXPECT_EQ(posterior.rows.size(), 8u);
  // calibrated.toml is a scenario file: `run` reads it, and it has the calibrated speed.
  const stigmergy::Csv summary = stigmergy::read_csv((dir / "posterior_summary.csv").string());
  const std::string speed = summary.rows.at(0).at(summary.column("calibrated"));
  EXPECT_NE(read_file(dir / "calibrated.toml").find("speed_mps = " + speed + "  # calibrated"), std::string::npos);
  const CliResult run = stigmergy::testing::run_cli(
      {"run", "--scenario", (dir / "calibrated.toml").string(), "--max-minutes", "1", "--out", (scratch_ / "run").string(),
       "--no-figures"},
      scratch_);
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_NE(read_file(scratch_ / "run" / "run.json").find("\"speed_mps\": " + speed), std::string::npos);
  // plot redraws it.
  fs::remove(dir / "pairs.png");
  ASSERT_EQ(stigmergy::testing::run_cli({"plot", dir.string()}, scratch_).status, 0);
  EXPECT_TRUE(fs::exists(dir / "pairs.png"));
  // Common random numbers: a run of the calibration is `stigmergy run` with its setting and parameters as --set
  // and its replicate's seed, and replicate r has the same seed in every particle and setting.
  std::istringstream journal(read_file(dir / ".journal.jsonl"));
  std::string line;
  std::getline(journal, line);  // the header
  std::map<int, std::set<std::uint64_t>> seeds;
  int checked = 0;
  while (std::getline(journal, line)) {
    const nlohmann::json j = nlohmann::json::parse(line);
    seeds[j.at("replicate").get<int>()].insert(j.at("seed").get<std::uint64_t>());
    if (checked >= 2 || j.at("setting").get<int>() != checked) continue;  // one run of each setting
    const std::vector<double> theta = j.at("theta").get<std::vector<double>>();
    const fs::path out = scratch_ / ("run" + std::to_string(checked));
    const CliResult one = stigmergy::testing::run_cli(
        {"run", "--set", checked == 0 ? "controller=rules" : "controller=immune", "--set", "robots.count=2", "--set",
         fmt_double(theta[0], "robots.speed_mps"), "--set", fmt_double(theta[1], "gripper.microswitch_tolerance_m"),
         "--seed", std::to_string(j.at("seed").get<std::uint64_t>()), "--max-minutes",
         // A run stopped where no median within epsilon could lie (setting_horizon) is the prefix of one to the cap.
         j.at("minutes_to_single_cluster").is_null() ? std::to_string(j.at("minutes_recorded").get<int>()) : "15",
         "--out", out.string(),
         "--no-figures"},
        scratch_);
    ASSERT_EQ(one.status, 0) << one.err;
    const stigmergy::Csv minutes = stigmergy::read_csv((out / "minutes.csv").string());
    const int minute = checked == 0 ? 15 : 8;
    const std::size_t row = std::min<std::size_t>(static_cast<std::size_t>(minute), minutes.rows.size() - 1);
    EXPECT_EQ(minutes.rows.at(row)[1], std::to_string(j.at("clusters_at")[0].get<int>()));
    EXPECT_EQ(static_cast<int>(minutes.rows.size()) - 1, j.at("minutes_recorded").get<int>());
    ++checked;
  }
  EXPECT_EQ(checked, 2);
  ASSERT_EQ(seeds.size(), 2u);
  for (const auto& [replicate, set] : seeds) EXPECT_EQ(set.size(), 1u) << "replicate " << replicate;
  // One worker: the same files.
  ASSERT_EQ(calibrate(scratch_ / "small.toml", "one", {"--jobs", "1", "--no-figures"}).status, 0);
  expect_same_files("out", "one");
  // Runs stopped at the horizon, likewise.
  const fs::path horizon = file("horizon.toml", kHorizon);
  ASSERT_EQ(calibrate(horizon, "h1", {"--jobs", "1", "--no-figures"}).status, 0);
  ASSERT_EQ(calibrate(horizon, "h2", {"--jobs", "2", "--no-figures"}).status, 0);
  expect_same_files("h1", "h2");
  EXPECT_GT(stopped_at_the_horizon(scratch_ / "h1" / ".journal.jsonl"), 0);
}

// One generation (a first look at a study's cost: --generations 1) has no finite epsilon, which gnuplot cannot
// put on a log axis by itself: the figures and the report are still drawn, the tolerance's panel saying why it is
// empty.
TEST_F(CalibrateCli, OneGenerationDrawsEveryFigure) {
  const CliResult r = calibrate(file("small.toml", kSmall), "one", {"--generations", "1", "--population", "4"});
  ASSERT_EQ(r.status, 0) << r.err;
  const fs::path dir = scratch_ / "one";
  for (const char* stem : {"targets", "marginals", "pairs", "progress"})
    expect_png_of_the_svgs_size(dir / (std::string(stem) + ".png"), dir / (std::string(stem) + ".svg"));
  EXPECT_NE(read_file(dir / "progress.svg").find("no finite epsilon yet"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "report.html"));
}

TEST_F(CalibrateCli, KilledPartWayAndResumedGivesTheSameFiles) {
  const fs::path f = file("small.toml", kSmall);
  ASSERT_EQ(calibrate(f, "whole", {"--jobs", "2", "--no-figures"}).status, 0);
  const int total = stigmergy::testing::count_lines(scratch_ / "whole" / ".journal.jsonl") - 1;
  const std::vector<std::string> args{"calibrate", f.string(), "--out", (scratch_ / "cut").string(), "--no-figures",
                                      "--jobs", "2", "--resume"};
  const fs::path journal = scratch_ / "cut" / ".journal.jsonl";
  // Killed in generation 1 (past generation 0's 32 runs), then again later, each time at once by SIGKILL.
  for (int lines : {1 + 40, 1 + 70}) {
    const int pid = stigmergy::testing::spawn(args, scratch_ / "o.txt", scratch_ / "e.txt");
    ASSERT_TRUE(stigmergy::testing::wait_for_lines(journal, lines, pid)) << "it ended before it could be killed";
    ::kill(pid, SIGKILL);
    EXPECT_EQ(stigmergy::testing::wait_for(pid), 128 + SIGKILL);
    EXPECT_FALSE(fs::exists(scratch_ / "cut" / "particles.csv"));
  }
  const int kept = stigmergy::testing::count_lines(journal) - 1;
  EXPECT_LT(kept, total);
  const CliResult resumed = stigmergy::testing::run_cli(args, scratch_);
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("resuming: " + std::to_string(kept) + " runs found"), std::string::npos) << resumed.err;
  EXPECT_NE(resumed.out.find(std::to_string(total) + " runs (" + std::to_string(kept) + " resumed"), std::string::npos)
      << resumed.out;
  expect_same_files("whole", "cut");
  EXPECT_EQ(stigmergy::testing::count_lines(journal), 1 + total);  // each run journalled once
  // Resumed again with one more generation, the finished calibration goes on from its journal.
  ASSERT_EQ(stigmergy::testing::run_cli({"calibrate", f.string(), "--out", (scratch_ / "cut").string(), "--no-figures",
                                         "--generations", "4", "--resume"},
                                        scratch_)
                .status,
            0);
  EXPECT_EQ(stigmergy::read_csv((scratch_ / "cut" / "generations.csv").string()).rows.size(), 4u);
  EXPECT_GT(stigmergy::testing::count_lines(journal), 1 + total);
}

TEST_F(CalibrateCli, UnderMpiTheFilesOfOneWorker) {
#ifndef STIGMERGY_MPIEXEC
  GTEST_SKIP() << "stigmergy was built without MPI (no libopenmpi-dev, or STIGMERGY_MPI=OFF)";
#else
  const fs::path f = file("small.toml", kSmall);
  ASSERT_EQ(calibrate(f, "one", {"--jobs", "1", "--no-figures", "--generations", "2"}).status, 0);
  const CliResult r = calibrate(f, "mpi", {"--jobs", "1", "--no-figures", "--generations", "2"}, mpirun(2));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("on 2 MPI ranks (2 workers; runs per rank "), std::string::npos) << r.out;
  expect_same_files("one", "mpi");
  // A rank remakes a run with its horizon too.
  const fs::path horizon = file("horizon.toml", kHorizon);
  ASSERT_EQ(calibrate(horizon, "h1", {"--jobs", "1", "--no-figures"}).status, 0);
  ASSERT_EQ(calibrate(horizon, "hmpi", {"--jobs", "1", "--no-figures"}, mpirun(2)).status, 0);
  expect_same_files("h1", "hmpi");
  EXPECT_GT(stopped_at_the_horizon(scratch_ / "hmpi" / ".journal.jsonl"), 0);
#endif
}

// Every bad file of the parser's table, through the binary: exit 2, exactly its lines, nothing written.
TEST_F(CalibrateCli, EveryBadFileIsExit2WithItsLinesAndWritesNothing) {
  int rows = 0;
  for (const stigmergy::testing::BadFile& row : stigmergy::testing::bad_calibration_files()) {
    SCOPED_TRACE(row.name);
    write_file(scratch_ / "c.toml", row.text);
    const CliResult r = stigmergy::testing::run_cli({"calibrate", "c.toml", "--out", "res"}, scratch_,
                                                    "cd '" + scratch_.string() + "' &&");
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(r.out, "");
    std::string expected;
    for (const std::string& l : row.lines) expected += "stigmergy: error: " + l + "\n";
    EXPECT_EQ(r.err, expected);
    EXPECT_FALSE(fs::exists(scratch_ / "res")) << "bad input wrote its output directory";
    ++rows;
  }
  EXPECT_GE(rows, 15);
}

TEST_F(CalibrateCli, BadOptionsAndJournalsAreExit2AndChangeNothing) {
  const fs::path f = file("small.toml", kSmall);
  struct Case {
    std::vector<std::string> extra;
    std::string line;
  };
  const std::vector<Case> cases{
      {{"--population", "0"}, "--population = 0: must be in [2, 100000] (the kernel needs a population's covariance)"},
      {{"--generations", "0"}, "--generations = 0: must be in [1, 1000]"},
      {{"--jobs", "0"}, "--jobs = 0: must be in [1, 1024]"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> extra = c.extra;
    extra.push_back("--no-figures");
    const CliResult r = calibrate(f, "res", extra);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(r.err, "stigmergy: error: " + c.line + "\n");
    EXPECT_FALSE(fs::exists(scratch_ / "res"));
  }
  // A journal of another calibration (another population), one whose line was changed (its checksum fails),
  // and one whose changed line was given a new checksum (the run is checked against the calibration).
  ASSERT_EQ(calibrate(f, "done", {"--no-figures", "--generations", "1"}).status, 0);
  const std::string journal = (scratch_ / "done" / ".journal.jsonl").string();
  const std::string before = read_file(journal);
  const CliResult other = calibrate(f, "done", {"--no-figures", "--resume", "--population", "9"});
  EXPECT_EQ(other.status, 2);
  EXPECT_NE(other.err.find("--resume = " + journal + ": was made with another calibration"), std::string::npos)
      << other.err;
  std::string damaged = before;
  const std::size_t second = damaged.find('\n') + 1;
  const std::size_t replicate = damaged.find("\"replicate\":", second) + 12;
  damaged[replicate] = '7';
  write_file(journal, damaged);
  const std::string particles = read_file(scratch_ / "done" / "particles.csv");
  const CliResult changed = calibrate(f, "done", {"--no-figures", "--resume"});
  EXPECT_EQ(changed.status, 2);
  EXPECT_NE(changed.err.find("stigmergy: error: " + journal + ": line 2 is damaged: its checksum "), std::string::npos)
      << changed.err;
  EXPECT_NE(changed.err.find("the line was changed after it was written; delete the file or run without --resume\n"),
            std::string::npos)
      << changed.err;
  EXPECT_EQ(read_file(journal), damaged);
  const std::size_t end = damaged.find('\n', second);
  std::string why;
  const std::optional<std::string> object =
      stigmergy::checked_object(std::string_view(before).substr(second, end - second), why);
  ASSERT_TRUE(object) << why;
  std::string forged_object = *object;
  forged_object[forged_object.find("\"replicate\":") + 12] = '7';
  const std::string forged =
      damaged.substr(0, second) + stigmergy::checksummed_line(forged_object) + damaged.substr(end);
  write_file(journal, forged);
  const CliResult bad = calibrate(f, "done", {"--no-figures", "--resume"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(bad.err, "stigmergy: error: " + journal +
                         ": line 2 holds a run this calibration cannot have made (replicate 7); "
                         "delete the file or run without --resume\n");
  EXPECT_EQ(read_file(journal), forged);
  EXPECT_EQ(read_file(scratch_ / "done" / "particles.csv"), particles);
  // A whole number must be a JSON integer of its type: nlohmann would convert 2.5 to 2 without a word.
  std::string fractional = *object;
  fractional.insert(fractional.find("\"replicate\":") + 13, ".5");
  write_file(journal, damaged.substr(0, second) + stigmergy::checksummed_line(fractional) + damaged.substr(end));
  const CliResult whole = calibrate(f, "done", {"--no-figures", "--resume"});
  EXPECT_EQ(whole.status, 2);
  EXPECT_NE(whole.err.find(journal + ": line 2 is not a journal line (replicate = " + fractional.substr(
                               fractional.find("\"replicate\":") + 12, 3) + ": not a whole number in ["),
            std::string::npos)
      << whole.err << fractional;
  // A journal of version 1, from before checksums, is refused with what it is.
  nlohmann::ordered_json header = nlohmann::ordered_json::parse(*stigmergy::checked_object(
      std::string_view(before).substr(0, second - 1), why));
  header["stigmergy_calibration_journal"] = 1;
  write_file(journal, header.dump() + "\n");
  const CliResult old = calibrate(f, "done", {"--no-figures", "--resume"});
  EXPECT_EQ(old.status, 2);
  EXPECT_EQ(old.err, "stigmergy: error: " + journal +
                         ": line 1 is not a journal line (a calibration journal of an older stigmergy (version 1), "
                         "whose lines carry no checksum; finish it with the stigmergy that began it); delete the "
                         "file or run without --resume\n");
}

}  // namespace
