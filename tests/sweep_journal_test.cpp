// The journal's integrity (src/experiment/sweep_journal.cpp, issue 23): every line carries a checksum of its
// content, and every run read back is checked against the experiment. In process, each field the
// plausibility check covers is tampered with and the checksum made anew (a forger's line), and a line is
// changed while its checksum stays old; through the binary, --resume of a finished and of an interrupted sweep
// and merge of shards refuse such journals with exit 2, naming the file and line, and write nothing.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "experiment/sweep_journal.hpp"
#include "experiment/sweep_plan.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/sweep.hpp"

namespace stigmergy {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;
using testing::lines_of;
using testing::read_file;
using testing::write_file;

// 2 points x 2 replicates of 2 minutes: runs of the paper's 49 pucks and 2 robots.
constexpr const char* kExperiment =
    "name = \"j\"\nreplicates = 2\nmax_minutes = 2\nseed = 4\n"
    "[[factor]]\nkey = \"controller\"\nvalues = [\"rules\", \"random\"]\n";

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

// FNV-1a 64, written out here again so that the checksum's algorithm is pinned, not just self-consistent.
std::string fnv1a64_hex(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : bytes) h = (h ^ c) * 0x100000001b3ULL;
  return fmt::format("{:016x}", h);
}

TEST(JournalChecksum, IsFnv1a64OfTheObjectWithoutIt) {
  EXPECT_EQ(checksummed_line(R"({"a":1})"), R"({"a":1,"check":")" + fnv1a64_hex(R"({"a":1})") + R"("})");
  EXPECT_EQ(checksummed_line("{}"), R"({"check":")" + fnv1a64_hex("{}") + R"("})");
  std::string why;
  EXPECT_EQ(checked_object(checksummed_line(R"({"a":[1,2]})"), why), std::optional<std::string>(R"({"a":[1,2]})"));
  EXPECT_EQ(checked_object(checksummed_line("{}"), why), std::optional<std::string>("{}"));
  for (const std::string& bad : {std::string(R"({"a":1})"), std::string(R"({"a":1,"check":"0123"})"),
                                 std::string(R"({"check":"0123456789abcdef","a":1})"), std::string(""),
                                 std::string("\"}"), std::string(R"(x"check":"0123456789abcdef"})")})
    EXPECT_FALSE(checked_object(bad, why)) << bad;
  // One byte changed anywhere in the content is found.
  const std::string line = checksummed_line(R"({"pickups":5,"drops":4})");
  for (std::size_t i = 1; i + 30 < line.size(); ++i) {
    std::string changed = line;
    changed[i] = changed[i] == '5' ? '6' : '5';
    EXPECT_FALSE(checked_object(changed, why)) << changed;
  }
}

// A plan, and runs of it as the engine journals them, built by hand so that every field is known.
class JournalChecks : public ::testing::Test {
 protected:
  Experiment e_ = parse_experiment(kExperiment, "j.toml");
  SweepPlan plan_ = make_plan(e_);
  JournalHeader header_ = journal_header(e_, plan_, Shard{}, "");

  // Censored at the cap of 2 minutes; or (finished) one cluster of every puck at minute 2.
  SweepRun run(int point, int replicate, bool finished = false) const {
    SweepRun r;
    r.point = point;
    r.replicate = replicate;
    r.seed = plan_.seeds[point][replicate];
    r.clusters = {49, 40, finished ? 1 : 35};
    r.largest = {1, 3, finished ? 49 : 4};
    if (finished) r.minutes_to_single_cluster = 2;
    r.counters.pickups = 12;
    r.counters.drops = 11;
    r.counters.wall_contacts = 3;
    r.counters.robot_contacts = 1;
    r.steps = 2 * 6000;  // two minutes of 0.01 s steps
    r.wall_s = 0.25;
    r.cpu_s = 0.25;
    return r;
  }
  std::string journal(const std::vector<std::string>& run_lines, const Shard& shard = {}) const {
    JournalHeader h = header_;
    h.shard = shard.index;
    h.shards = shard.count;
    std::string text = journal_header_line(h);
    for (const std::string& l : run_lines) text += l + (l.empty() || l.back() != '\n' ? "\n" : "");
    return text;
  }
  // The journal read and checked as --resume (or merge, with a shard) reads it: "" when it passes, else the
  // message.
  std::string refusal(const std::string& text, const Shard& shard = {}) const {
    try {
      JournalContents c = parse_journal(text, "j/.journal.jsonl", kResumeAdvice);
      check_journal_runs(c, plan_, shard, "j/.journal.jsonl", kResumeAdvice);
      return "";
    } catch (const InputError& error) {
      return error.problems().at(0).line();
    }
  }
  static std::string line(const SweepRun& r) {
    const std::string l = journal_run_line(r);
    return l.substr(0, l.size() - 1);
  }
};

