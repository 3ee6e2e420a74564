#include "experiment/sweep_journal.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "stigmergy/error.hpp"
#include "stigmergy/outputs.hpp"

namespace stigmergy {

namespace {

constexpr int kJournalVersion = 1;
constexpr const char* kJournalTag = "stigmergy_sweep_journal";

SweepRun parse_run(const nlohmann::json& j) {
  SweepRun r;
  r.point = j.at("point").get<int>();
  r.replicate = j.at("replicate").get<int>();
  r.seed = j.at("seed").get<std::uint64_t>();
  if (!j.at("minutes_to_single_cluster").is_null()) r.minutes_to_single_cluster = j.at("minutes_to_single_cluster").get<int>();
  r.clusters = j.at("clusters").get<std::vector<int>>();
  r.largest = j.at("largest").get<std::vector<int>>();
  r.counters.pickups = j.at("pickups").get<std::int64_t>();
  r.counters.drops = j.at("drops").get<std::int64_t>();
  r.counters.wall_contacts = j.at("wall_contacts").get<std::int64_t>();
  r.counters.robot_contacts = j.at("robot_contacts").get<std::int64_t>();
  r.steps = j.at("steps").get<std::int64_t>();
  r.wall_s = j.at("wall_s").get<double>();
  r.cpu_s = j.value("cpu_s", 0.0);
  if (r.clusters.empty() || r.clusters.size() != r.largest.size())
    throw std::runtime_error("the per-minute records are empty or of unequal length");
  return r;
}

JournalHeader parse_header(const nlohmann::json& j) {
  if (j.contains("stigmergy_reproduce_journal"))
    throw std::runtime_error("a journal of an older stigmergy, before the sweep engine");
  if (j.at(kJournalTag).get<int>() != kJournalVersion) throw std::runtime_error("another journal version");
  JournalHeader h;
  h.experiment = j.at("experiment").get<std::string>();
  h.fingerprint = j.at("fingerprint").get<std::string>();
  h.points = j.at("points").get<int>();
  h.replicates = j.at("replicates").get<int>();
  h.seed = j.at("seed").get<std::uint64_t>();
  h.max_minutes = j.at("max_minutes").get<int>();
  if (j.contains("shard")) {
    h.shard = j.at("shard").get<int>();
    h.shards = j.at("shards").get<int>();
    if (h.shards < 1 || h.shard < 1 || h.shard > h.shards) throw std::runtime_error("a shard K/N with K outside [1, N]");
    if (j.contains("recipe")) h.recipe = j.at("recipe").dump();
  }
  return h;
}

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw InputError(Problem{path, "", "", what});
}

}  // namespace

std::string journal_header_line(const JournalHeader& h) {
  nlohmann::ordered_json j = {{kJournalTag, kJournalVersion}, {"experiment", h.experiment},
                              {"fingerprint", h.fingerprint}, {"points", h.points},
                              {"replicates", h.replicates},   {"seed", h.seed},
                              {"max_minutes", h.max_minutes}};
  if (h.shards > 0) {
    j["shard"] = h.shard;
    j["shards"] = h.shards;
    if (!h.recipe.empty()) j["recipe"] = nlohmann::ordered_json::parse(h.recipe);
  }
  return j.dump() + "\n";
}

bool same_sweep(const JournalHeader& a, const JournalHeader& b) {
  return a.experiment == b.experiment && a.fingerprint == b.fingerprint && a.points == b.points &&
         a.replicates == b.replicates && a.seed == b.seed && a.max_minutes == b.max_minutes && a.shard == b.shard &&
         a.shards == b.shards;
}

std::string journal_run_line(const SweepRun& r) {
  nlohmann::ordered_json j;
  j["point"] = r.point;
  j["replicate"] = r.replicate;
  j["seed"] = r.seed;
  j["minutes_to_single_cluster"] =
      r.minutes_to_single_cluster ? nlohmann::ordered_json(*r.minutes_to_single_cluster) : nullptr;
  j["pickups"] = r.counters.pickups;
  j["drops"] = r.counters.drops;
  j["wall_contacts"] = r.counters.wall_contacts;
  j["robot_contacts"] = r.counters.robot_contacts;
  j["steps"] = r.steps;
  j["wall_s"] = r.wall_s;
  j["cpu_s"] = r.cpu_s;
  j["clusters"] = r.clusters;
  j["largest"] = r.largest;
  return j.dump() + "\n";
}

