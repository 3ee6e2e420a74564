// The sweep engine: the design and every point's scenario and seeds, the journal (resumed on --resume), the
// runs still to do on a runner, and the result files once every run is done, staged and moved into place
// together.
#include "stigmergy/sweep.hpp"

#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>
#include <filesystem>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "experiment/sweep_journal.hpp"
#include "experiment/sweep_report.hpp"
#include "experiment/sweep_runner.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/outputs.hpp"
#include "stigmergy/staged_output.hpp"

namespace stigmergy {

namespace {

constexpr int kMaxJobs = 1024;

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

void check_options(const SweepOptions& o) {
  std::vector<Problem> problems;
  if (o.jobs < 1 || o.jobs > kMaxJobs)
    problems.push_back({"--jobs", "", fmt::format("{}", o.jobs), fmt::format("must be in [1, {}]", kMaxJobs)});
  if (o.out_dir.empty()) problems.push_back({"--out", "", "\"\"", "must name a directory"});
  if (!problems.empty()) throw InputError(problems);
}

// Every point's effective scenario, validated: a combination of values that no single factor's check could
// refuse (robots that cannot fit a smaller arena, say) names the point.
std::vector<Scenario> point_scenarios(const Experiment& e, const Design& d) {
  std::vector<Scenario> out;
  out.reserve(d.points.size());
  for (const DesignPoint& p : d.points) {
    try {
      out.push_back(point_scenario(e, p));
    } catch (const InputError& error) {
      std::vector<Problem> named = error.problems();
      std::vector<std::string> values;
      for (std::size_t k = 0; k < p.values.size(); ++k)
        values.push_back(fmt::format("{} = {}", e.factors[k].key, to_string(p.values[k])));
      for (Problem& problem : named)
        problem.allowed += fmt::format(" (design point {}: {})", p.index, fmt::join(values, ", "));
      throw InputError(named);
    }
  }
  return out;
}

// What ties a journal to its experiment: every point's values and scenario (without file names, so that the
// same files by another path still match), the seed rule and base seed, the replicates and the cap.
std::string fingerprint(const Experiment& e, const Design& d, const std::vector<Scenario>& scenarios) {
  nlohmann::ordered_json j;
  j["seed_rule"] = e.seed_rule == SeedRule::kCommon ? "common" : "reproduce";
  j["seed"] = e.scenario.seed;
  j["replicates"] = e.replicates;
  j["max_minutes"] = e.scenario.measure.max_minutes;
  auto& points = j["points"] = nlohmann::ordered_json::array();
  for (const DesignPoint& p : d.points) {
    nlohmann::ordered_json point;
    for (std::size_t k = 0; k < p.values.size(); ++k) point["values"][e.factors[k].key] = to_string(p.values[k]);
    Scenario s = scenarios[p.index];
    nlohmann::ordered_json sj = to_json(s);
    sj.erase("source");
    sj.erase("name");
    sj["network"] = to_json(s.network);  // whatever the controller, so that a network factor always counts
    sj["network"].erase("source");
    point["scenario"] = std::move(sj);
    points.push_back(std::move(point));
  }
  return fmt::format("{:016x}", fnv1a(j.dump()));
}

// Group commit: workers hand their finished runs' lines to one journal thread, which writes and fsyncs all
// that are waiting at once. A worker never waits for the disk, so a sweep of short runs spends its workers'
// time simulating; a run counts as done (progress, resume) once its line is durable.
class JournalPump {
 public:
  explicit JournalPump(JournalWriter& writer) : writer_(writer), thread_([this] { pump(); }) {}
  ~JournalPump() { close(); }
  JournalPump(const JournalPump&) = delete;
  JournalPump& operator=(const JournalPump&) = delete;