TEST_F(JournalChecks, TrueRunsPass) {
  EXPECT_EQ(refusal(journal({line(run(0, 0)), line(run(1, 0, true)), line(run(0, 1)), line(run(1, 1))})), "");
  // A run journalled twice with the same results (only its timing may differ) is read once.
  SweepRun again = run(0, 0);
  again.wall_s = 9.0;
  JournalContents c = parse_journal(journal({line(run(0, 0)), line(again)}), "j", kResumeAdvice);
  check_journal_runs(c, plan_, Shard{}, "j", kResumeAdvice);
  EXPECT_EQ(c.runs.size(), 1u);
  EXPECT_EQ(c.run_lines, std::vector<int>{2});
}

// Each field the plausibility check covers, set to what no run of this plan can have, checksum made anew.
TEST_F(JournalChecks, EachImplausibleFieldIsRefusedNamingItsLine) {
  struct Tamper {
    const char* name;
    bool finished;  // of the finished run (else the censored one)
    std::function<void(nlohmann::ordered_json&)> edit;
    std::string expected;  // after "j/.journal.jsonl: line 2 is not a run of this sweep (point P, replicate R: "
  };
  const std::uint64_t seed = plan_.seeds[0][0];
  const std::vector<Tamper> tampers{
      {"point beyond the design", false, [](nlohmann::ordered_json& j) { j["point"] = 2; },
       "the design has points 0 to 1"},
      {"negative point", false, [](nlohmann::ordered_json& j) { j["point"] = -1; }, "the design has points 0 to 1"},
      {"replicate beyond the design", false, [](nlohmann::ordered_json& j) { j["replicate"] = 2; },
       "the design has replicates 0 to 1"},
      {"another seed", false, [&](nlohmann::ordered_json& j) { j["seed"] = seed + 1; },
       fmt::format("seed {}, where the plan has {}", seed + 1, seed)},
      // The issue's case: null to 5 past the cap.
      {"minutes past the cap", false, [](nlohmann::ordered_json& j) { j["minutes_to_single_cluster"] = 5; },
       "minutes_to_single_cluster = 5: outside [0, 2] (the cap)"},
      {"negative minutes", false, [](nlohmann::ordered_json& j) { j["minutes_to_single_cluster"] = -1; },
       "minutes_to_single_cluster = -1: outside [0, 2] (the cap)"},
      {"minutes the records do not end at", false,
       [](nlohmann::ordered_json& j) { j["minutes_to_single_cluster"] = 2; },
       "minutes_to_single_cluster = 2, but the records end at minute 2 with 35 clusters"},
      {"a finished run made censored", true,
       [](nlohmann::ordered_json& j) { j["minutes_to_single_cluster"] = nullptr; },
       "minutes_to_single_cluster = null (censored at the cap of 2), but the records end at minute 2 with 1 cluster"},
      {"a censored run that stopped early", false,
       [](nlohmann::ordered_json& j) {
         j["clusters"] = {49, 40};
         j["largest"] = {1, 3};
         j["steps"] = 6000;
       },
       "minutes_to_single_cluster = null (censored at the cap of 2), but the records end at minute 1 with 40 "
       "clusters"},
      {"records past the cap", false,
       [](nlohmann::ordered_json& j) {
         j["clusters"].push_back(30);
         j["largest"].push_back(5);
       },
       "records to minute 3: past the cap of 2 minutes"},
      {"one cluster before the end", false,
       [](nlohmann::ordered_json& j) {
         j["clusters"][1] = 1;
         j["largest"][1] = 49;
       },
       "one cluster of every puck at minute 1, but the run went on to minute 2"},
      {"no cluster", false, [](nlohmann::ordered_json& j) { j["clusters"][1] = 0; },
       "clusters = 0 at minute 1: outside [1, 49] (the pucks)"},
      {"more clusters than pucks", false, [](nlohmann::ordered_json& j) { j["clusters"][0] = 50; },
       "clusters = 50 at minute 0: outside [1, 49] (the pucks)"},
      {"a largest cluster beyond the pucks", false, [](nlohmann::ordered_json& j) { j["largest"][2] = 50; },
       "largest cluster = 50 with 35 clusters at minute 2: more pucks than the 49"},
      {"clusters and largest together beyond the pucks", false, [](nlohmann::ordered_json& j) { j["largest"][2] = 20; },
       "largest cluster = 20 with 35 clusters at minute 2: more pucks than the 49"},
      {"no largest cluster", false, [](nlohmann::ordered_json& j) { j["largest"][0] = 0; },
       "largest cluster = 0 with 49 clusters at minute 0: more pucks than the 49"},
      {"more drops than pick-ups", false, [](nlohmann::ordered_json& j) { j["drops"] = 13; },
       "pickups = 12, drops = 13: a robot holds at most one puck (2 robots)"},
      {"more pucks held than robots", false, [](nlohmann::ordered_json& j) { j["pickups"] = 14; },
       "pickups = 14, drops = 11: a robot holds at most one puck (2 robots)"},
      {"negative pick-ups", false,
       [](nlohmann::ordered_json& j) {
         j["pickups"] = -1;
         j["drops"] = -1;
       },
       "pickups = -1: negative"},
      {"negative wall contacts", false, [](nlohmann::ordered_json& j) { j["wall_contacts"] = -1; },
       "wall_contacts = -1: negative"},
      {"negative robot contacts", false, [](nlohmann::ordered_json& j) { j["robot_contacts"] = -1; },
       "robot_contacts = -1: negative"},
      // One a step for each robot (or pair): 12,000 steps of 2 robots.
      {"more pick-ups than steps", false,
       [](nlohmann::ordered_json& j) {
         j["pickups"] = 24001;
         j["drops"] = 24000;
       },
       "pickups = 24001: past one a step for each robot (12000 steps x 2 robots)"},
      {"more wall contacts than steps", false, [](nlohmann::ordered_json& j) { j["wall_contacts"] = 24001; },
       "wall_contacts = 24001: past one a step for each robot (12000 steps x 2 robots)"},
      {"more robot contacts than steps", false, [](nlohmann::ordered_json& j) { j["robot_contacts"] = 12001; },
       "robot_contacts = 12001: past one a step for each pair of robots (12000 steps x 1 pair)"},
      {"steps the minutes do not make", false, [](nlohmann::ordered_json& j) { j["steps"] = 12001; },
       "steps = 12001: 2 minutes recorded make 12000"},
      {"a negative wall time", false, [](nlohmann::ordered_json& j) { j["wall_s"] = -1.0; },
       "wall_s = -1, cpu_s = 0.25: not times"},
      {"a negative CPU time", false, [](nlohmann::ordered_json& j) { j["cpu_s"] = -1.0; },
       "wall_s = 0.25, cpu_s = -1: not times"},
  };
  for (const Tamper& t : tampers) {
    const SweepRun r = run(0, 0, t.finished);
    std::string why;
    nlohmann::ordered_json j = nlohmann::ordered_json::parse(*checked_object(line(r), why));
    t.edit(j);
    const std::string text = journal({checksummed_line(j.dump())});
    EXPECT_EQ(refusal(text), fmt::format("j/.journal.jsonl: line 2 is not a run of this sweep (point {}, replicate {}: "
                                         "{}); delete the file or run without --resume",
                                         j["point"].get<int>(), j["replicate"].get<int>(), t.expected))
        << t.name;
  }
}

