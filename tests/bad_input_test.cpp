// Bad input through the real binary, one row per case (after Box2D's test_invalid_input.c): exit status 2,
// exactly the expected stderr lines (each naming the file or option, the line, the key, the value and what is
// allowed), nothing on stdout, and every file that existed before left as it was (nothing new written).
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "experiment/sweep_journal.hpp"
#include "stigmergy/reproduce.hpp"

namespace stigmergy {
namespace {

namespace fs = std::filesystem;
using testing::CliTest;
using testing::lines_of;
using testing::read_file;
using testing::tree;
using testing::run_cli;
using testing::write_file;

// What a row needs in the scratch directory before the program runs.
enum class Setup {
  kNone,
  kJournal,              // {dir}/res/.journal.jsonl holds the row's `journal` text, each line that is a JSON
                         // object given its checksum (as the program writes it), but lines marked "RAW:"
  kJournalIsADirectory,  // {dir}/res/.journal.jsonl is a directory
  kReadOnlyDir,          // {dir}/ro exists with mode 0555 (the program runs unprivileged when the test is root)
  kExperiment,           // `body` is an experiment file at {file}, which `args` names (no --scenario)
  kScript,               // {dir}/script.txt holds the row's `script` text (stigmergy view --script)
  kUnreadableScript,     // as kScript, with mode 0000 (the program runs unprivileged when the test is root)
  kNoDisplay,            // the program runs without DISPLAY (stigmergy view)
};

// In `body`, `args`, `lines` and `journal`, {file} stands for the scenario file's path, {dir} for the scratch
// directory and {fingerprint} for the journal fingerprint of the paper scenario with seed 5 and cap 20.
struct BadInput {
  const char* name;
  const char* body;                // the scenario file's text; nullptr: no file is written
  std::vector<std::string> args;   // the command line, subcommand first; "--scenario {file}" comes first
                                   // when there is a body, and "run" gets "--out {dir}/out" unless given one
  std::vector<std::string> lines;  // stderr, exactly: each line after its "stigmergy: error: "
  Setup setup = Setup::kNone;
  const char* journal = nullptr;
  const char* script = nullptr;
};

// The experiment rows: `stigmergy sweep {file}` into {dir}/res.
#define SWEEP "sweep", "{file}", "--no-figures", "--out", "{dir}/res"

// The journal rows resume this sweep.
#define RESUME \
  "reproduce", "--resume", "--runs", "3", "--seed", "5", "--max-minutes", "20", "--no-figures", "--out", "{dir}/res"
#define HEADER                                                                                            \
  R"({"stigmergy_sweep_journal":2,"experiment":"paper","fingerprint":"{fingerprint}","points":6,"replicates":3,"seed":5,"max_minutes":20})" \
  "\n"

// `part` n times, joined by `sep`.
std::string repeated(const std::string& part, int n, const std::string& sep) {
  std::string out;
  for (int i = 0; i < n; ++i) out += (i ? sep : "") + part;
  return out;
}

// Files too large to write out in the table (issue 23): made once, kept for the table's life.
struct Generated {
  // toml++ recursed once per part of these and overflowed the stack (exit 139, a segfault in Python).
  std::string deep_header = "[" + repeated("a", 50000, ".") + "]\n";
  std::string deep_key = "name = \"deep\"\n" + repeated("a", 50000, ".") + " = 1\n";
  std::string deep_arrays = "seed = 1\nx = " + std::string(65, '[') + std::string(65, ']') + "\n";
  std::string deep_inline_tables = "alpha = 1.0\nx = " + repeated("{ a = ", 64, "") + "1" + std::string(64, '}') + "\n";
  // Each [[array of tables]] under another adds two levels: [[a.a...]] of 33 parts is 66 deep.
  std::string deep_arrays_of_tables = [] {
    std::string out;
    for (int k = 1; k <= 40; ++k) out += "[[" + repeated("a", k, ".") + "]]\n";
    return out;
  }();
  // 1,000 equal values printed 499,500 lines (one per pair).
  std::string equal_values = "[[factor]]\nkey = \"robots.count\"\nvalues = [" + repeated("5", 1000, ", ") + ",\n  3, 3]\n";
  std::string too_many_values =
      "[[factor]]\nkey = \"robots.speed_mps\"\nvalues = [" + repeated("0.05", 10001, ", ") + "]\n";
  std::string unknown_keys = [] {
    std::string out;
    for (int i = 0; i < 30; ++i) out += fmt::format("k{:02} = 1\n", i);
    return out;
  }();
  std::string stacked_poses = "[robots]\ncount = 2000\n" + repeated("[[robots.pose]]\nx_m = 0.5\ny_m = 0.5\n", 2000, "");
  // A key and a value of 100,000 bytes were echoed whole; each is cut short (a value of two-byte characters
  // at a character: 1 quote and 79 of them, byte 160 being the second byte of one).
  std::string long_key = std::string(100000, 'k') + " = 1\n";
  std::string long_value = "x = \"" + repeated("\u00e9", 50000, "") + "\"\n";
  // Five factors of 10,000 levels: 10^20 points, once reported as "1 x 10000001 design points".
  std::string huge_grid = [] {
    std::string out = "replicates = 1\n";
    for (const char* range : {"robots.speed_mps\"\nrange = { from = 0.03, to = 0.09",
                              "sensors.ir_range_m\"\nrange = { from = 0.01, to = 0.1",
                              "gripper.scoop_tolerance_m\"\nrange = { from = 0.0, to = 0.01",
                              "behaviour.turn_rate_radps\"\nrange = { from = 0.5, to = 2.0",
                              "measure.cluster_distance_m\"\nrange = { from = 0.01, to = 0.1"})
      out += fmt::format("[[factor]]\nkey = \"{}, levels = 10000 }}\n", range);
    return out;
  }();
};

const Generated& generated() {
  static const Generated g;
  return g;
}

// The lines of the capped lists: the first 20 problems, then the count of the rest.
std::vector<std::string> unknown_key_lines() {
  std::vector<std::string> out;
  for (int i = 0; i < 20; ++i) out.push_back(fmt::format("{{file}}: k{:02} = 1: unknown key (line {})", i, i + 1));
  out.push_back("{file}: ... and 10 more problems");
  return out;
}

std::vector<std::string> stacked_pose_lines() {
  std::vector<std::string> out;
  for (int i = 1; i <= 20; ++i)
    out.push_back(fmt::format("{{file}}: robots.pose[{}] = (0.5, 0.5): overlaps robots.pose[0]: centres must be at "
                              "least 2 R = 0.072 m apart (line {})",
                              i, 3 + 3 * i));
  out.push_back("{file}: ... and 1979 more problems");
  return out;
}

#define TOO_DEEP "nested more than 64 levels deep (tables, arrays and the parts of dotted keys count a level each)"

const std::vector<BadInput>& cases() {
  const Generated& g = generated();
  static const std::vector<BadInput> rows{
      // Nesting that overflowed toml++'s stack (issue 23): refused before it parses, naming the line.
      {"TomlDeepDottedHeader", g.deep_header.c_str(), {SWEEP}, {"{file}:1: " TOO_DEEP}, Setup::kExperiment},
      {"TomlDeepDottedKey", g.deep_key.c_str(), {"run"}, {"{file}:2: " TOO_DEEP}},
      {"TomlDeepArrays", g.deep_arrays.c_str(), {"run"}, {"{file}:2: " TOO_DEEP}},
      {"TomlDeepInlineTablesInANetwork", g.deep_inline_tables.c_str(),
       {"run", "--controller", "immune", "--network", "{file}"}, {"{file}:2: " TOO_DEEP}, Setup::kExperiment},
      {"TomlDeepArraysOfTables", g.deep_arrays_of_tables.c_str(), {"run"}, {"{file}:33: " TOO_DEEP}},
      // One line per problem, and at most 20 (issue 23).
      {"ExperimentEqualValuesOnceWithTheirCount", g.equal_values.c_str(), {SWEEP},
       {"{file}: factor[1].values[2] = 5: is listed 1000 times (first as values[1]): give each value once (line 3)",
        "{file}: factor[1].values[1002] = 3: is listed twice (first as values[1001]): give each value once (line 4)"},
       Setup::kExperiment},
      {"ExperimentTooManyValues", g.too_many_values.c_str(), {SWEEP},
       {"{file}: factor[1].values = 10001 values: at most 10000 (line 3)"}, Setup::kExperiment},
      {"ManyProblemsListTwentyThenTheirCount", g.unknown_keys.c_str(), {"run"}, unknown_key_lines()},
      {"StackedPosesOneLineEachAndCapped", g.stacked_poses.c_str(), {"run"}, stacked_pose_lines()},
      {"LongKeyCutShort", g.long_key.c_str(), {"run"},
       {"{file}: " + std::string(160, 'k') + "... (100000 bytes) = 1: unknown key (line 1)"}},
      {"LongValueCutShortAtACharacter", g.long_value.c_str(), {"run"},
       {"{file}: x = \"" + repeated("\u00e9", 79, "") + "... (100002 bytes): unknown key (line 1)"}},
      {"ExperimentGridOfTenToTheTwentyPoints", g.huge_grid.c_str(), {SWEEP},
       {"{file}: replicates = 1 x 100000000000000000000 design points: at most 10000000 runs in one experiment"},
       Setup::kExperiment},
      // Values out of range, with the value as the program printed it.
      {"NegativeRadius",
       "[robots]\nradius_m = -0.01\n",
       {"run"},
       {"{file}: robots.radius_m = -0.01: must be a finite number in (0, 1] (line 2)"}},
      {"ZeroRadius",
       "[pucks]\nradius_m = 0\n",
       {"run"},
       {"{file}: pucks.radius_m = 0: must be a finite number in (0, 1] (line 2)"}},
      {"NaN",
       "[robots]\nspeed_mps = nan\n",
       {"run"},
       {"{file}: robots.speed_mps = nan: must be a finite number in (0, 100] (line 2)"}},
      {"Infinity",
       "[arena]\nwidth_m = inf\n",
       {"run"},
       {"{file}: arena.width_m = inf: must be a finite number in (0, 1000] (line 2)"}},
      {"MinusInfinity",
       "[sensors]\nir_range_m = -inf\n",
       {"run"},
       {"{file}: sensors.ir_range_m = -inf: must be a finite number in [0, 1000000] (line 2)"}},
      {"MorePucksThanFitOnTheGrid",
       "[pucks]\ncount = 5000\n",
       {"run"},
       {"{file}: pucks.count = 5000: more pucks than fit on the layout's 71 x 71 grid in a 0.9 x 0.9 m arena with "
        "radius 0.015 m (at most 841) (line 2)"}},
      {"MorePucksThanFitAtRandom",
       "[pucks]\ncount = 2000\nlayout = \"random\"\n",
       {"run"},
       {"{file}: pucks.count = 2000: more pucks than fit a random layout (their discs may cover at most 40% of the "
        "arena) (line 2)"}},
      {"ZeroPucks",
       "[pucks]\ncount = 0\n",
       {"run"},
       {"{file}: pucks.count = 0: must be an integer in [1, 100000] (line 2)"}},
      {"SpeedAboveTheWheelLimit",
       "[robots]\nspeed_mps = 0.2\n",
       {"run"},
       {"{file}: robots.speed_mps = 0.2: must not exceed robots.max_wheel_speed_mps = 0.13 (line 2)"}},
      {"DecisionPeriodNotAMultipleOfDt",
       "[motion]\ndecision_period_s = 0.015\n",
       {"run"},
       {"{file}: motion.decision_period_s = 0.015: must be a positive whole number of physics steps (dt_s = 0.01) "
        "(line 2)"}},
      {"RecordPeriodNotAMultipleOfDt",
       "[measure]\nrecord_period_s = 60.005\n",
       {"run"},
       {"{file}: measure.record_period_s = 60.005: must be a positive whole number of physics steps (dt_s = 0.01) "
        "(line 2)"}},
      {"NegativeSeedInFile", "seed = -1\n", {"run"}, {"{file}: seed = -1: must be a non-negative integer (line 1)"}},
      // Keys and types.
      {"UnknownKey", "colour = \"red\"\n", {"run"}, {"{file}: colour = \"red\": unknown key (line 1)"}},
      {"UnknownTableKey",
       "[robots]\ncount = 2\ncolour = 1\n",
       {"run"},
       {"{file}: robots.colour = 1: unknown key (line 3)"}},
      {"UnknownTable", "[robot]\ncount = 2\n", {"run"}, {"{file}: robot = a table: unknown key (line 1)"}},
      {"WrongTypeStringForInteger",
       "[robots]\ncount = \"two\"\n",
       {"run"},
       {"{file}: robots.count = \"two\": must be an integer (line 2)"}},
      {"WrongTypeFloatForInteger",
       "[robots]\ncount = 2.5\n",
       {"run"},
       {"{file}: robots.count = 2.5: must be an integer (line 2)"}},
      {"WrongTypeStringForNumber",
       "[arena]\nwidth_m = \"wide\"\n",
       {"run"},
       {"{file}: arena.width_m = \"wide\": must be a number (line 2)"}},
      {"WrongTypeNumberForTable", "robots = 3\n", {"run"}, {"{file}: robots = 3: must be a table (line 1)"}},
      {"UnknownLayout",
       "[pucks]\nlayout = \"hex\"\n",
       {"run"},
       {"{file}: pucks.layout = \"hex\": one of grid, random (line 2)"}},
      // The capture model's keys (issue 22).
      {"UnknownCapture",
       "[gripper]\ncapture = \"funnel\"\n",
       {"run"},
       {"{file}: gripper.capture = \"funnel\": one of mouth, window (line 2)"}},
      {"WrongTypeCapture",
       "[gripper]\ncapture = true\n",
       {"run"},
       {"{file}: gripper.capture = true: must be a string (line 2)"}},
      {"NegativeMouthHalfWidth",
       "[gripper]\nmouth_half_width_m = -0.01\n",
       {"run"},
       {"{file}: gripper.mouth_half_width_m = -0.01: must be a finite number in [0, 1] (line 2)"}},
      {"NaNMouthHalfWidth",
       "[gripper]\nmouth_half_width_m = nan\n",
       {"run"},
       {"{file}: gripper.mouth_half_width_m = nan: must be a finite number in [0, 1] (line 2)"}},
      {"MouthHalfWidthAsAString",
       "[gripper]\nmouth_half_width_m = \"wide\"\n",
       {"run"},
       {"{file}: gripper.mouth_half_width_m = \"wide\": must be a number (line 2)"}},
      {"UnknownCaptureBySet",
       nullptr,
       {"run", "--set", "gripper.capture=point"},
       {"--set: gripper.capture = \"point\": one of mouth, window"}},
      {"UnknownGains",
       "[motion]\ngains = \"fast\"\n",
       {"run"},
       {"{file}: motion.gains = \"fast\": one of critical, classic (line 2)"}},
      {"WrongSectorCount",
       "[sensors]\nsector_centres_deg = [90, 0]\n",
       {"run"},
       {"{file}: sensors.sector_centres_deg = 2 values: must list 5 angles (S1..S5) (line 2)"}},
      {"UnknownControllerInFile",
       "controller = \"nope\"\n",
       {"run"},
       {"{file}: controller = nope: one of immune, random, rules (line 1)"}},
      // Poses.
      {"PoseOutsideTheArena",
       "[robots]\ncount = 1\n[[robots.pose]]\nx_m = 0.95\ny_m = 0.5\n",
       {"run"},
       {"{file}: robots.pose[0].x_m = 0.95: the robot must lie inside the arena: x in [0.036, 0.864] (line 4)"}},
      {"PoseInsideAWall",
       "[robots]\ncount = 1\n[[robots.pose]]\nx_m = 0.5\ny_m = 0.01\n",
       {"run"},
       {"{file}: robots.pose[0].y_m = 0.01: the robot must lie inside the arena: y in [0.036, 0.864] (line 5)"}},
      {"OverlappingPoses",
       "[robots]\ncount = 2\n[[robots.pose]]\nx_m = 0.5\ny_m = 0.5\n[[robots.pose]]\nx_m = 0.55\ny_m = 0.5\n",
       {"run"},
       {"{file}: robots.pose[1] = (0.55, 0.5): overlaps robots.pose[0]: centres must be at least 2 R = 0.072 m apart "
        "(line 6)"}},
      {"WrongPoseCount",
       "[robots]\ncount = 2\n[[robots.pose]]\nx_m = 0.5\ny_m = 0.5\n",
       {"run"},
       {"{file}: robots.pose = 1 poses: must give one pose per robot (robots.count = 2) (line 3)"}},
      {"PoseMissingACoordinate",
       "[robots]\ncount = 1\n[[robots.pose]]\nx_m = 0.5\n",
       {"run"},
       {"{file}: robots.pose[0].y_m = missing: each pose needs x_m and y_m (theta_deg is optional)"}},
      // Files.
      {"MissingScenarioFile",
       nullptr,
       {"run", "--scenario", "{dir}/missing.toml"},
       {"{dir}/missing.toml: no such file"}},
      {"ScenarioIsADirectory", nullptr, {"run", "--scenario", "{dir}"}, {"{dir}: not a regular file"}},
      {"TomlSyntaxError",
       "[arena]\nwidth_m = 0.9\nheight_m = = 0.9\n",
       {"run"},
       {"{file}:3:12: TOML syntax error: Error while parsing value: could not determine value type"}},
      {"TomlDuplicateKey",
       "[arena]\nwidth_m = 0.9\nwidth_m = 0.8\n",
       {"run"},
       {"{file}:3:11: TOML syntax error: Error while parsing key-value pair: cannot redefine existing floating-point "
        "'width_m'"}},
      {"MissingNetworkFile", nullptr, {"run", "--network", "{dir}/none.toml"}, {"{dir}/none.toml: no such file"}},
      {"OutIsARegularFile",
       nullptr,
       {"run", "--out", "{dir}/afile"},
       {"--out = {dir}/afile: a file is in the way: the output must be a directory"}},
      // The command line.
      {"NoSubcommand", nullptr, {}, {"A subcommand is required (see stigmergy --help)"}},
      {"UnknownOption",
       nullptr,
       {"run", "--bogus"},
       {"The following argument was not expected: --bogus (see stigmergy --help)"}},
      {"UnknownControllerOption",
       nullptr,
       {"run", "--controller", "nope"},
       {"--controller = nope: one of immune, random, rules"}},
      {"NonNumericRobots",
       nullptr,
       {"run", "--robots", "two"},
       {"Could not convert: --robots = two (see stigmergy --help)"}},
      {"FractionalRobots",
       nullptr,
       {"run", "--robots", "1.5"},
       {"Could not convert: --robots = 1.5 (see stigmergy --help)"}},
      {"ZeroRobots",
       nullptr,
       {"run", "--robots", "0"},
       {"--robots: robots.count = 0: must be an integer in [1, 100000]"}},
      {"NegativeRobots",
       nullptr,
       {"run", "--robots", "-1"},
       {"--robots: robots.count = -1: must be an integer in [1, 100000]"}},
      {"TooManyRobots",
       nullptr,
       {"run", "--robots", "100"},
       {"--robots: robots.count = 100: more robots than fit at random (their discs may cover at most 40% of the "
        "arena)"}},
      {"NegativeMaxMinutes",
       nullptr,
       {"run", "--max-minutes", "-3"},
       {"--max-minutes: measure.max_minutes = -3: must be an integer in [0, 10000000]"}},
      {"NonNumericMaxMinutes",
       nullptr,
       {"run", "--max-minutes", "abc"},
       {"Could not convert: --max-minutes = abc (see stigmergy --help)"}},
      {"NegativeSeedOption",
       nullptr,
       {"run", "--seed", "-1"},
       {"--seed: -1: must be a non-negative integer (see stigmergy --help)"}},
      {"BenchNegativeSimSeconds",
       nullptr,
       {"bench", "--sim-seconds", "-1"},
       {"--sim-seconds = -1: must be in (0, 1e7]"}},
      {"BenchZeroRepeats", nullptr, {"bench", "--repeats", "0"}, {"--repeats = 0: must be in [1, 1000]"}},
      // Several problems at once: every one is reported, each on its own line.
      {"EveryProblemAtOnce",
       "[robots]\nradius_m = -0.01\n[pucks]\nradius_m = 0\n[motion]\ndecision_period_s = 0.015\n",
       {"run"},
       {"{file}: pucks.radius_m = 0: must be a finite number in (0, 1] (line 4)",
        "{file}: robots.radius_m = -0.01: must be a finite number in (0, 1] (line 2)",
        "{file}: motion.decision_period_s = 0.015: must be a positive whole number of physics steps (dt_s = 0.01) "
        "(line 6)"}},
      // Output directories.
      {"OutUnderARegularFile",
       nullptr,
       {"run", "--out", "{dir}/afile/sub"},
       {"--out = {dir}/afile/sub: cannot create the directory: Not a directory"}},
      {"OutParentReadOnly",
       nullptr,
       {"run", "--out", "{dir}/ro/out"},
       {"--out = {dir}/ro/out: cannot create the directory: Permission denied"},
       Setup::kReadOnlyDir},
      {"OutReadOnly",
       nullptr,
       {"run", "--out", "{dir}/ro"},
       {"--out = {dir}/ro: the directory is not writable: Permission denied"},
       Setup::kReadOnlyDir},
      {"ReproduceOutIsARegularFile",
       nullptr,
       {"reproduce", "--runs", "1", "--no-figures", "--out", "{dir}/afile"},
       {"--out = {dir}/afile: a file is in the way: the output must be a directory"}},
      {"ReproduceOutReadOnly",
       nullptr,
       {"reproduce", "--runs", "1", "--no-figures", "--out", "{dir}/ro"},
       {"--out = {dir}/ro: the directory is not writable: Permission denied"},
       Setup::kReadOnlyDir},
      // run's other outputs.
      {"TraceWithoutTheImmuneNetwork",
       nullptr,
       {"run", "--trace", "{dir}/trace.csv"},
       {"--trace = {dir}/trace.csv: needs a controller with an immune network (--controller immune), not random"}},
      {"TraceDirectoryMissing",
       nullptr,
       {"run", "--controller", "immune", "--trace", "{dir}/none/trace.csv"},
       {"--trace = {dir}/none/trace.csv: its directory does not exist"}},
      {"NegativeSnapshotMinute", nullptr, {"run", "--snapshots", "-1"}, {"run: --snapshots = -1: minutes from 0"}},
      {"UnknownSnapshotFormat",
       nullptr,
       {"run", "--snapshots", "0", "--snapshot-formats", "gif"},
       {"run: --snapshot-formats = gif: a comma-separated list of png, svg, pdf"}},
      {"TrajectoryPeriodNotAStep",
       nullptr,
       {"run", "--trajectory-period", "0.015"},
       {"run: --trajectory-period = 0.015: 0, or a whole number of physics steps (0.01 s) that divides the record "
        "period (60 s)"}},
      {"NetworkIsADirectory",
       nullptr,
       {"run", "--controller", "immune", "--network", "{dir}"},
       {"{dir}: not a regular file"}},
      // reproduce's options.
      {"ReproduceZeroRuns",
       nullptr,
       {"reproduce", "--runs", "0", "--no-figures", "--out", "{dir}/res"},
       {"--runs = 0: must be in [1, 100000]"}},
      {"ReproduceZeroJobs",
       nullptr,
       {"reproduce", "--runs", "1", "--jobs", "0", "--no-figures", "--out", "{dir}/res"},
       {"--jobs = 0: must be in [1, 1024]"}},
      {"ReproduceTooManyJobs",
       nullptr,
       {"reproduce", "--runs", "1", "--jobs", "5000", "--no-figures", "--out", "{dir}/res"},
       {"--jobs = 5000: must be in [1, 1024]"}},
      // --threads (issue 11): run, bench, reproduce and sweep.
      {"RunZeroThreads", nullptr, {"run", "--threads", "0"}, {"--threads = 0: must be in [1, 256]"}},
      {"RunNegativeThreads", nullptr, {"run", "--threads", "-3"}, {"--threads = -3: must be in [1, 256]"}},
      {"BenchAbsurdThreads",
       nullptr,
       {"bench", "--threads", "100000", "--sim-seconds", "1", "--repeats", "1"},
       {"--threads = 100000: must be in [1, 256]"}},
      {"ReproduceZeroThreads",
       nullptr,
       {"reproduce", "--runs", "1", "--threads", "0", "--no-figures", "--out", "{dir}/res"},
       {"--threads = 0: must be in [1, 256]"}},
      {"RunNegativePucksEvery", nullptr, {"run", "--pucks-every", "-1"},
       {"--pucks-every = -1: must be a whole number of records >= 0 (0: only the first and the last)"}},
      {"RunSnapshotWidthTooSmall", nullptr, {"run", "--out", "{dir}/res", "--snapshots", "0", "--snapshot-width", "50"},
       {"run: --snapshot-width = 50: 0 (automatic) or 200 to 8000 pixels"}},
      {"ReproduceZeroMaxMinutes",
       nullptr,
       {"reproduce", "--runs", "1", "--max-minutes", "0", "--no-figures", "--out", "{dir}/res"},
       {"--max-minutes = 0: must be at least 1 for a comparison of times"}},
      {"ReproduceUnknownOption",
       nullptr,
       {"reproduce", "--bogus"},
       {"The following argument was not expected: --bogus (see stigmergy --help)"}},
      {"ReproduceBadScenario",
       "[robots]\nradius_m = -1\n",
       {"reproduce", "--runs", "1", "--no-figures", "--out", "{dir}/res"},
       {"{dir}/bad.toml: robots.radius_m = -1: must be a finite number in (0, 1] (line 2)"}},
      // Resume state: another sweep's journal, or a damaged one. The journal must stay as it was.
      {"ResumeAnotherScenario",
       nullptr,
       {RESUME},
       {"--resume = {dir}/res/.journal.jsonl: was made with another experiment, scenario, replicates, seed or cap "
        "(\"paper\": fingerprint 0123456789abcdef, 6 points x 3 replicates, seed 5, max-minutes 20; now \"paper\": "
        "{fingerprint}, 6 x 3, 5, 20): run without --resume to start again"},
       Setup::kJournal,
       R"({"stigmergy_sweep_journal":2,"experiment":"paper","fingerprint":"0123456789abcdef","points":6,"replicates":3,"seed":5,"max_minutes":20})"
       "\n"},
      {"ResumeAnotherSeed",
       nullptr,
       {RESUME},
       {"--resume = {dir}/res/.journal.jsonl: was made with another experiment, scenario, replicates, seed or cap "
        "(\"paper\": fingerprint {fingerprint}, 6 points x 3 replicates, seed 6, max-minutes 20; now \"paper\": "
        "{fingerprint}, 6 x 3, 5, 20): run without --resume to start again"},
       Setup::kJournal,
       R"({"stigmergy_sweep_journal":2,"experiment":"paper","fingerprint":"{fingerprint}","points":6,"replicates":3,"seed":6,"max_minutes":20})"
       "\n"},
      {"ResumeAnOlderJournal",
       nullptr,
       {RESUME},
       {"{dir}/res/.journal.jsonl: line 1 is not a journal line (a journal of an older stigmergy, before the sweep "
        "engine); delete the file or run without --resume"},
       Setup::kJournal,
       R"(RAW:{"stigmergy_reproduce_journal":1,"fingerprint":"{fingerprint}","runs":3,"seed":5,"max_minutes":20})"
       "\n"},
      // Version 1, from before the checksums (issue 23): refused, not trusted.
      {"ResumeAJournalWithoutChecksums",
       nullptr,
       {RESUME},
       {"{dir}/res/.journal.jsonl: line 1 is not a journal line (a journal of an older stigmergy (version 1), whose "
        "lines carry no checksum; finish it with the stigmergy that began it); delete the file or run without "
        "--resume"},
       Setup::kJournal,
       R"(RAW:{"stigmergy_sweep_journal":1,"experiment":"paper","fingerprint":"{fingerprint}","points":6,"replicates":3,"seed":5,"max_minutes":20})"
       "\n"},
      {"ResumeAnotherJournalVersion",
       nullptr,
       {RESUME},
       {"{dir}/res/.journal.jsonl: line 1 is not a journal line (another journal version); delete the file or run "
        "without --resume"},
       Setup::kJournal,
       R"({"stigmergy_sweep_journal":3,"experiment":"paper","fingerprint":"{fingerprint}","points":6,"replicates":3,"seed":5,"max_minutes":20})"
       "\n"},
      {"ResumeALineWithoutItsChecksum",
       nullptr,
       {RESUME},
       {"{dir}/res/.journal.jsonl: line 2 is damaged: it has no checksum (\"check\" last); delete the file or run "
        "without --resume"},
       Setup::kJournal,
       HEADER "RAW:{\"point\":0}\n"},
      {"ResumeCorruptMiddleLine",
       nullptr,
       {RESUME},
       {"{dir}/res/.journal.jsonl: line 2 is not a journal line ([json.exception.parse_error.101] parse error at line "
        "1, column 3: syntax error while parsing object key - invalid literal; last read: '{no'; expected string "
        "literal); delete the file or run without --resume"},
       Setup::kJournal,
       HEADER "{not a journal line}\n"
              R"({"point":0})"
              "\n"},
      {"ResumeCorruptWholeLastLine",
       nullptr,
       {RESUME},
       {"{dir}/res/.journal.jsonl: line 2 is not a journal line ([json.exception.out_of_range.403] key 'replicate' "
        "not found); delete the file or run without --resume"},
       Setup::kJournal,
       HEADER R"({"point":0})"
              "\n"},
      {"ResumeUnequalRecords",
       nullptr,
       {RESUME},
       {"{dir}/res/.journal.jsonl: line 2 is not a journal line (the per-minute records are empty or of unequal "
        "length); delete the file or run without --resume"},
       Setup::kJournal,
       HEADER R"({"point":0,"replicate":0,"seed":1,"minutes_to_single_cluster":null,"pickups":0,)"
              R"("drops":0,"wall_contacts":0,"robot_contacts":0,"steps":0,"wall_s":0,"clusters":[49,40],"largest":[1]})"
              "\n"},
      {"ResumeJournalIsADirectory",
       nullptr,
       {RESUME},
       {"{dir}/res/.journal.jsonl: is not a regular file; delete the file or run without --resume"},
       Setup::kJournalIsADirectory},
      // Experiment files (stigmergy sweep): every problem names the file, the key and the line.
      {"ExperimentMissingFile", nullptr, {"sweep", "{dir}/none.toml", "--out", "{dir}/res"}, {"{dir}/none.toml: no such file"}},
      {"ExperimentSyntaxError",
       "design = \n",
       {SWEEP},
       {"{file}:1:10: TOML syntax error: Error while parsing key-value pair: expected value, saw '\\n'"},
       Setup::kExperiment},
      {"ExperimentUnknownKey", "desing = \"grid\"\n", {SWEEP}, {"{file}: desing = \"grid\": unknown key (line 1)"}, Setup::kExperiment},
      {"ExperimentUnknownDesign",
       "design = \"latin\"\n",
       {SWEEP},
       {"{file}: design = \"latin\": one of grid, one-at-a-time, morris (line 1)"},
       Setup::kExperiment},
      {"ExperimentZeroReplicates",
       "replicates = 0\n",
       {SWEEP},
       {"{file}: replicates = 0: must be an integer in [1, 100000] (line 1)"},
       Setup::kExperiment},
      {"ExperimentFactorWithoutKey",
       "[[factor]]\nvalues = [1]\n",
       {SWEEP},
       {"{file}: factor[1].key = missing: each factor names a scenario key (line 1)"},
       Setup::kExperiment},
      {"ExperimentUnknownFactorKey",
       "[[factor]]\nkey = \"robots.sped_mps\"\nvalues = [0.05]\n",
       {SWEEP},
       {"{file}: robots.sped_mps = 0.05: unknown key (line 3)"},
       Setup::kExperiment},
      {"ExperimentValueOutOfRange",
       "[[factor]]\nkey = \"robots.speed_mps\"\nvalues = [0.05,\n  -1]\n",
       {SWEEP},
       {"{file}: robots.speed_mps = -1: must be a finite number in (0, 100] (line 4)"},
       Setup::kExperiment},
      {"ExperimentNaNValue",
       "[[factor]]\nkey = \"robots.speed_mps\"\nvalues = [nan]\n",
       {SWEEP},
       {"{file}: robots.speed_mps = nan: must be a finite number in (0, 100] (line 3)"},
       Setup::kExperiment},
      {"ExperimentEmptyValues",
       "[[factor]]\nkey = \"robots.speed_mps\"\nvalues = []\n",
       {SWEEP},
       {"{file}: factor[1].values = []: must list at least one value (line 3)"},
       Setup::kExperiment},
      {"ExperimentValuesAndRange",
       "[[factor]]\nkey = \"robots.speed_mps\"\nvalues = [0.05]\nrange = { from = 0.03, to = 0.09, levels = 3 }\n",
       {SWEEP},
       {"{file}: factor[1] = values and range: give one of them (line 1)"},
       Setup::kExperiment},
      {"ExperimentRangeWithoutLevels",
       "[[factor]]\nkey = \"robots.speed_mps\"\nrange = { from = 0.03, to = 0.09 }\n",
       {SWEEP},
       {"{file}: factor[1].range = no levels: a range needs levels (how many values from `from` to `to`) (line 3)"},
       Setup::kExperiment},
      {"ExperimentRangeOfAString",
       "[[factor]]\nkey = \"controller\"\nrange = { from = 1, to = 2, levels = 2 }\n",
       {SWEEP},
       {"{file}: factor[1].range = a range: controller is not a number: list its values (line 3)"},
       Setup::kExperiment},
      {"ExperimentWholeNumbersCollapse",
       "[[factor]]\nkey = \"robots.count\"\nrange = { from = 1, to = 2, levels = 5 }\n",
       {SWEEP},
       {"{file}: factor[1].range = from 1 to 2, 5 levels: robots.count takes whole numbers: the levels must round to "
        "different values (line 3)"},
       Setup::kExperiment},
      {"ExperimentMorrisOneLevel",
       "design = \"morris\"\n[morris]\ntrajectories = 4\nlevels = 1\n[[factor]]\nkey = \"robots.speed_mps\"\n"
       "range = { from = 0.03, to = 0.09 }\n",
       {SWEEP},
       {"{file}: morris.levels = 1: must be an even integer in [2, 10000] (Morris 1991: the step p / (2 (p - 1)) lies "
        "on the grid only for even p) (line 4)"},
       Setup::kExperiment},
      {"ExperimentMorrisNonNumericFactor",
       "design = \"morris\"\n[morris]\ntrajectories = 4\nlevels = 4\n[[factor]]\nkey = \"controller\"\n"
       "values = [\"rules\", \"immune\"]\n",
       {SWEEP},
       {"{file}: factor[1] = controller: a Morris design screens numeric ranges: give range = { from, to }, or cross = "
        "true to repeat the screening at each value (line 5)"},
       Setup::kExperiment},
      {"ExperimentCrossInAGrid",
       "[[factor]]\nkey = \"controller\"\nvalues = [\"rules\"]\ncross = true\n",
       {SWEEP},
       {"{file}: factor[1].cross = true: only for design = \"morris\" or \"one-at-a-time\" (a grid crosses every "
        "factor) (line 4)"},
       Setup::kExperiment},
      {"ExperimentMorrisWithoutItsTable",
       "design = \"morris\"\n[[factor]]\nkey = \"robots.speed_mps\"\nrange = { from = 0.03, to = 0.09 }\n",
       {SWEEP},
       {"{file}: morris = missing: design = \"morris\" needs a [morris] table with trajectories and levels"},
       Setup::kExperiment},
      {"ExperimentMorrisTableInAGrid",
       "[morris]\ntrajectories = 4\nlevels = 4\n",
       {SWEEP},
       {"{file}: morris = a table: only for design = \"morris\" (line 1)"},
       Setup::kExperiment},
      {"ExperimentDuplicateFactor",
       "[[factor]]\nkey = \"robots.count\"\nvalues = [1]\n[[factor]]\nkey = \"robots.count\"\nvalues = [2]\n",
       {SWEEP},
       {"{file}: factor[2].key = \"robots.count\": is already a factor (line 5)"},
       Setup::kExperiment},
      {"ExperimentSeedAsAFactor",
       "[[factor]]\nkey = \"seed\"\nvalues = [1, 2]\n",
       {SWEEP},
       {"{file}: factor[1].key = \"seed\": the replicates set the seeds; vary `replicates` or the top-level seed (line 2)"},
       Setup::kExperiment},
      {"ExperimentMissingScenario",
       "scenario = \"none.toml\"\n",
       {SWEEP},
       {"{file}: scenario = \"none.toml\": {dir}/none.toml: no such file (line 1)"},
       Setup::kExperiment},
      {"ExperimentLogScaleFromZero",
       "[[factor]]\nkey = \"behaviour.backup_s\"\nrange = { from = 0, to = 2, levels = 3, scale = \"log\" }\n",
       {SWEEP},
       {"{file}: factor[1].range = from 0 to 2: a log scale needs from and to above 0 (line 3)"},
       Setup::kExperiment},
      {"ExperimentClaimsWithoutTheirFactors",
       "claims = true\n[[factor]]\nkey = \"controller\"\nvalues = [\"rules\"]\n",
       {SWEEP},
       {"{file}: claims = true: the paper's claims compare controllers and robot counts: add the factors controller and "
        "robots.count (line 1)"},
       Setup::kExperiment},
      {"ExperimentValueBreaksAnotherKey",
       "[[factor]]\nkey = \"arena.width_m\"\nvalues = [0.2]\n",
       {SWEEP},
       {"{file}: pucks.count = 49: more pucks than fit on the layout's 7 x 7 grid in a 0.2 x 0.9 m arena with "
        "radius 0.015 m (at most 25) (with arena.width_m = 0.2, line 3)"},
       Setup::kExperiment},
      {"ExperimentCombinationThatCannotRun",
       "[[factor]]\nkey = \"arena.width_m\"\nvalues = [0.3, 0.9]\n[[factor]]\nkey = \"robots.count\"\nvalues = [2, 40]\n",
       {SWEEP},
       {"{file}: robots.count = 40: more robots than fit at random (their discs may cover at most 40% of the arena) "
        "(line 6) (design point 1: arena.width_m = 0.3, robots.count = 40)"},
       Setup::kExperiment},
      {"ExperimentTooManyRuns",
       "replicates = 100000\n[[factor]]\nkey = \"robots.speed_mps\"\nrange = { from = 0.03, to = 0.09, levels = 200 }\n",
       {SWEEP},
       {"{file}: replicates = 100000 x 200 design points: at most 10000000 runs in one experiment"},
       Setup::kExperiment},
      {"SweepZeroReplicates", "", {SWEEP, "--replicates", "0"}, {"--replicates = 0: must be in [1, 100000]"}, Setup::kExperiment},
      {"SweepZeroMaxMinutes", "", {SWEEP, "--max-minutes", "0"}, {"--max-minutes = 0: must be at least 1"}, Setup::kExperiment},
      {"SweepUnknownOption",
       "",
       {SWEEP, "--bogus"},
       {"The following argument was not expected: --bogus (see stigmergy --help)"},
       Setup::kExperiment},
      {"SweepZeroJobs", "", {SWEEP, "--jobs", "0"}, {"--jobs = 0: must be in [1, 1024]"}, Setup::kExperiment},
      {"SweepZeroThreads", "", {SWEEP, "--threads", "0"}, {"--threads = 0: must be in [1, 256]"}, Setup::kExperiment},
      // plot.
      {"PlotMissingDirectory", nullptr, {"plot", "{dir}/none"}, {"DIR = {dir}/none: no such directory"}},
      // Shards and merge (tests/sweep_shard_test.cpp has the refused shard sets).
      {"ShardBeyondItsCount", nullptr, {"reproduce", "--shard", "4/3", "--out", "{dir}/res"},
       {"--shard = 4/3: K must be in [1, N] = [1, 3]"}},
      {"ShardNotAFraction", nullptr, {"reproduce", "--shard", "2", "--out", "{dir}/res"},
       {"--shard = 2: must be K/N, shard K of N (e.g. 2/8)"}},
      {"MergeNotAShard", nullptr, {"merge", "{dir}", "--out", "{dir}/merged"},
       {"{dir}: holds no journal (.journal.jsonl): not a shard of a sweep"}},
      {"PlotNotAnOutputDirectory",
       nullptr,
       {"plot", "{dir}"},
       {"DIR = {dir}: an output directory of `stigmergy run --out` (minutes.csv, run.json), of `stigmergy reproduce` "
        "(curves.csv), of `stigmergy sweep` (design.csv, points.csv) or of `stigmergy calibrate` (generations.csv, "
        "posterior.csv)"}},
#ifdef STIGMERGY_VIEW_BINARY
      // stigmergy view: checked before any window opens (so with or without a display).
      {"ViewReplayDirMissing", nullptr, {"view", "--replay", "{dir}/nothing"},
       {"--replay = {dir}/nothing: no such directory"}},
      {"ViewReplayDirNotARun", nullptr, {"view", "--replay", "{dir}"},
       {"{dir}/run.json: is missing: --replay needs a directory written by `stigmergy run --out`"}},
      {"ViewReplayWithAScenarioOption", nullptr, {"view", "--replay", "{dir}", "--robots", "3"},
       {"--robots excludes --replay (see stigmergy --help)"}},
      {"ViewScriptUnknownAction", nullptr, {"view", "--script", "{dir}/script.txt"},
       {"{dir}/script.txt: jump 5: unknown action; the actions are step N, decide N, minute N, seek T_S, select I, "
        "select none, pause, play, wait N, speed X, speed max, drag robot I X_M Y_M, drag puck I X_M Y_M, screenshot "
        "NAME, record start, record stop, quit (line 2)"},
       Setup::kScript, nullptr, "step 2\njump 5\n"},
      {"ViewScriptMissing", nullptr, {"view", "--script", "{dir}/nothing.txt"},
       {"{dir}/nothing.txt: cannot be read (missing?)"}},
      // The viewer's paths (issue 23): a directory ran no action and exited 0; /proc/nope was exit 1.
      {"ViewScriptIsADirectory", nullptr, {"view", "--script", "{dir}"}, {"{dir}: is a directory, not a file"}},
      {"ViewScriptUnreadable", nullptr, {"view", "--script", "{dir}/script.txt"},
       {"{dir}/script.txt: cannot be read: Permission denied"}, Setup::kUnreadableScript, nullptr, "step 2\n"},
      {"ViewScreenshotDirCannotBeMade", nullptr, {"view", "--screenshot-dir", "/proc/nope"},
       {"--screenshot-dir = /proc/nope: cannot create the directory: No such file or directory"}},
      {"ViewScreenshotDirIsAFile", nullptr, {"view", "--screenshot-dir", "{dir}/afile"},
       {"--screenshot-dir = {dir}/afile: a file is in the way: the output must be a directory"}},
      {"ViewScreenshotDirReadOnly", nullptr, {"view", "--screenshot-dir", "{dir}/ro"},
       {"--screenshot-dir = {dir}/ro: the directory is not writable: Permission denied"}, Setup::kReadOnlyDir},
      {"ViewBadWindowSize", nullptr, {"view", "--window", "100x5"},
       {"--window = 100x5: WIDTHxHEIGHT in pixels, from 320x240 to 8192x8192"}},
      {"ViewNegativeSpeed", nullptr, {"view", "--speed", "-2"},
       {"--speed = -2: a real-time factor in [0, 1000000] (0: as fast as it goes)"}},
      {"ViewNoRobots", nullptr, {"view", "--robots", "0"}, {"--robots: robots.count = 0: must be an integer in [1, 100000]"}},
      {"ViewNoDisplay", nullptr, {"view"}, {"no display: set DISPLAY or use xvfb-run"}, Setup::kNoDisplay},
#else
      // A build without the window (the sanitize and tsan presets): `stigmergy view` says so.
      {"ViewNotBuilt",
       nullptr,
       {"view"},
       {"view: the viewer was not built (" + (fs::path(STIGMERGY_BINARY).parent_path() / "stigmergy-view").string() +
        " is missing): install its packages with `make deps` (libglfw3-dev, libimgui-dev, libgl-dev) and build "
        "again"}},
#endif
  };
  return rows;
}

// gtest prints a parameter with the failure; the name is all a reader needs.
void PrintTo(const BadInput& row, std::ostream* os) { *os << row.name; }

std::string substitute(std::string s, const std::map<std::string, std::string>& values) {
  for (const auto& [key, value] : values)
    for (std::size_t at = s.find(key); at != std::string::npos; at = s.find(key, at + value.size()))
      s.replace(at, key.size(), value);
  return s;
}


std::string paper_fingerprint() {
  ReproduceOptions o;
  o.base = paper_scenario();
  o.base.controller = std::string(kReproduceControllers[0]);
  o.base.seed = 5;
  o.base.measure.max_minutes = 20;
  o.runs = 3;
  return experiment_fingerprint(reproduce_experiment(o));
}

// A journal's text as the program writes it: each line that is an object with its checksum, but those marked
// "RAW:", which are written as they are (without the mark).
std::string with_checksums(const std::string& text) {
  std::string out;
  for (const std::string& line : lines_of(text)) {
    if (line.rfind("RAW:", 0) == 0) out += line.substr(4) + "\n";
    else if (!line.empty() && line.front() == '{') out += checksummed_line(line) + "\n";
    else out += line + "\n";
  }
  return out;
}

// Root reads and writes past any mode: the shell words that run the program as nobody, as a user would be
// ("" when not root; "skip" when nobody cannot run it).
std::string unprivileged() {
  if (::geteuid() != 0) return "";
  const std::string prefix = "setpriv --reuid=65534 --regid=65534 --clear-groups";
  if (std::system((prefix + " test -x '" + std::string(STIGMERGY_BINARY) + "'").c_str()) != 0) return "skip";
  return prefix;
}

class BadInputTest : public CliTest, public ::testing::WithParamInterface<BadInput> {
 protected:
  void TearDown() override {
    std::error_code ec;
    fs::permissions(scratch_ / "ro", fs::perms::owner_all, fs::perm_options::add, ec);  // so it can be removed
    CliTest::TearDown();
  }
};

TEST_P(BadInputTest, ExitsWithStatus2AndExactlyTheseLines) {
  const BadInput& row = GetParam();
  const std::string file = (scratch_ / "bad.toml").string();
  const std::map<std::string, std::string> values{
      {"{file}", file}, {"{dir}", scratch_.string()}, {"{fingerprint}", paper_fingerprint()}};
  write_file(scratch_ / "afile", "not a directory\n");
  std::string prefix;
  switch (row.setup) {
    case Setup::kNone:
    case Setup::kExperiment:
      break;
    case Setup::kJournal:
      fs::create_directories(scratch_ / "res");
      write_file(scratch_ / "res" / kReproduceJournal, with_checksums(substitute(row.journal, values)));
      write_file(scratch_ / "res" / "runs.csv", "an earlier sweep's results\n");
      break;
    case Setup::kJournalIsADirectory:
      fs::create_directories(scratch_ / "res" / kReproduceJournal);
      break;
    case Setup::kScript:
      write_file(scratch_ / "script.txt", row.script);
      break;
    case Setup::kUnreadableScript:
      write_file(scratch_ / "script.txt", row.script);
      fs::permissions(scratch_ / "script.txt", fs::perms::none);
      prefix = unprivileged();
      if (prefix == "skip") GTEST_SKIP() << "root, and the binary cannot be run as nobody (setpriv missing?)";
      break;
    case Setup::kNoDisplay:
      prefix = "env -u DISPLAY";
      break;
    case Setup::kReadOnlyDir:
      fs::create_directories(scratch_ / "ro");
      write_file(scratch_ / "ro" / "old.csv", "an earlier result\n");
      fs::permissions(scratch_ / "ro", fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                                           fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
      // Root writes into a 0555 directory regardless: run the program as nobody, as a user would be.
      prefix = unprivileged();
      if (prefix == "skip")
        GTEST_SKIP() << "root, and the binary cannot be run as nobody (setpriv missing, or its directory closed)";
      break;
  }

  std::vector<std::string> args;
  for (const std::string& a : row.args) args.push_back(substitute(a, values));
  if (row.body) {
    write_file(file, row.body);
    if (row.setup != Setup::kExperiment) args.insert(args.begin() + (args.empty() ? 0 : 1), {"--scenario", file});
  }
  const bool is_run = !args.empty() && args[0] == "run";
  if (is_run && std::find(args.begin(), args.end(), "--out") == args.end()) {
    args.push_back("--out");
    args.push_back((scratch_ / "out").string());
  }
  // Should a case wrongly pass, it must still end quickly.
  if (is_run && std::find(args.begin(), args.end(), "--max-minutes") == args.end()) {
    args.push_back("--max-minutes");
    args.push_back("1");
  }
  const std::map<std::string, std::string> before = tree(scratch_);

  const testing::CliResult r = run_cli(args, scratch_, prefix);
  EXPECT_EQ(r.status, 2) << "stderr:\n" << r.err;
  EXPECT_EQ(r.out, "") << "nothing may be printed on stdout for bad input";
  std::vector<std::string> expected;
  for (const std::string& line : row.lines) expected.push_back("stigmergy: error: " + substitute(line, values));
  EXPECT_EQ(lines_of(r.err), expected);
  EXPECT_EQ(tree(scratch_), before) << "bad input changed the files";
}

INSTANTIATE_TEST_SUITE_P(Cases, BadInputTest, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<BadInput>& p) { return std::string(p.param.name); });

TEST(BadInputTable, HasAtLeastFortyDistinctCases) {
  std::set<std::string> names;
  for (const BadInput& row : cases()) {
    EXPECT_TRUE(names.insert(row.name).second) << row.name;
    EXPECT_FALSE(row.lines.empty()) << row.name;
  }
  EXPECT_GE(names.size(), 40u);
}

class BadInputOutput : public CliTest {};

TEST_F(BadInputOutput, GoodInputDoesWriteTheOutput) {
  // The counterpart of the table: the same command with a valid file succeeds and writes its three files.
  const fs::path file = scratch_ / "good.toml", out = scratch_ / "out";
  write_file(file, "[robots]\nradius_m = 0.036\n");
  const testing::CliResult r =
      run_cli({"run", "--scenario", file.string(), "--max-minutes", "1", "--out", out.string()}, scratch_);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  for (const char* f : {"minutes.csv", "pucks.csv", "run.json"}) EXPECT_TRUE(fs::exists(out / f)) << f;
}

// A full disk. Where the test may mount (root), the output directory is a tmpfs of a few KiB, and the disk
// really is full (ENOSPC). Elsewhere a file-size limit stands in (ulimit -f, with SIGXFSZ ignored, so that a
// write fails with EFBIG): the same code path, the same guarantees. STIGMERGY_TEST_NO_MOUNT=1 forces the latter.
class FullDisk : public CliTest {
 protected:
  // Makes `dir` a disk of `kib` KiB, or limits each file to `file_kib` KiB where it cannot; returns the shell
  // prefix to run the program with.
  std::string fill(const fs::path& dir, int kib, int file_kib) {
    fs::create_directories(dir);
    if (::geteuid() == 0 && !std::getenv("STIGMERGY_TEST_NO_MOUNT") &&
        std::system(fmt::format("mount -t tmpfs -o size={}k tmpfs '{}' 2>/dev/null", kib, dir.string()).c_str()) == 0) {
      mounted_ = dir;
      return "";
    }
    return fmt::format("ulimit -f {}; trap '' XFSZ;", file_kib * 2);  // dash counts 512-byte blocks
  }
  void make_room() {
    if (!mounted_.empty()) {
      ASSERT_EQ(std::system(fmt::format("mount -o remount,size=64m '{}'", mounted_.string()).c_str()), 0);
    }
  }
  void TearDown() override {
    if (!mounted_.empty()) (void)std::system(fmt::format("umount '{}'", mounted_.string()).c_str());
    CliTest::TearDown();
  }
  bool real() const { return !mounted_.empty(); }
  fs::path mounted_;
};

// One error line, the last (reproduce's notes and progress lines may come before it), naming the system's
// reason.
bool names_a_full_disk(const std::string& err) {
  const std::vector<std::string> lines = lines_of(err);
  if (lines.empty() || lines.back().rfind("stigmergy: error: ", 0) != 0) return false;
  for (std::size_t i = 0; i + 1 < lines.size(); ++i)
    if (lines[i].rfind("reproduce: ", 0) != 0 && lines[i].rfind("stigmergy: note: ", 0) != 0) return false;
  return lines.back().find("No space left on device") != std::string::npos ||
         lines.back().find("File too large") != std::string::npos;
}

TEST_F(FullDisk, RunLeavesTheOutputDirectoryAsItWas) {
  const fs::path out = scratch_ / "out";
  const std::string prefix = fill(out, 40, 40);  // pucks.csv alone is 43 KB after 20 minutes
  write_file(out / "minutes.csv", "an earlier run's minutes\n");
  write_file(out / "snapshot-00.png", "an earlier run's picture\n");
  const std::map<std::string, std::string> before = tree(out);
  const testing::CliResult r = run_cli({"run", "--max-minutes", "20", "--out", out.string()}, scratch_, prefix);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(names_a_full_disk(r.err)) << (real() ? "tmpfs: " : "ulimit: ") << r.err;
  EXPECT_EQ(tree(out), before) << "a failed run changed its output directory";
}

TEST_F(FullDisk, ReproduceKeepsItsJournalAndResumesOnceThereIsRoom) {
  const fs::path out = scratch_ / "out";
  const std::string prefix = fill(out, 24, 10);  // the journal (5 KB) fits; summary.json (15 KB) and the rest do not
  const std::vector<std::string> args{"reproduce", "--runs",      "2", "--max-minutes", "30",
                                      "--seed",    "11",          "--no-figures", "--jobs", "2",
                                      "--resume",  "--out", out.string()};
  const testing::CliResult r = run_cli(args, scratch_, prefix);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(names_a_full_disk(r.err)) << (real() ? "tmpfs: " : "ulimit: ") << r.err;
  // Nothing but the journal, whole lines only, and every run in it.
  std::set<std::string> names;
  for (const fs::directory_entry& e : fs::directory_iterator(out)) names.insert(e.path().filename().string());
  EXPECT_EQ(names, std::set<std::string>{kReproduceJournal});
  const std::string journal = read_file(out / kReproduceJournal);
  EXPECT_TRUE(journal.ends_with('\n'));
  EXPECT_EQ(std::count(journal.begin(), journal.end(), '\n'), 1 + 6 * 2);

  make_room();
  const testing::CliResult again = run_cli(args, scratch_);
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.out.find("(12 resumed, 0 computed)"), std::string::npos) << again.out;
  const testing::CliResult fresh =
      run_cli({"reproduce", "--runs", "2", "--max-minutes", "30", "--seed", "11", "--no-figures", "--out",
               (scratch_ / "fresh").string()},
              scratch_);
  ASSERT_EQ(fresh.status, 0) << fresh.err;
  for (const char* name : {"runs.csv", "curves.csv", "summary.csv", "comparisons.csv", "summary.json", "claims.md"})
    EXPECT_EQ(read_file(out / name), read_file(scratch_ / "fresh" / name)) << name;
}

}  // namespace
}  // namespace stigmergy