  // A finished run, written to its line by the journal thread (not by the worker, which goes on simulating).
  // The run must stay unchanged until close().
  void push(const SweepRun* run) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      pending_.push_back(run);
    }
    wake_.notify_one();
  }
  // Writes what is left and stops the thread; rethrows the failure of a write, if any.
  void close() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      closing_ = true;
    }
    wake_.notify_one();
    if (thread_.joinable()) thread_.join();
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  }
  int durable_lines() const { return durable_.load(); }
  const std::atomic<bool>& failed() const { return failed_; }

 private:
  void pump() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [this] { return closing_ || !pending_.empty(); });
      if (pending_.empty() && closing_) return;
      const std::vector<const SweepRun*> runs = std::exchange(pending_, {});
      lock.unlock();
      if (!failed_.load()) {
        try {
          std::string lines;
          for (const SweepRun* r : runs) lines += journal_run_line(*r);
          const int count = static_cast<int>(runs.size());
          writer_.append(lines);  // one write and one fsync for every line waiting
          durable_.fetch_add(count);
        } catch (...) {
          error_ = std::current_exception();
          failed_.store(true);  // stops the workers; nothing follows a failed append (JournalWriter)
        }
      }
      lock.lock();
    }
  }

  JournalWriter& writer_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::vector<const SweepRun*> pending_;
  bool closing_ = false;
  std::atomic<int> durable_{0};
  std::atomic<bool> failed_{false};
  std::exception_ptr error_;
  std::thread thread_;  // last: it starts once the rest is built
};

}  // namespace

std::string experiment_fingerprint(const Experiment& e) {
  const Design design = make_design(e);
  return fingerprint(e, design, point_scenarios(e, design));
}