// A whole number that is a float, or past its type, is refused before any check (fuzz_journal found a seed of
// 5.3e19 converted to an integer, undefined behaviour; a point of 2^32 would have been point 0).
TEST_F(JournalChecks, NumbersOutsideTheirTypeAreRefused) {
  const std::string seed = std::to_string(plan_.seeds[0][0]);
  struct Case {
    std::string from, to, expected;
  };
  const std::vector<Case> cases{
      {"\"seed\":" + seed, "\"seed\":53018512293447960705",
       "seed = 5.301851229344796e+19: not a whole number in [0, 18446744073709551615]"},
      {"\"point\":0", "\"point\":4294967296", "point = 4294967296: not a whole number in [-2147483648, 2147483647]"},
      {"\"replicate\":0", "\"replicate\":0.0", "replicate = 0.0: not a whole number in [-2147483648, 2147483647]"},
      {"\"pickups\":12", "\"pickups\":1e300", "pickups = 1e+300: not a whole number in [-9223372036854775808, "
                                                "9223372036854775807]"},
      {"\"clusters\":[49,40,35]", "\"clusters\":[49,40.5,35]",
       "clusters[1] = 40.5: not a whole number in [-2147483648, 2147483647]"},
      {"\"clusters\":[49,40,35]", "\"clusters\":7", "clusters is not an array"},
  };
  for (const Case& c : cases) {
    std::string why;
    std::string object = *checked_object(line(run(0, 0)), why);
    const std::size_t at = object.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from;
    object.replace(at, c.from.size(), c.to);
    EXPECT_EQ(refusal(journal({checksummed_line(object)})),
              "j/.journal.jsonl: line 2 is not a journal line (" + c.expected +
                  "); delete the file or run without --resume")
        << c.to;
  }
}