SweepRun parse_journal_run_line(const std::string& line) { return parse_run(nlohmann::json::parse(line)); }

std::uint64_t read_journal_lines(const std::string& path, const std::function<void(int, const nlohmann::json&)>& parse,
                                 bool& torn_tail) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    fail(path, "is not a regular file; delete it or run without --resume");
  std::ifstream f(path, std::ios::binary);
  if (!f) fail(path, "cannot be read");
  std::ostringstream buffer;
  buffer << f.rdbuf();
  const std::string text = buffer.str();

  std::uint64_t valid_bytes = 0;
  torn_tail = false;
  std::size_t start = 0;
  for (int line = 1; start < text.size(); ++line) {
    const std::size_t end = text.find('\n', start);
    const bool complete = end != std::string::npos;
    const std::string_view body(text.data() + start, (complete ? end : text.size()) - start);
    try {
      if (!complete) throw std::runtime_error("no end of line");
      parse(line, nlohmann::json::parse(body));
      valid_bytes = end + 1;
    } catch (const InputError&) {
      throw;
    } catch (const std::exception& e) {
      // The last line may be torn by a kill in the middle of its write (a line and its newline go in one
      // write, so a torn one has no newline): it was never counted as done. A whole line that does not parse
      // is damage, not a kill.
      if (!complete) {
        torn_tail = true;
        break;
      }
      fail(path, fmt::format("line {} is not a journal line ({}); delete the file or run without --resume", line,
                             e.what()));
    }
    start = end + 1;
  }
  return valid_bytes;
}

JournalContents read_journal(const std::string& path) {
  JournalContents c;
  c.valid_bytes = read_journal_lines(
      path,
      [&](int line, const nlohmann::json& j) {
        if (line == 1)
          c.header = parse_header(j);
        else
          c.runs.push_back(parse_run(j));
      },
      c.torn_tail);
  if (!c.header) c.runs.clear();
  return c;
}

JournalWriter::JournalWriter(const std::string& path, std::uint64_t keep_bytes) : path_(path) {
  // No symlink followed, and no FIFO or device written to (which could hang or truncate something else).
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK, 0644);
  if (fd_ < 0) fail(path, fmt::format("cannot be opened for writing: {}", std::strerror(errno)));
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd_);
    fail(path, "is not a regular file; delete it or choose another --out");
  }
  size_ = static_cast<off_t>(keep_bytes);
  if (::ftruncate(fd_, size_) != 0 || ::lseek(fd_, size_, SEEK_SET) < 0) {
    const int e = errno;
    ::close(fd_);
    fail(path, fmt::format("cannot be truncated: {}", std::strerror(e)));
  }
}

JournalWriter::~JournalWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void JournalWriter::append(const std::string& line) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (!broken_.empty()) fail(path_, broken_);
  // Durable before the run counts as done: a power cut then loses at most the line being written.
  const int error = write_durably(fd_, line);
  if (error != 0) {
    // Cut the torn line off, so that the journal stays whole lines for --resume. Should even that fail, the
    // torn line stays last (resume discards it), since nothing is appended after it.
    broken_ = fmt::format("write failed: {}; the runs journalled before are kept for --resume", std::strerror(error));
    if (::ftruncate(fd_, size_) == 0) ::lseek(fd_, size_, SEEK_SET);
    fail(path_, broken_);
  }
  size_ += static_cast<off_t>(line.size());
}

JournalPump::JournalPump(JournalWriter& writer) : writer_(writer), thread_([this] { pump(); }) {}

JournalPump::~JournalPump() {
  try {
    close();
  } catch (...) {
  }
}

void JournalPump::push(std::function<std::string()> make_line) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    pending_.push_back(std::move(make_line));
  }
  wake_.notify_one();
}

void JournalPump::close() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  wake_.notify_one();
  if (thread_.joinable()) thread_.join();
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

void JournalPump::pump() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return closing_ || !pending_.empty(); });
    if (pending_.empty() && closing_) return;
    const std::vector<std::function<std::string()>> lines = std::exchange(pending_, {});
    lock.unlock();
    if (!failed_.load()) {
      try {
        std::string text;
        for (const auto& make_line : lines) text += make_line();
        writer_.append(text);  // one write and one fsync for every line waiting
        durable_.fetch_add(static_cast<int>(lines.size()));
      } catch (...) {
        error_ = std::current_exception();
        failed_.store(true);  // stops the workers; nothing follows a failed append (JournalWriter)
      }
    }
    lock.lock();
  }
}

}  // namespace stigmergy
