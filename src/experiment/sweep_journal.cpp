#include "experiment/sweep_journal.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>
#include <type_traits>
#include <vector>
#include <utility>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "report/reproduce_report.hpp"
#include "experiment/sweep_plan.hpp"
#include "io/json_whole.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/outputs.hpp"

namespace stigmergy {

namespace {

// Version 2: every line carries its checksum (version 1's did not, and is refused: see read_journal).
constexpr int kJournalVersion = 2;
constexpr const char* kJournalTag = "stigmergy_sweep_journal";
constexpr std::string_view kCheckKey = "\"check\":\"";
constexpr std::size_t kCheckDigits = 16;

std::string checksum_of(std::string_view object) { return fmt::format("{:016x}", fnv1a(object)); }

// A member as the journal's writer wrote it: present and of its type (nlohmann's own message otherwise).
template <typename T>
T field(const nlohmann::json& j, const char* key) {
  const nlohmann::json& v = j.at(key);
  if constexpr (std::is_integral_v<T>) {
    return json_whole<T>(v, key);
  } else if constexpr (std::is_same_v<T, std::vector<int>>) {
    return json_wholes<int>(v, key);
  } else {
    return v.get<T>();
  }
}

SweepRun parse_run(const nlohmann::json& j) {
  if (!j.is_object()) throw std::runtime_error("not a JSON object");
  SweepRun r;
  r.point = field<int>(j, "point");
  r.replicate = field<int>(j, "replicate");
  r.seed = field<std::uint64_t>(j, "seed");
  if (!j.at("minutes_to_single_cluster").is_null()) r.minutes_to_single_cluster = field<int>(j, "minutes_to_single_cluster");
  r.clusters = field<std::vector<int>>(j, "clusters");
  r.largest = field<std::vector<int>>(j, "largest");
  r.counters.pickups = field<std::int64_t>(j, "pickups");
  r.counters.drops = field<std::int64_t>(j, "drops");
  r.counters.wall_contacts = field<std::int64_t>(j, "wall_contacts");
  r.counters.robot_contacts = field<std::int64_t>(j, "robot_contacts");
  r.steps = field<std::int64_t>(j, "steps");
  r.wall_s = field<double>(j, "wall_s");
  r.cpu_s = j.value("cpu_s", 0.0);
  if (r.clusters.empty() || r.clusters.size() != r.largest.size())
    throw std::runtime_error("the per-minute records are empty or of unequal length");
  return r;
}

JournalHeader parse_header(const nlohmann::json& j) {
  if (!j.is_object()) throw std::runtime_error("not a JSON object");
  if (j.contains("stigmergy_reproduce_journal"))
    throw std::runtime_error("a journal of an older stigmergy, before the sweep engine");
  const int version = field<int>(j, kJournalTag);
  if (version == 1)
    throw std::runtime_error("a journal of an older stigmergy (version 1), whose lines carry no checksum; finish it "
                             "with the stigmergy that began it");
  if (version != kJournalVersion) throw std::runtime_error("another journal version");
  JournalHeader h;
  h.experiment = field<std::string>(j, "experiment");
  h.fingerprint = field<std::string>(j, "fingerprint");
  h.points = field<int>(j, "points");
  h.replicates = field<int>(j, "replicates");
  h.seed = field<std::uint64_t>(j, "seed");
  h.max_minutes = field<int>(j, "max_minutes");
  if (j.contains("shard")) {
    h.shard = field<int>(j, "shard");
    h.shards = field<int>(j, "shards");
    if (h.shards < 1 || h.shard < 1 || h.shard > h.shards) throw std::runtime_error("a shard K/N with K outside [1, N]");
    if (j.contains("recipe")) h.recipe = j.at("recipe").dump();
  }
  return h;
}

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw InputError(Problem{path, "", "", what});
}

// A first line that its checksum refused, as JSON: an unchecked version-1 header says what it is.
std::string header_version_hint(const nlohmann::json& j) {
  try {
    if (j.is_object() && (j.contains("stigmergy_reproduce_journal") || j.contains(kJournalTag))) (void)parse_header(j);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

// The text of the journal file at `path`.
std::string journal_text(const std::string& path, const char* advice) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) fail(path, fmt::format("is not a regular file; {}", advice));
  std::ifstream f(path, std::ios::binary);
  if (!f) fail(path, "cannot be read");
  std::ostringstream buffer;
  buffer << f.rdbuf();
  return buffer.str();
}

std::string plural(std::int64_t n, const char* one, const char* many) {
  return fmt::format("{} {}", n, n == 1 ? one : many);
}

}  // namespace