TEST_F(JournalChecks, ARunOfAnotherShardIsRefused) {
  // Sweep order is replicate-major: run (1, 0) is run 1, shard 2/2's.
  const std::string text = journal({line(run(0, 0)), line(run(1, 0))}, Shard{1, 2});
  EXPECT_EQ(refusal(text, Shard{1, 2}),
            "j/.journal.jsonl: line 3 is not a run of this sweep (point 1, replicate 0: not a "
            "run of shard 1/2); delete the file or run without --resume");
  EXPECT_EQ(refusal(journal({line(run(1, 0))}, Shard{2, 2}), Shard{2, 2}), "");
}

TEST_F(JournalChecks, AConflictingDuplicateIsRefused) {
  SweepRun other = run(0, 0);
  other.counters.pickups += 1;
  other.counters.drops += 1;
  EXPECT_EQ(
      refusal(journal({line(run(0, 0)), line(run(1, 0)), line(other)})),
      "j/.journal.jsonl: line 4 is not a run of this sweep (point 0, replicate 0: journalled on line 2 with other "
      "results); delete the file or run without --resume");
}

TEST_F(JournalChecks, ALineChangedWhileItsChecksumStaysOldIsRefused) {
  const std::string good = line(run(1, 0));
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"\"pickups\":12", "\"pickups\":6"},
           {"\"minutes_to_single_cluster\":null", "\"minutes_to_single_cluster\":1"},
           {"\"point\":1", "\"point\":0"},
           {"[49,40,35]", "[49,40,36]"}}) {
    std::string changed = good;
    ASSERT_NE(changed.find(from), std::string::npos) << from;
    changed.replace(changed.find(from), from.size(), to);
    std::string why;
    ASSERT_FALSE(checked_object(changed, why));
    const std::string old_sum = changed.substr(changed.size() - 18, 16);
    EXPECT_EQ(refusal(journal({line(run(0, 0)), changed})),
              fmt::format("j/.journal.jsonl: line 3 is damaged: its checksum {} is not that of its content ({}): the "
                          "line was changed after it was written; delete the file or run without --resume",
                          old_sum, fnv1a64_hex(changed.substr(0, changed.size() - 28) + "}")))
        << to;
  }
  // The header too.
  std::string text = journal({line(run(0, 0))});
  text.replace(text.find("\"seed\":4"), 8, "\"seed\":5");
  EXPECT_NE(refusal(text).find("line 1 is damaged: its checksum"), std::string::npos) << refusal(text);
}

TEST_F(JournalChecks, ATornLastLineIsARunToDoAgain) {
  const std::string whole = line(run(1, 0));
  const std::string text = journal({line(run(0, 0))}) + whole.substr(0, whole.size() / 2);  // no newline
  JournalContents c = parse_journal(text, "j", kResumeAdvice);
  check_journal_runs(c, plan_, Shard{}, "j", kResumeAdvice);
  EXPECT_TRUE(c.torn_tail);
  EXPECT_EQ(c.runs.size(), 1u);
  EXPECT_EQ(c.valid_bytes, text.size() - whole.size() / 2);
  // Even a whole line without its newline: its write was not finished.
  JournalContents d = parse_journal(journal({line(run(0, 0))}) + whole, "j", kResumeAdvice);
  EXPECT_TRUE(d.torn_tail);
  EXPECT_EQ(d.runs.size(), 1u);
}

