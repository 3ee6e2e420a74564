// The journal of a sweep: one JSON line per finished run, written and fsync'd before the run counts as done,
// after a header line whose fingerprint ties it to the experiment (every point's scenario, the seeds, the
// replicates and the cap). A run killed at any moment leaves at worst a torn last line, which reading
// discards. Every line carries a checksum of its content, and every run is checked against the experiment
// when it is read back (--resume, merge), so that a line changed afterwards never becomes a result.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "stigmergy/scenario.hpp"
#include "stigmergy/world.hpp"

namespace stigmergy {

struct SweepPlan;
struct Shard;

// --- Lines, for any journal of ours (a sweep's; the calibration's reuses them) ---
// A journal line is one JSON object whose last member is "check": FNV-1a 64 of the object as written without
// it, in 16 hex digits. It finds a line changed after it was written (an edit, a bit flipped by a disk), not a
// forger, who could compute any checksum whose algorithm is public; what a line can say is bounded again by
// the plausibility checks below.
std::string checksummed_line(std::string_view json_object);  // "{...}" -> "{...,"check":"..."}" (no newline)
// The object of a checksummed line without its check member, or empty with `why` saying what is wrong.
std::optional<std::string> checked_object(std::string_view line, std::string& why);

// One finished run of a sweep, as the journal keeps it: all that the reports need, and each minute's record.
struct SweepRun {
  int point = 0;
  int replicate = 0;
  std::uint64_t seed = 0;
  std::optional<int> minutes_to_single_cluster;  // empty: censored at the cap
  std::vector<int> clusters;  // at minute 0, 1, 2, ... (one record a minute, SPEC 6)
  std::vector<int> largest;
  Counters counters;
  std::int64_t steps = 0;
  double wall_s = 0.0;  // journalled for timing reports; never written to the result files
  double cpu_s = 0.0;   // thread CPU time of the run, likewise
};

struct JournalHeader {
  std::string experiment;   // its name, for people
  std::string fingerprint;  // 16 hex digits of every point's scenario, the seeds, replicates and cap
  int points = 0;
  int replicates = 0;
  std::uint64_t seed = 0;
  int max_minutes = 0;
  // A shard's journal (sweep --shard K/N): K and N; 0 and 0 for a whole sweep, whose header line then has
  // neither key (as before shards existed, so that older journals still resume).
  int shard = 0;
  int shards = 0;
  // A shard's: how to rebuild the experiment (JSON text, the command line's business), so that `stigmergy
  // merge DIR...` needs nothing but the shards' directories. Not part of the sweep's identity (same_sweep).
  std::string recipe;
};

// The same sweep (or the same shard of it): every field but the recipe.
bool same_sweep(const JournalHeader& a, const JournalHeader& b);

// Each with its checksum and a newline.
std::string journal_header_line(const JournalHeader& header);
std::string journal_run_line(const SweepRun& run);
// The run of one journal line (as journal_run_line writes it, its newline optional), its checksum checked;
// throws std::exception when it is not one. What an MPI rank sends back to rank 0 for its journal.
SweepRun parse_journal_run_line(const std::string& line);

// --- Plausibility, for any run of a scenario ---
// What a run of one scenario can have recorded: what its journalled line is checked against.
struct RunLimits {
  int max_minutes = 0;               // the cap: a censored run recorded minutes 0 to the cap
  int pucks = 0;                     // clusters and the largest cluster lie within 1 and this
  int robots = 0;                    // a robot holds at most one puck (pick-ups - drops lie within 0 and this),
                                     // and picks up, meets a wall or meets another at most once a step
  std::int64_t steps_per_minute = 0;  // steps = (records - 1) x this
};
RunLimits run_limits(const Scenario& s);
// What makes `r` impossible for a run under `limits` ("minutes_to_single_cluster = 5: past the cap of 1
// minute"), or "" when nothing does.
std::string implausible_run(const SweepRun& r, const RunLimits& limits);
// The same results (what the result files are made of; not the timings).
bool same_results(const SweepRun& a, const SweepRun& b);

struct JournalContents {
  std::optional<JournalHeader> header;  // empty: no complete header line (a fresh start)
  std::vector<SweepRun> runs;
  std::vector<int> run_lines;     // each run's line in the file (the header is line 1)
  std::uint64_t valid_bytes = 0;  // up to the end of the last good line; the rest is torn
  bool torn_tail = false;
};

// What the caller's user can do about a damaged journal, for its messages.
inline constexpr const char* kResumeAdvice = "delete the file or run without --resume";
inline constexpr const char* kShardAdvice = "delete it to run the shard again";
inline constexpr const char* kMergeAdvice = "run that shard again into an empty directory";

// The journal's lines, each checked (its checksum, its JSON, its fields); a last line without its newline is
// torn (a kill in its write) and dropped. Throws InputError naming the file and line, then `advice`, when a
// whole line is not a journal line; a journal of version 1, from before checksums, is refused too.
JournalContents read_journal(const std::string& path, const char* advice = kResumeAdvice);
// The same from the file's text (`path` names it in messages).
JournalContents parse_journal(std::string_view text, const std::string& path, const char* advice);

// The header of the journal at `path` when its first line is a whole, checked header; empty otherwise (no
// file, a torn or damaged first line). For telling whose results a directory holds, not for resuming.
std::optional<JournalHeader> read_journal_header(const std::string& path);

// Checks every run of `c` (whose header is the plan's) against the plan and `shard` ({0, 0}: the whole sweep):
// a point and replicate of the design, in the shard, with the plan's seed, plausible for its point's scenario
// (implausible_run), and no run journalled twice with other results; a repeat of the same results is dropped.
// Throws InputError naming the file, the line and what is wrong, then `advice`.
void check_journal_runs(JournalContents& c, const SweepPlan& plan, const Shard& shard, const std::string& path,
                        const char* advice);

// The whole lines of a journal of any kind (a sweep's, a calibration's), in order, each checked (checked_object)
// and given as JSON without its check member to `parse` with its line number (1: the header). A last line
// without its newline is torn (torn_tail; a kill part way through its write) and skipped; a whole line whose
// checksum fails, that is not JSON, or that `parse` refuses by throwing, is damage: an InputError naming the
// file and line, then `advice` (an InputError from `parse` is passed on as it is). A first line without its
// checksum is shown to `hint`, which may say what it is (a journal of an older version, from before
// checksums). Returns the bytes up to the end of the last good line.
using JournalLineParser = std::function<void(int line, const nlohmann::json& object)>;
using UncheckedHeaderHint = std::function<std::string(const nlohmann::json& first_line)>;
std::uint64_t read_journal_lines(const std::string& path, const char* advice, const JournalLineParser& parse,
                                 bool& torn_tail, const UncheckedHeaderHint& hint = {});
// The same from the file's text (`path` names it in messages).
std::uint64_t parse_journal_lines(std::string_view text, const std::string& path, const char* advice,
                                  const JournalLineParser& parse, bool& torn_tail, const UncheckedHeaderHint& hint = {});

// Appends whole lines, each fsync'd before append returns (the newline last, so a torn line has none);
// thread-safe.
class JournalWriter {
 public:
  // Opens `path` (creating it) and cuts it to `keep_bytes`, dropping a torn tail or, with 0, everything.
  JournalWriter(const std::string& path, std::uint64_t keep_bytes);
  ~JournalWriter();
  JournalWriter(const JournalWriter&) = delete;
  JournalWriter& operator=(const JournalWriter&) = delete;
  // Appends one whole line and fsyncs it. A failed write (a full disk) cuts the file back to the end of the
  // last whole line and throws InputError; every later append throws too, so that no line ever follows a torn
  // one.
  void append(const std::string& line);