std::string checksummed_line(std::string_view object) {
  // The object's closing brace is replaced by the check member and the brace: {"a":1} -> {"a":1,"check":"..."}.
  const std::string sum = checksum_of(object);
  std::string line(object.substr(0, object.size() - 1));
  if (object.size() > 2) line += ',';
  line += kCheckKey;
  line += sum;
  line += "\"}";
  return line;
}

std::optional<std::string> checked_object(std::string_view line, std::string& why) {
  const std::size_t tail = kCheckKey.size() + kCheckDigits + 2;  // "check":"<digits>"}
  if (line.size() < tail + 1 || line.substr(line.size() - 2) != "\"}" ||
      line.substr(line.size() - tail, kCheckKey.size()) != kCheckKey) {
    why = "it has no checksum (\"check\" last)";
    return std::nullopt;
  }
  const std::string_view digits = line.substr(line.size() - kCheckDigits - 2, kCheckDigits);
  const std::size_t before = line.size() - tail;  // just after the separator, or the opening brace
  std::string object;
  if (before == 1 && line[0] == '{') {
    object = "{}";
  } else if (before >= 2 && line[before - 1] == ',') {
    object = std::string(line.substr(0, before - 1)) + "}";
  } else {
    why = "it has no checksum (\"check\" last)";
    return std::nullopt;
  }
  if (checksum_of(object) != digits) {
    why = fmt::format("its checksum {} is not that of its content ({}): the line was changed after it was written",
                      digits, checksum_of(object));
    return std::nullopt;
  }
  return object;
}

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
  return checksummed_line(j.dump()) + "\n";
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
  return checksummed_line(j.dump()) + "\n";
}

SweepRun parse_journal_run_line(const std::string& line) {
  std::string_view body(line);
  if (!body.empty() && body.back() == '\n') body.remove_suffix(1);
  std::string why;
  const std::optional<std::string> object = checked_object(body, why);
  if (!object) throw std::runtime_error(why);
  return parse_run(nlohmann::json::parse(*object));
}

RunLimits run_limits(const Scenario& s) {
  RunLimits l;
  l.max_minutes = s.measure.max_minutes;
  l.pucks = s.pucks.count;
  l.robots = s.robots.count;
  l.steps_per_minute = steps_in(s.measure.record_period_s, s.motion.dt_s);
  return l;
}