// Through the binary: a finished sweep, an interrupted one, and shards.
class JournalCli : public testing::CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    file_ = scratch_ / "j.toml";
    write_file(file_, kExperiment);
  }
  std::string dir(const std::string& name) const { return (scratch_ / name).string(); }
  CliResult cli(std::vector<std::string> args) { return testing::run_cli(args, scratch_); }
  CliResult sweep(const std::string& out, const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args{"sweep", file_.string(), "--out", dir(out), "--no-figures", "--jobs", "1"};
    args.insert(args.end(), extra.begin(), extra.end());
    return cli(args);
  }
  std::string journal_path(const std::string& out) const { return dir(out) + "/.journal.jsonl"; }
  // Line `n` (from 1) of a journal with `edit` applied and its checksum made anew.
  static std::string forge(const std::string& text, int n, const std::function<void(nlohmann::ordered_json&)>& edit) {
    std::vector<std::string> lines = lines_of(text);
    std::string why;
    nlohmann::ordered_json j = nlohmann::ordered_json::parse(*checked_object(lines.at(n - 1), why));
    edit(j);
    lines[n - 1] = checksummed_line(j.dump());
    return joined(lines);
  }
  // Line `n` with its first `from` replaced by `to`, the checksum left as it was.
  static std::string change(const std::string& text, int n, const std::string& from, const std::string& to) {
    std::vector<std::string> lines = lines_of(text);
    std::string& l = lines.at(n - 1);
    const std::size_t at = l.find(from);
    EXPECT_NE(at, std::string::npos) << from << " in " << l;
    if (at != std::string::npos) l.replace(at, from.size(), to);
    return joined(lines);
  }
  // `args` refused with exit 2 and exactly `line` on stderr, every file left as it was.
  void expect_refused(const std::function<CliResult()>& command, const std::string& line, const std::string& what) {
    const std::map<std::string, std::string> before = testing::tree(scratch_);
    const CliResult r = command();
    EXPECT_EQ(r.status, 2) << what << ": " << r.err;
    EXPECT_EQ(r.err, "stigmergy: error: " + line + "\n") << what;
    EXPECT_EQ(testing::tree(scratch_), before) << what << ": a refused command changed the files";
  }
  fs::path file_;
};

TEST_F(JournalCli, ResumeRefusesATamperedJournalOfAFinishedSweep) {
  ASSERT_EQ(sweep("res").status, 0);
  const std::string journal = read_file(journal_path("res"));
  const std::string runs = read_file(dir("res") + "/runs.csv");
  const std::vector<std::string> lines = lines_of(journal);
  ASSERT_EQ(lines.size(), 5u);
  auto resume = [&] { return sweep("res", {"--resume"}); };
  const std::string path = journal_path("res");
  const std::string pickups = nlohmann::json::parse(*[&] {
                                std::string why;
                                return checked_object(lines[2], why);
                              }())["pickups"]
                                  .dump();

  // The issue's case: pick-ups changed by hand, the checksum left as it was.
  write_file(path,
             change(journal, 3, "\"pickups\":" + pickups, "\"pickups\":" + std::to_string(std::stoi(pickups) + 1)));
  const CliResult stale = resume();
  EXPECT_EQ(stale.status, 2) << stale.err;
  EXPECT_NE(stale.err.find(path + ": line 3 is damaged: its checksum"), std::string::npos) << stale.err;
  EXPECT_EQ(read_file(dir("res") + "/runs.csv"), runs);
  // The issue's other case, checksum made anew: a censored run given a time past the 2-minute cap.
  write_file(path, forge(journal, 4, [](nlohmann::ordered_json& j) { j["minutes_to_single_cluster"] = 5; }));
  expect_refused(resume,
                 path +
                     ": line 4 is not a run of this sweep (point 0, replicate 1: minutes_to_single_cluster = 5: "
                     "outside [0, 2] (the cap)); delete the file or run without --resume",
                 "minutes past the cap");
  // A conflicting duplicate: the same run again with other pick-ups (and drops, so that it stays plausible).
  std::string duplicate = forge(journal, 2, [](nlohmann::ordered_json& j) {
    j["pickups"] = j["pickups"].get<int>() + 1;
    j["drops"] = j["drops"].get<int>() + 1;
  });
  write_file(path, journal + lines_of(duplicate)[1] + "\n");
  expect_refused(resume,
                 path +
                     ": line 6 is not a run of this sweep (point 0, replicate 0: journalled on line 2 with other "
                     "results); delete the file or run without --resume",
                 "conflicting duplicate");
  // The journal as it was: resumed, nothing to compute, the same files.
  write_file(path, journal);
  const CliResult fine = resume();
  EXPECT_EQ(fine.status, 0) << fine.err;
  EXPECT_EQ(read_file(dir("res") + "/runs.csv"), runs);
}

