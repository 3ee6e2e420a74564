// The journal of a sweep: one JSON line per finished run, written and fsync'd before the run counts as done,
// after a header line whose fingerprint ties it to the experiment (every point's scenario, the seeds, the
// replicates and the cap). A run killed at any moment leaves at worst a torn last line, which reading
// discards.
#pragma once

#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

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

}  // namespace stigmergy