std::string implausible_run(const SweepRun& r, const RunLimits& l) {
  // run_world's loop: a record at every minute from 0, stopping at the first one with a single cluster of all
  // the pucks (minutes_to_single_cluster) or at the cap (censored).
  const auto records = static_cast<std::int64_t>(r.clusters.size());
  if (r.clusters.empty() || r.largest.size() != r.clusters.size())
    return "the per-minute records are empty or of unequal length";
  if (records - 1 > l.max_minutes)
    return fmt::format("records to minute {}: past the cap of {}", records - 1, plural(l.max_minutes, "minute", "minutes"));
  for (std::size_t k = 0; k < r.clusters.size(); ++k) {
    const int c = r.clusters[k], big = r.largest[k];
    if (c < 1 || c > l.pucks)
      return fmt::format("clusters = {} at minute {}: outside [1, {}] (the pucks)", c, k, l.pucks);
    if (big < 1 || big > l.pucks || c - 1 + big > l.pucks)
      return fmt::format("largest cluster = {} with {} clusters at minute {}: more pucks than the {}", big, c, k,
                         l.pucks);
    if (c == 1 && big == l.pucks && k + 1 < r.clusters.size())
      return fmt::format("one cluster of every puck at minute {}, but the run went on to minute {}", k,
                         r.clusters.size() - 1);
  }
  const bool single = r.clusters.back() == 1 && r.largest.back() == l.pucks;
  if (r.minutes_to_single_cluster) {
    const int m = *r.minutes_to_single_cluster;
    if (m < 0 || m > l.max_minutes)
      return fmt::format("minutes_to_single_cluster = {}: outside [0, {}] (the cap)", m, l.max_minutes);
    if (m != records - 1 || !single)
      return fmt::format("minutes_to_single_cluster = {}, but the records end at minute {} with {}", m, records - 1,
                         plural(r.clusters.back(), "cluster", "clusters"));
  } else if (single || records - 1 != l.max_minutes) {
    return fmt::format("minutes_to_single_cluster = null (censored at the cap of {}), but the records end at "
                       "minute {} with {}",
                       l.max_minutes, records - 1, plural(r.clusters.back(), "cluster", "clusters"));
  }
  const Counters& n = r.counters;
  for (const auto& [name, value] : {std::pair<const char*, std::int64_t>{"pickups", n.pickups}, {"drops", n.drops},
                                    {"wall_contacts", n.wall_contacts}, {"robot_contacts", n.robot_contacts}})
    if (value < 0) return fmt::format("{} = {}: negative", name, value);
  if (n.drops > n.pickups || n.pickups - n.drops > std::min(l.robots, l.pucks))
    return fmt::format("pickups = {}, drops = {}: a robot holds at most one puck ({})", n.pickups, n.drops,
                       plural(l.robots, "robot", "robots"));
  if (r.steps != (records - 1) * l.steps_per_minute)
    return fmt::format("steps = {}: {} recorded make {}", r.steps, plural(records - 1, "minute", "minutes"),
                       (records - 1) * l.steps_per_minute);
  // Each step a robot picks up or drops at most one puck and meets a wall at most once, a pair of robots
  // touches at most once (operate_grippers, the contacts stage).
  const std::int64_t robots = l.robots, pairs = robots * (robots - 1) / 2;
  for (const auto& [name, value, per_step, each, them] :
       {std::tuple<const char*, std::int64_t, std::int64_t, const char*, std::string>{
            "pickups", n.pickups, robots, "robot", plural(robots, "robot", "robots")},
        {"wall_contacts", n.wall_contacts, robots, "robot", plural(robots, "robot", "robots")},
        {"robot_contacts", n.robot_contacts, pairs, "pair of robots", plural(pairs, "pair", "pairs")}})
    if (value > r.steps * per_step)
      return fmt::format("{} = {}: past one a step for each {} ({} x {})", name, value, each,
                         plural(r.steps, "step", "steps"), them);
  if (!std::isfinite(r.wall_s) || r.wall_s < 0 || !std::isfinite(r.cpu_s) || r.cpu_s < 0)
    return fmt::format("wall_s = {}, cpu_s = {}: not times", r.wall_s, r.cpu_s);
  return "";
}

bool same_results(const SweepRun& a, const SweepRun& b) {
  return a.point == b.point && a.replicate == b.replicate && a.seed == b.seed &&
         a.minutes_to_single_cluster == b.minutes_to_single_cluster && a.clusters == b.clusters &&
         a.largest == b.largest && a.counters.pickups == b.counters.pickups && a.counters.drops == b.counters.drops &&
         a.counters.wall_contacts == b.counters.wall_contacts &&
         a.counters.robot_contacts == b.counters.robot_contacts && a.steps == b.steps;
}

std::uint64_t parse_journal_lines(std::string_view text, const std::string& path, const char* advice,
                                  const JournalLineParser& parse, bool& torn_tail, const UncheckedHeaderHint& hint) {
  std::uint64_t valid_bytes = 0;
  torn_tail = false;
  std::size_t start = 0;
  for (int line = 1; start < text.size(); ++line) {
    const std::size_t end = text.find('\n', start);
    // The last line may be torn by a kill in the middle of its write (a line and its newline go in one write,
    // so a torn one has no newline): it was never counted as done. A whole line that does not check or parse
    // is damage, not a kill.
    if (end == std::string_view::npos) {
      torn_tail = true;
      break;
    }
    const std::string_view body = text.substr(start, end - start);
    std::string why;
    const std::optional<std::string> object = checked_object(body, why);
    if (!object) {
      std::string said;
      if (line == 1 && hint) {
        try {
          said = hint(nlohmann::json::parse(body));
        } catch (const std::exception& e) {  // not JSON either
          said = e.what();
        }
      }
      if (!said.empty()) fail(path, fmt::format("line 1 is not a journal line ({}); {}", said, advice));
      fail(path, fmt::format("line {} is damaged: {}; {}", line, why, advice));
    }
    try {
      parse(line, nlohmann::json::parse(*object));
      valid_bytes = end + 1;
    } catch (const InputError&) {
      throw;
    } catch (const std::exception& e) {
      fail(path, fmt::format("line {} is not a journal line ({}); {}", line, e.what(), advice));
    }
    start = end + 1;
  }
  return valid_bytes;
}