TEST_F(JournalCli, ResumeRefusesATamperedJournalOfAnInterruptedSweep) {
  ASSERT_EQ(sweep("whole").status, 0);
  const std::vector<std::string> lines = lines_of(read_file(journal_path("whole")));
  // What a sweep killed after two runs leaves: the header and two lines, no result file.
  fs::create_directories(dir("res"));
  const std::string path = journal_path("res");
  const std::string interrupted = joined({lines[0], lines[1], lines[2]});
  auto resume = [&] { return sweep("res", {"--resume"}); };
  write_file(path, forge(interrupted, 2, [](nlohmann::ordered_json& j) { j["clusters"][0] = 0; }));
  expect_refused(resume,
                 path +
                     ": line 2 is not a run of this sweep (point 0, replicate 0: clusters = 0 at minute 0: outside "
                     "[1, 49] (the pucks)); delete the file or run without --resume",
                 "no cluster");
  write_file(path, forge(interrupted, 3, [](nlohmann::ordered_json& j) { j["seed"] = 1; }));
  const CliResult seed = resume();
  EXPECT_EQ(seed.status, 2);
  EXPECT_NE(seed.err.find(": line 3 is not a run of this sweep (point 1, replicate 0: seed 1, where the plan has "),
            std::string::npos)
      << seed.err;
  write_file(path, change(interrupted, 2, "\"steps\":", "\"steps\":1"));
  const CliResult stale = resume();
  EXPECT_EQ(stale.status, 2);
  EXPECT_NE(stale.err.find(": line 2 is damaged: its checksum"), std::string::npos) << stale.err;
  EXPECT_EQ(fs::directory_iterator(dir("res"))->path().filename(), ".journal.jsonl");  // nothing else written
  // Untouched, with a torn third run: resumed, the torn run done again, the files of the whole sweep.
  write_file(path, interrupted + lines[3].substr(0, 40));
  const CliResult resumed = resume();
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("2 of 4 runs found"), std::string::npos) << resumed.err;
  EXPECT_NE(resumed.err.find("a torn last line was discarded"), std::string::npos) << resumed.err;
  for (const char* f : {"design.csv", "runs.csv", "points.csv"})
    EXPECT_EQ(read_file(dir("res") + "/" + f), read_file(dir("whole") + "/" + f)) << f;
}

