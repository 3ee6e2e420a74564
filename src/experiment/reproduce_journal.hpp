// The journal of a reproduce sweep: one JSON line per finished run, written and fsync'd before the run counts
// as done, after a header line whose fingerprint ties it to the scenario, runs, seed and cap. A run killed at
// any moment leaves at worst a torn last line, which reading discards.
#pragma once

#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "experiment/reproduce_report.hpp"

namespace stigmergy {

struct JournalHeader {
  std::string fingerprint;  // 16 hex digits
  int runs = 0;
  std::uint64_t seed = 0;
  int max_minutes = 0;
  bool operator==(const JournalHeader&) const = default;
};

JournalHeader journal_header_for(const Scenario& base, int runs);

std::string journal_header_line(const JournalHeader& header);
std::string journal_run_line(const ReproduceRun& run);

struct JournalContents {
  std::optional<JournalHeader> header;  // empty: no complete header line (a fresh start)
  std::vector<ReproduceRun> runs;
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