std::uint64_t read_journal_lines(const std::string& path, const char* advice, const JournalLineParser& parse,
                                 bool& torn_tail, const UncheckedHeaderHint& hint) {
  return parse_journal_lines(journal_text(path, advice), path, advice, parse, torn_tail, hint);
}

JournalContents parse_journal(std::string_view text, const std::string& path, const char* advice) {
  JournalContents c;
  c.valid_bytes = parse_journal_lines(
      text, path, advice,
      [&](int line, const nlohmann::json& j) {
        if (line == 1) {
          c.header = parse_header(j);
        } else {
          c.runs.push_back(parse_run(j));
          c.run_lines.push_back(line);
        }
      },
      c.torn_tail, header_version_hint);
  if (!c.header) {
    c.runs.clear();
    c.run_lines.clear();
  }
  return c;
}

JournalContents read_journal(const std::string& path, const char* advice) {
  return parse_journal(journal_text(path, advice), path, advice);
}

std::optional<JournalHeader> read_journal_header(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::string first;
  if (!f || !std::getline(f, first) || f.eof()) return std::nullopt;  // eof: no newline, a torn line
  std::string why;
  const std::optional<std::string> object = checked_object(first, why);
  if (!object) return std::nullopt;
  try {
    return parse_header(nlohmann::json::parse(*object));
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

void check_journal_runs(JournalContents& c, const SweepPlan& plan, const Shard& shard, const std::string& path,
                        const char* advice) {
  std::vector<RunLimits> limits;
  for (const Scenario& s : plan.scenarios) limits.push_back(run_limits(s));
  // Where each run was first journalled: [point][replicate], 0 for not yet.
  std::vector<std::vector<int>> seen(plan.points, std::vector<int>(plan.replicates, 0));
  std::vector<SweepRun> kept;
  std::vector<int> kept_lines;
  for (std::size_t i = 0; i < c.runs.size(); ++i) {
    SweepRun& r = c.runs[i];
    const int line = c.run_lines[i];
    auto damaged = [&](const std::string& what) {
      fail(path, fmt::format("line {} is not a run of this sweep (point {}, replicate {}: {}); {}", line, r.point,
                             r.replicate, what, advice));
    };
    if (r.point < 0 || r.point >= plan.points) damaged(fmt::format("the design has points 0 to {}", plan.points - 1));
    if (r.replicate < 0 || r.replicate >= plan.replicates)
      damaged(fmt::format("the design has replicates 0 to {}", plan.replicates - 1));
    if (r.seed != plan.seeds[r.point][r.replicate])
      damaged(fmt::format("seed {}, where the plan has {}", r.seed, plan.seeds[r.point][r.replicate]));
    if (!in_shard(plan, shard, r.point, r.replicate)) damaged(fmt::format("not a run of shard {}", to_string(shard)));
    if (const std::string why = implausible_run(r, limits[r.point]); !why.empty()) damaged(why);
    int& first = seen[r.point][r.replicate];
    if (first > 0) {
      const auto at = std::find(kept_lines.begin(), kept_lines.end(), first) - kept_lines.begin();
      if (!same_results(kept[at], r))
        damaged(fmt::format("journalled on line {} with other results", first));
      continue;  // the same run twice: once is enough
    }
    first = line;
    kept.push_back(std::move(r));
    kept_lines.push_back(line);
  }
  c.runs = std::move(kept);
  c.run_lines = std::move(kept_lines);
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