SweepOutcome sweep(const SweepOptions& o) {
  check_options(o);
  const Experiment& e = o.experiment;
  SweepOutcome outcome;
  outcome.jobs = o.jobs;
  auto note = [&](const std::string& text) {
    if (o.on_note) o.on_note(text);
  };

  const Design design = make_design(e);
  const std::vector<Scenario> scenarios = point_scenarios(e, design);
  const int points = static_cast<int>(design.points.size());
  std::vector<std::vector<std::uint64_t>> seeds(points);
  for (int p = 0; p < points; ++p)
    for (int r = 0; r < e.replicates; ++r) seeds[p].push_back(run_seed(e, scenarios[p], r));
  outcome.points = points;
  outcome.total_runs = points * e.replicates;

  prepare_output_dir(o.out_dir);
  const std::string journal_path = (std::filesystem::path(o.out_dir) / kSweepJournal).string();
  const JournalHeader header{e.name, fingerprint(e, design, scenarios), points, e.replicates, e.scenario.seed,
                             e.scenario.measure.max_minutes};
  SweepRuns runs(points, std::vector<SweepRun>(e.replicates));
  std::vector<std::vector<bool>> done(points, std::vector<bool>(e.replicates, false));
  std::uint64_t keep_bytes = 0;
  if (o.resume && std::filesystem::exists(journal_path)) {
    JournalContents journal = read_journal(journal_path);
    if (journal.header) {
      const JournalHeader& h = *journal.header;
      if (!(h == header))
        throw InputError(Problem{
            "--resume", "", journal_path,
            fmt::format("was made with another experiment, scenario, replicates, seed or cap (\"{}\": fingerprint {}, "
                        "{} points x {} replicates, seed {}, max-minutes {}; now \"{}\": {}, {} x {}, {}, {}): run "
                        "without --resume to start again",
                        h.experiment, h.fingerprint, h.points, h.replicates, h.seed, h.max_minutes, header.experiment,
                        header.fingerprint, header.points, header.replicates, header.seed, header.max_minutes)});
      int ignored = 0;
      for (SweepRun& r : journal.runs) {
        if (r.point < 0 || r.point >= points || r.replicate < 0 || r.replicate >= e.replicates ||
            done[r.point][r.replicate] || r.seed != seeds[r.point][r.replicate] ||
            r.clusters.size() > static_cast<std::size_t>(e.scenario.measure.max_minutes) + 1) {
          ++ignored;  // a duplicate, or not of this design: never counted twice
          continue;
        }
        done[r.point][r.replicate] = true;
        runs[r.point][r.replicate] = std::move(r);
        ++outcome.resumed_runs;
      }
      keep_bytes = journal.valid_bytes;
      note(fmt::format("resuming: {} of {} runs found in {}{}{}", outcome.resumed_runs, outcome.total_runs,
                       journal_path, journal.torn_tail ? "; a torn last line was discarded" : "",
                       ignored ? fmt::format("; {} journalled runs ignored (duplicate or not of this design)", ignored)
                               : ""));
    } else {
      note(fmt::format("resuming: {} holds no complete header; starting afresh", journal_path));
    }
  } else if (o.resume) {
    note(fmt::format("resuming: no journal in {}; starting afresh", o.out_dir));
  }
  JournalWriter journal(journal_path, keep_bytes);
  if (keep_bytes == 0) journal.append(journal_header_line(header));

  // Replicate-major order: every prefix of the work mixes all points, so that the ETA by count is fair and an
  // interrupted sweep has some runs of each.
  std::vector<RunTask> tasks;
  for (int r = 0; r < e.replicates; ++r)
    for (int p = 0; p < points; ++p)
      if (!done[p][r]) tasks.push_back({p, r});

  const Clock::time_point start = Clock::now();
  JournalPump pump(journal);
  RunnerContext ctx;
  ctx.scenarios = &scenarios;
  ctx.seeds = &seeds;
  ctx.check_invariants = o.check_invariants;
  ctx.stop = o.stop;
  ctx.abort = &pump.failed();
  ctx.tick_period_s = o.progress_period_s;
  ctx.on_done = [&](SweepRun&& r) {
    SweepRun& slot = runs[r.point][r.replicate];  // its own slot: no other thread touches it
    slot = std::move(r);
    pump.push(&slot);
  };
  ctx.tick = [&] {
    if (o.on_progress)
      o.on_progress({outcome.total_runs, outcome.resumed_runs + pump.durable_lines(), outcome.resumed_runs,
                     seconds_since(start)});
  };
  const std::unique_ptr<SweepRunner> runner = thread_runner(o.jobs);
  RunnerStats stats;
  try {
    stats = runner->run(tasks, ctx);
  } catch (...) {
    try {
      pump.close();  // keep what finished; a journal failure of its own is secondary to the runner's
    } catch (...) {
    }
    throw;
  }
  pump.close();  // every finished run durable, or the journal's failure (a full disk) thrown
  outcome.wall_s = seconds_since(start);
  outcome.simulation_s = stats.simulation_s;
  outcome.simulation_cpu_s = stats.simulation_cpu_s;
  outcome.computed_runs = pump.durable_lines();
  if (o.on_progress)
    o.on_progress({outcome.total_runs, outcome.resumed_runs + outcome.computed_runs, outcome.resumed_runs,
                   outcome.wall_s});
  outcome.complete = outcome.resumed_runs + outcome.computed_runs == outcome.total_runs;
  if (!outcome.complete) return outcome;

  // All result files (and the figures, through on_files) are staged and moved into place together: a full
  // disk part way leaves the directory as it was, with the journal whole, for --resume.
  StagedOutput staged(o.out_dir);
  const std::filesystem::path dir(staged.dir());
  auto write = [&](const char* name, const std::string& text) { write_file_atomic((dir / name).string(), text); };
  if (e.report == ReportKind::kReproduce) {
    std::vector<int> all(points);
    for (int p = 0; p < points; ++p) all[p] = p;
    const ReproduceFiles files = make_reproduce_files(e.scenario, e.replicates, reproduce_settings(e, design, runs, all));
    write("runs.csv", files.runs_csv);
    write("curves.csv", files.curves_csv);
    write("summary.csv", files.summary_csv);
    write("comparisons.csv", files.comparisons_csv);
    write("summary.json", files.summary_json);
    write("claims.md", files.claims_md);
    write("sample_runs.csv", files.sample_runs_csv);
  } else {
    const SweepFiles files = make_sweep_files(e, design, runs);
    write("design.csv", files.design_csv);
    write("runs.csv", files.runs_csv);
    write("points.csv", files.points_csv);
    if (!files.effects_csv.empty()) write("effects.csv", files.effects_csv);
    if (!files.response_csv.empty()) write("response.csv", files.response_csv);
    if (!files.claims_csv.empty()) write("claims.csv", files.claims_csv);
  }
  if (o.on_files) {
    // The journal linked in, so that what on_files draws can read every run.
    namespace fs = std::filesystem;
    const fs::path link = dir / kSweepJournal;
    std::error_code ec;
    fs::create_hard_link(journal_path, link, ec);
    if (ec) fs::copy_file(journal_path, link, ec);
    o.on_files(staged.dir());
    fs::remove(link, ec);
  }
  staged.commit();
  return outcome;
}

}  // namespace stigmergy