 private:
  std::string path_;
  int fd_ = -1;
  off_t size_ = 0;        // the end of the last whole line
  std::string broken_;    // why an earlier append failed, or empty
  std::mutex mutex_;
};

// Group commit: workers hand their finished runs' lines to one journal thread, which writes and fsyncs all that
// are waiting at once. A worker never waits for the disk, so an experiment of short runs spends its workers'
// time simulating; a run counts as done (progress, resume) once its line is durable.
class JournalPump {
 public:
  explicit JournalPump(JournalWriter& writer);
  ~JournalPump();
  JournalPump(const JournalPump&) = delete;
  JournalPump& operator=(const JournalPump&) = delete;

  // A line to append, made on the journal thread (not by the worker, which goes on simulating): whatever
  // `make_line` reads must stay unchanged until close().
  void push(std::function<std::string()> make_line);
  // Writes what is left and stops the thread; rethrows the failure of a write, if any.
  void close();
  int durable_lines() const { return durable_.load(); }
  const std::atomic<bool>& failed() const { return failed_; }

 private:
  void pump();

  JournalWriter& writer_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::vector<std::function<std::string()>> pending_;
  bool closing_ = false;
  std::atomic<int> durable_{0};
  std::atomic<bool> failed_{false};
  std::exception_ptr error_;
  std::thread thread_;  // last: it starts once the rest is built
};

}  // namespace stigmergy
