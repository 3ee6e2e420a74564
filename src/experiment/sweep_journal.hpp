// The journal of a sweep: one JSON line per finished run, written and fsync'd before the run counts as done,
// after a header line whose fingerprint ties it to the experiment (every point's scenario, the seeds, the
// replicates and the cap). A run killed at any moment leaves at worst a torn last line, which reading
// discards.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "stigmergy/world.hpp"

namespace stigmergy {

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

std::string journal_header_line(const JournalHeader& header);
std::string journal_run_line(const SweepRun& run);
// The run of one journal line (as journal_run_line writes it, its newline optional); throws std::exception
// when it is not one. What an MPI rank sends back to rank 0 for its journal.
SweepRun parse_journal_run_line(const std::string& line);

struct JournalContents {
  std::optional<JournalHeader> header;  // empty: no complete header line (a fresh start)
  std::vector<SweepRun> runs;
  std::uint64_t valid_bytes = 0;  // up to the end of the last good line; the rest is torn
  bool torn_tail = false;
};

// Throws InputError naming the file and line when a line other than the last is not a journal line.
JournalContents read_journal(const std::string& path);

// The whole lines of a journal file, in order, each as JSON to `parse` with its line number (1: the header): a
// journal of any kind (a sweep's, a calibration's). A last line without its newline is torn (torn_tail; a kill
// part way through its write) and skipped; a whole line that is not JSON, or that `parse` refuses by throwing,
// is damage: an InputError naming the file and line (an InputError from `parse` is passed on as it is). Returns
// the bytes up to the end of the last good line.
std::uint64_t read_journal_lines(const std::string& path, const std::function<void(int, const nlohmann::json&)>& parse,
                                 bool& torn_tail);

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