TEST_F(JournalCli, MergeRefusesATamperedShard) {
  for (const char* k : {"1/2", "2/2"}) {
    const std::string name = std::string("s") + k[0];
    ASSERT_EQ(cli({"sweep", file_.string(), "--shard", k, "--out", dir(name), "--no-figures", "--jobs", "1"}).status,
              0);
  }
  const std::string s2 = journal_path("s2");
  const std::string shard2 = read_file(s2);
  auto merge = [&] { return cli({"merge", dir("s1"), dir("s2"), "--out", dir("merged"), "--no-figures"}); };
  write_file(s2, change(shard2, 2, "\"drops\":", "\"drops\":1"));
  const CliResult stale = merge();
  EXPECT_EQ(stale.status, 2) << stale.err;
  EXPECT_NE(stale.err.find(s2 + ": line 2 is damaged: its checksum"), std::string::npos) << stale.err;
  EXPECT_NE(stale.err.find("; run that shard again into an empty directory"), std::string::npos) << stale.err;
  EXPECT_FALSE(fs::exists(dir("merged")));
  write_file(s2, forge(shard2, 3, [](nlohmann::ordered_json& j) { j["minutes_to_single_cluster"] = 5; }));
  expect_refused(merge,
                 s2 + ": line 3 is not a run of this sweep (point 1, replicate 1: minutes_to_single_cluster = 5: "
                      "outside [0, 2] (the cap)); run that shard again into an empty directory",
                 "merge, minutes past the cap");
  write_file(s2, forge(shard2, 2, [](nlohmann::ordered_json& j) { j["point"] = 0; }));  // run (0, 0) is shard 1's
  expect_refused(merge,
                 s2 + ": line 2 is not a run of this sweep (point 0, replicate 0: not a run of shard 2/2); run that "
                      "shard again into an empty directory",
                 "merge, a run moved to another point");
  const std::string contacts =
      forge(shard2, 2, [](nlohmann::ordered_json& j) { j["robot_contacts"] = j["robot_contacts"].get<int>() + 1; });
  write_file(s2, shard2 + lines_of(contacts)[1] + "\n");
  expect_refused(merge,
                 s2 + ": line 4 is not a run of this sweep (point 1, replicate 0: journalled on line 2 with other "
                      "results); run that shard again into an empty directory",
                 "merge, a conflicting duplicate");
  write_file(s2, shard2);
  const CliResult fine = merge();
  EXPECT_EQ(fine.status, 0) << fine.err;
}

// Minor of issue 23: the experiment file edited after the shards ran was blamed on "shard 1".
TEST_F(JournalCli, MergeAfterTheExperimentFileChangedSaysSoAndBlamesNoShard) {
  for (const char* k : {"1/2", "2/2"}) {
    const std::string name = std::string("s") + k[0];
    ASSERT_EQ(cli({"sweep", file_.string(), "--shard", k, "--out", dir(name), "--no-figures", "--jobs", "1"}).status,
              0);
  }
  write_file(file_, std::string(kExperiment) + "\n[[factor]]\nkey = \"robots.speed_mps\"\nvalues = [0.05, 0.06]\n");
  const CliResult m = cli({"merge", dir("s1"), dir("s2"), "--out", dir("merged"), "--no-figures"});
  EXPECT_EQ(m.status, 2) << m.err;
  EXPECT_EQ(m.err.rfind("stigmergy: error: merge: the experiment made again from the shards' recipe (the experiment "
                        "file " +
                            file_.string() + " in ",
                        0),
            0u)
      << m.err;
  EXPECT_NE(m.err.find("is not the one they ran (\"j\", fingerprint "), std::string::npos) << m.err;
  EXPECT_NE(m.err.find("its files changed after the shards ran"), std::string::npos) << m.err;
  EXPECT_EQ(m.err.find("is a shard of another experiment"), std::string::npos) << m.err;
  EXPECT_EQ(std::count(m.err.begin(), m.err.end(), '\n'), 1) << m.err;
  EXPECT_FALSE(fs::exists(dir("merged")));
}

