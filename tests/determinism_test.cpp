// Determinism through the real binary: the same command gives the same bytes, a seeded run matches a pinned
// hash, and a golden per-minute curve (STYLE habit 11; Box2D's test_determinism.c pins a hash the same way).
#include <algorithm>
#include <cstdint>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "cli.hpp"
#include "stigmergy/controller.hpp"
#include "stigmergy/experiment.hpp"
#include "stigmergy/outputs.hpp"

namespace stigmergy {
namespace {

// ---- Pinned values ------------------------------------------------------------------------------------
// They change whenever the physics, a sensor or the random walk changes on purpose; a failing test prints
// the new values. To re-pin by hand, from the repository root after a build:
//   build/stigmergy run --controller random --seed 7 --max-minutes 20 --out /tmp/pin7
//   cat /tmp/pin7/minutes.csv /tmp/pin7/pucks.csv | python3 -c "import sys, functools as f; print(hex(
//     f.reduce(lambda h, b: ((h ^ b) * 0x100000001b3) % 2**64, sys.stdin.buffer.read(), 0xcbf29ce484222325)))"
//   build/stigmergy run --controller random --seed 1 --max-minutes 15 --out /tmp/pin1 && cat /tmp/pin1/minutes.csv
// and paste the hash into kPinnedHash and the curve into kGoldenMinutes. The same with
// `--scenario data/scenarios/paper-v1.toml` gives the paper-v1 pins, which never change: that file keeps the
// model of issues 1-21 bit for bit (docs/model.md, "The capture model").

// FNV-1a 64 of minutes.csv followed by pucks.csv of `run --controller random --seed 7 --max-minutes 20`.
constexpr std::uint64_t kPinnedHash = 0xef635708654d7df6ULL;
// The same run under data/scenarios/paper-v1.toml (the pin of issues 1-21).
constexpr std::uint64_t kPinnedHashV1 = 0x6ad4e4a8c812b925ULL;

// minutes.csv of `run --controller random --seed 1 --max-minutes 15`.
constexpr const char* kGoldenMinutes =
    "minute,clusters,largest_cluster\n"
    "0,49,1\n"
    "1,39,3\n"
    "2,30,4\n"
    "3,29,4\n"
    "4,22,4\n"
    "5,23,4\n"
    "6,21,5\n"
    "7,21,4\n"
    "8,18,5\n"
    "9,17,8\n"
    "10,17,6\n"
    "11,14,7\n"
    "12,14,7\n"
    "13,13,7\n"
    "14,14,7\n"
    "15,10,7\n";
// The same run under data/scenarios/paper-v1.toml.
constexpr const char* kGoldenMinutesV1 =
    "minute,clusters,largest_cluster\n"
    "0,49,1\n"
    "1,41,2\n"
    "2,35,4\n"
    "3,28,6\n"
    "4,23,6\n"
    "5,23,6\n"
    "6,17,8\n"
    "7,17,8\n"
    "8,15,10\n"
    "9,15,8\n"
    "10,15,9\n"
    "11,15,9\n"
    "12,15,9\n"
    "13,14,10\n"
    "14,16,10\n"
    "15,15,9\n";

const std::string kPaperV1 = std::string(STIGMERGY_DATA_DIR) + "/scenarios/paper-v1.toml";
// --------------------------------------------------------------------------------------------------------

// FNV-1a, 64 bits (Fowler, Noll, Vo): tiny, byte-order free and easy to recompute anywhere.
std::uint64_t fnv1a64(const std::string& bytes, std::uint64_t h = 0xcbf29ce484222325ULL) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

using testing::CliTest;
using testing::read_file;
using testing::run_cli;

class Determinism : public CliTest {
 protected:
  // Runs `stigmergy run --check-invariants` with `args` into scratch/<name>, expecting success: the pinned
  // runs are checked after every step in every build type.
  std::filesystem::path run_into(const std::string& name, std::vector<std::string> args) {
    const std::filesystem::path dir = scratch_ / name;
    args.insert(args.begin(), {"run", "--check-invariants"});
    args.push_back("--out");
    args.push_back(dir.string());
    const testing::CliResult r = run_cli(args, scratch_);
    EXPECT_EQ(r.status, 0) << r.err;
    return dir;
  }
};

TEST(Fnv1a, KnownVectors) {
  // The published test vectors of FNV-1a 64: "" is the offset basis, "a" is 0xaf63dc4c8601ec8c.
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ULL);
}

TEST_F(Determinism, SameCommandTwiceGivesIdenticalFiles) {
  for (const std::string& controller : controller_names()) {
    SCOPED_TRACE("controller " + controller);
    const std::vector<std::string> args{"--controller", controller, "--seed", "5", "--max-minutes", "30"};
    const auto a = run_into(controller + "-a", args), b = run_into(controller + "-b", args);
    for (const char* file : {"minutes.csv", "pucks.csv", "run.json"}) {
      const std::string fa = read_file(a / file), fb = read_file(b / file);
      EXPECT_FALSE(fa.empty()) << file;
      EXPECT_TRUE(fa == fb) << file << " differs between two identical runs";
    }
    // Minutes 0..30 (fewer only if one cluster came first): at least two records of 49 pucks each.
    const std::string pucks = read_file(a / "pucks.csv");
    EXPECT_GT(std::count(pucks.begin(), pucks.end(), '\n'), 2 * 49);
  }
}

TEST_F(Determinism, BinaryAgreesWithTheLibrary) {
  // The command line adds nothing of its own to the run: the library's record gives the same minutes.csv.
  const auto dir = run_into("lib", {"--controller", "random", "--seed", "11", "--max-minutes", "10"});
  Scenario s = paper_scenario();
  s.seed = 11;
  s.measure.max_minutes = 10;
  EXPECT_EQ(read_file(dir / "minutes.csv"), minutes_csv(run_experiment(s).minutes));
}

TEST_F(Determinism, SeededRunMatchesThePinnedHash) {
  const auto dir = run_into("pin7", {"--controller", "random", "--seed", "7", "--max-minutes", "20"});
  const std::uint64_t h = fnv1a64(read_file(dir / "pucks.csv"), fnv1a64(read_file(dir / "minutes.csv")));
  EXPECT_EQ(h, kPinnedHash) << fmt::format("new hash: 0x{:016x} (re-pin only if the change is meant)", h);
}

TEST_F(Determinism, PaperV1KeepsItsPinnedHash) {
  const auto dir = run_into("pin7v1", {"--scenario", kPaperV1, "--controller", "random", "--seed", "7", "--max-minutes", "20"});
  const std::uint64_t h = fnv1a64(read_file(dir / "pucks.csv"), fnv1a64(read_file(dir / "minutes.csv")));
  EXPECT_EQ(h, kPinnedHashV1) << fmt::format("paper-v1 must never change; new hash: 0x{:016x}", h);
}

TEST_F(Determinism, GoldenPerMinuteCurve) {
  const auto dir = run_into("pin1", {"--controller", "random", "--seed", "1", "--max-minutes", "15"});
  const std::string minutes = read_file(dir / "minutes.csv");
  EXPECT_EQ(minutes, kGoldenMinutes) << "new curve (re-pin only if the change is meant):\n" << minutes;
}

TEST_F(Determinism, PaperV1KeepsItsGoldenPerMinuteCurve) {
  const auto dir = run_into("pin1v1", {"--scenario", kPaperV1, "--controller", "random", "--seed", "1", "--max-minutes", "15"});
  const std::string minutes = read_file(dir / "minutes.csv");
  EXPECT_EQ(minutes, kGoldenMinutesV1) << "paper-v1 must never change; new curve:\n" << minutes;
}

TEST_F(Determinism, AnotherSeedGivesAnotherRun) {
  // Guards the pinned tests against a seed that is silently ignored.
  const auto a = run_into("s7", {"--controller", "random", "--seed", "7", "--max-minutes", "5"});
  const auto b = run_into("s8", {"--controller", "random", "--seed", "8", "--max-minutes", "5"});
  EXPECT_NE(read_file(a / "pucks.csv"), read_file(b / "pucks.csv"));
}

}  // namespace
}  // namespace stigmergy