// One experiment per directory (issue 23): a Morris sweep, then a grid sweep into the same --out.
TEST_F(JournalCli, ASecondExperimentIntoTheSameOutIsRefusedUnlessForced) {
  const fs::path morris = scratch_ / "m.toml";
  write_file(morris,
             "name = \"m\"\ndesign = \"morris\"\nreplicates = 1\nmax_minutes = 1\n[morris]\ntrajectories = 2\n"
             "levels = 4\n[[factor]]\nkey = \"robots.speed_mps\"\nrange = { from = 0.04, to = 0.08 }\n");
  const CliResult first = cli({"sweep", morris.string(), "--out", dir("out"), "--jobs", "1"});
  ASSERT_EQ(first.status, 0) << first.err;
  ASSERT_TRUE(fs::exists(dir("out") + "/effects.csv"));
  ASSERT_TRUE(fs::exists(dir("out") + "/morris.png"));
  write_file(dir("out") + "/notes.txt", "the user's own file\n");
  const std::string fingerprint = experiment_fingerprint(load_experiment(morris.string()));
  expect_refused([&] { return sweep("out"); },
                 "--out = " + dir("out") + ": holds another experiment's results (\"m\", fingerprint " + fingerprint +
                     ", 4 points x 1 replicates): give another --out, or --force to replace them",
                 "a grid over a Morris screening");
  expect_refused([&] { return sweep("out", {"--resume"}); },
                 "--resume = " + journal_path("out") +
                     ": was made with another experiment, scenario, replicates, seed or cap (\"m\": fingerprint " +
                     fingerprint + ", 4 points x 1 replicates, seed 1, max-minutes 1; now \"j\": " +
                     experiment_fingerprint(load_experiment(file_.string())) +
                     ", 2 x 2, 4, 2): run without --resume to start again",
                 "resume over a Morris screening");
  // Forced: nothing of the Morris screening is left, and plot draws no morris.png into the grid's report.
  const CliResult forced = cli({"sweep", file_.string(), "--out", dir("out"), "--jobs", "1", "--force"});
  ASSERT_EQ(forced.status, 0) << forced.err;
  for (const char* gone : {"effects.csv", "morris.png", "morris.svg", "morris.gp"})
    EXPECT_FALSE(fs::exists(dir("out") + "/" + gone)) << gone;
  EXPECT_EQ(read_file(dir("out") + "/notes.txt"), "the user's own file\n");
  ASSERT_EQ(cli({"plot", dir("out")}).status, 0);
  EXPECT_FALSE(fs::exists(dir("out") + "/morris.png"));
  EXPECT_EQ(read_file(dir("out") + "/report.html").find("morris"), std::string::npos);
  // The same experiment again starts afresh, as before; --resume continues it.
  EXPECT_EQ(sweep("out").status, 0);
  EXPECT_EQ(sweep("out", {"--resume"}).status, 0);
}

TEST_F(JournalCli, ResultsWithoutAJournalAreNotWrittenOver) {
  ASSERT_EQ(cli({"run", "--max-minutes", "1", "--no-figures", "--out", dir("out")}).status, 0);
  expect_refused([&] { return sweep("out"); },
                 "--out = " + dir("out") +
                     ": holds results that are not this experiment's (minutes.csv, puck_events.csv, pucks.csv, "
                     "robots.csv, ..., and no journal of it): give another --out, or --force to replace them",
                 "a sweep over a run's files");
  expect_refused([&] { return sweep("out", {"--resume"}); },
                 "--out = " + dir("out") +
                     ": holds results that are not this experiment's (minutes.csv, puck_events.csv, pucks.csv, "
                     "robots.csv, ..., and no journal of it): give another --out, or --force to replace them",
                 "a resumed sweep over a run's files");
  const CliResult forced = sweep("out", {"--force"});
  ASSERT_EQ(forced.status, 0) << forced.err;
  for (const char* gone : {"minutes.csv", "pucks.csv", "run.json", "robots.csv", "trajectory.csv", "puck_events.csv"})
    EXPECT_FALSE(fs::exists(dir("out") + "/" + gone)) << gone;
  EXPECT_TRUE(fs::exists(dir("out") + "/points.csv"));
  // Results beside a journal whose header does not check (an older stigmergy's, version 1): not this
  // experiment's as far as anyone can tell; under --resume the journal's own message.
  fs::create_directories(dir("old"));
  write_file(dir("old") + "/runs.csv", "an older sweep's runs\n");
  write_file(journal_path("old"),
             "{\"stigmergy_sweep_journal\":1,\"experiment\":\"j\",\"fingerprint\":\"0123456789abcdef\",\"points\":2,"
             "\"replicates\":2,\"seed\":4,\"max_minutes\":2}\n");
  expect_refused([&] { return sweep("old"); },
                 "--out = " + dir("old") +
                     ": holds results that are not this experiment's (runs.csv, and a journal whose header cannot be "
                     "read: damaged, or of an older stigmergy): give another --out, or --force to replace them",
                 "results beside an older journal");
  expect_refused([&] { return sweep("old", {"--resume"}); },
                 journal_path("old") +
                     ": line 1 is not a journal line (a journal of an older stigmergy (version 1), whose lines carry "
                     "no checksum; finish it with the stigmergy that began it); delete the file or run without --resume",
                 "resuming an older journal");
}

}  // namespace
}  // namespace stigmergy
