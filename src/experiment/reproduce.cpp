// The reproduce sweep: plan the settings, resume from the journal, run the rest on worker threads, write the
// result files once every run is done.
#include "stigmergy/reproduce.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <condition_variable>
#include <exception>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "experiment/reproduce_journal.hpp"
#include "experiment/reproduce_report.hpp"
#include "stigmergy/controller.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/experiment.hpp"
#include "stigmergy/outputs.hpp"
#include "stigmergy/rng.hpp"
#include "stigmergy/staged_output.hpp"

namespace stigmergy {

namespace {

constexpr int kMaxRuns = 100000;
constexpr int kMaxJobs = 1024;

// Thrown from the per-minute callback to abandon a run when asked to stop; never leaves this file.
struct Abandoned {};

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// CPU time of the calling thread: the cost of a run even when other processes share the cores.
double thread_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

ReproduceRun to_reproduce_run(const ReproduceSetting& setting, int run, std::uint64_t seed, const RunResult& r) {
  ReproduceRun out;
  out.controller = setting.controller;
  out.robots = setting.robots;
  out.run = run;
  out.seed = seed;
  out.minutes_to_single_cluster = r.minutes_to_single_cluster;
  for (std::size_t k = 0; k < r.minutes.size(); ++k) {
    // The journal stores the records by position: minute k at index k (SPEC 6, one record a minute).
    if (r.minutes[k].minute != static_cast<int>(k)) throw std::logic_error("per-minute records are not consecutive");
    out.clusters.push_back(r.minutes[k].clusters);
    out.largest.push_back(r.minutes[k].largest_cluster);
  }
  out.counters = r.counters;
  out.steps = r.steps;
  return out;
}

void check_options(const ReproduceOptions& o) {
  std::vector<Problem> problems;
  if (o.runs < 1 || o.runs > kMaxRuns)
    problems.push_back({"--runs", "", fmt::format("{}", o.runs), fmt::format("must be in [1, {}]", kMaxRuns)});
  if (o.jobs < 1 || o.jobs > kMaxJobs)
    problems.push_back({"--jobs", "", fmt::format("{}", o.jobs), fmt::format("must be in [1, {}]", kMaxJobs)});
  if (o.base.measure.max_minutes < 1)
    problems.push_back({"--max-minutes", "", fmt::format("{}", o.base.measure.max_minutes),
                        "must be at least 1 for a comparison of times"});
  if (o.out_dir.empty()) problems.push_back({"--out", "", "\"\"", "must name a directory"});
  if (!problems.empty()) throw InputError(problems);
}

}  // namespace

std::vector<ReproduceSetting> reproduce_design() {
  std::vector<ReproduceSetting> design;
  for (std::string_view c : kReproduceControllers)
    for (int r : kReproduceRobots) design.push_back({std::string(c), r});
  return design;
}

std::uint64_t reproduce_seed(std::uint64_t base_seed, std::string_view controller, int robots, int run) {
  // By the controller's name, not its place in the list, so that a run's seed never moves.
  return mix_seed(mix_seed(base_seed, fnv1a(controller), static_cast<std::uint64_t>(robots)),
                  static_cast<std::uint64_t>(run));
}

ReproduceOutcome reproduce(const ReproduceOptions& o) {
  check_options(o);
  ReproduceOutcome outcome;
  outcome.jobs = o.jobs;
  auto note = [&](const std::string& text) {
    if (o.on_note) o.on_note(text);
  };

  // The settings that can run now, each with its validated scenario.
  std::vector<SettingRuns> settings;
  std::vector<Scenario> scenarios;
  for (const ReproduceSetting& d : reproduce_design()) {
    SettingRuns s;
    s.setting = d;
    s.ran = is_controller(d.controller);
    Scenario sc = o.base;
    sc.controller = d.controller;
    sc.robots.count = d.robots;
    if (s.ran) {
      validate(sc);
      s.runs.resize(o.runs);
      outcome.total_runs += o.runs;
    } else if (std::find(outcome.missing_controllers.begin(), outcome.missing_controllers.end(), d.controller) ==
               outcome.missing_controllers.end()) {
      outcome.missing_controllers.push_back(d.controller);
      note(fmt::format("controller \"{}\" is not registered: its settings are skipped and the claims that need it "
                       "are reported as inconclusive (not run)",
                       d.controller));
    }
    settings.push_back(std::move(s));
    scenarios.push_back(std::move(sc));
  }

  prepare_output_dir(o.out_dir);
  const std::string journal_path = (std::filesystem::path(o.out_dir) / kReproduceJournal).string();
  const JournalHeader header = journal_header_for(o.base, o.runs);
  std::vector<std::vector<bool>> done(settings.size(), std::vector<bool>(o.runs, false));
  std::uint64_t keep_bytes = 0;
  if (o.resume && std::filesystem::exists(journal_path)) {
    JournalContents journal = read_journal(journal_path);
    if (journal.header) {
      const JournalHeader& h = *journal.header;
      if (!(h == header))
        throw InputError(Problem{
            "--resume", "", journal_path,
            fmt::format("was made with another scenario, runs, seed or cap (fingerprint {}, runs {}, seed {}, "
                        "max-minutes {}; now {}, {}, {}, {}): run without --resume to start again",
                        h.fingerprint, h.runs, h.seed, h.max_minutes, header.fingerprint, header.runs, header.seed,
                        header.max_minutes)});
      int ignored = 0;
      for (ReproduceRun& r : journal.runs) {
        std::size_t k = 0;
        while (k < settings.size() &&
               !(settings[k].setting.controller == r.controller && settings[k].setting.robots == r.robots))
          ++k;
        if (k == settings.size() || !settings[k].ran || r.run < 0 || r.run >= o.runs || done[k][r.run] ||
            r.seed != reproduce_seed(o.base.seed, r.controller, r.robots, r.run) ||
            r.clusters.size() > static_cast<std::size_t>(o.base.measure.max_minutes) + 1) {
          ++ignored;  // a controller no longer registered, or a duplicate: never counted twice
          continue;
        }
        done[k][r.run] = true;
        settings[k].runs[r.run] = std::move(r);
        ++outcome.resumed_runs;
      }
      keep_bytes = journal.valid_bytes;
      note(fmt::format("resuming: {} of {} runs found in {}{}{}", outcome.resumed_runs, outcome.total_runs,
                       journal_path, journal.torn_tail ? "; a torn last line was discarded" : "",
                       ignored ? fmt::format("; {} journalled runs ignored (unknown setting or duplicate)", ignored)
                               : ""));
    } else {
      note(fmt::format("resuming: {} holds no complete header; starting afresh", journal_path));
    }
  } else if (o.resume) {
    note(fmt::format("resuming: no journal in {}; starting afresh", o.out_dir));
  }
  JournalWriter journal(journal_path, keep_bytes);
  if (keep_bytes == 0) journal.append(journal_header_line(header));

  // Run-major order: every prefix of the work mixes all settings, so that the ETA by count is fair and an
  // interrupted sweep has some runs of each.
  struct Work {
    std::size_t setting;
    int run;
  };
  std::vector<Work> work;
  for (int run = 0; run < o.runs; ++run)
    for (std::size_t k = 0; k < settings.size(); ++k)
      if (settings[k].ran && !done[k][run]) work.push_back({k, run});

  std::atomic<std::size_t> next{0};
  std::atomic<int> finished{0};
  std::atomic<bool> failed{false};
  std::mutex mutex;  // guards error, simulation_s, active, and the condition variable
  std::condition_variable changed;
  std::exception_ptr error;
  int active = 0;
  auto stopping = [&] { return failed.load() || (o.stop && o.stop->load()); };

  auto worker = [&] {
    double simulation_s = 0.0, simulation_cpu_s = 0.0;
    try {
      for (;;) {
        if (stopping()) break;
        const std::size_t k = next.fetch_add(1);
        if (k >= work.size()) break;
        const Work w = work[k];
        const ReproduceSetting& setting = settings[w.setting].setting;
        Scenario s = scenarios[w.setting];
        s.seed = reproduce_seed(o.base.seed, setting.controller, setting.robots, w.run);
        RunOptions ro;
        ro.run = 0;  // the whole stream is in the seed: `stigmergy run --seed` repeats it
        ro.check_invariants = o.check_invariants;
        ro.on_record = [&](const World&, const MinuteRecord&) {
          if (stopping()) throw Abandoned{};
        };
        const Clock::time_point start = Clock::now();
        const double cpu_start = thread_cpu_s();
        RunResult result;
        try {
          result = run_experiment(s, ro);
        } catch (const Abandoned&) {
          simulation_s += seconds_since(start);
          simulation_cpu_s += thread_cpu_s() - cpu_start;
          break;
        }
        const double wall_s = seconds_since(start), cpu_s = thread_cpu_s() - cpu_start;
        simulation_s += wall_s;
        simulation_cpu_s += cpu_s;
        ReproduceRun r = to_reproduce_run(setting, w.run, s.seed, result);
        r.wall_s = wall_s;
        r.cpu_s = cpu_s;
        journal.append(journal_run_line(r));
        settings[w.setting].runs[w.run] = std::move(r);  // its own slot: no other thread touches it
        finished.fetch_add(1);
        changed.notify_all();
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(mutex);
      if (!error) error = std::current_exception();
      failed.store(true);
    }
    const std::lock_guard<std::mutex> lock(mutex);
    outcome.simulation_s += simulation_s;
    outcome.simulation_cpu_s += simulation_cpu_s;
    --active;
    changed.notify_all();
  };

  const Clock::time_point start = Clock::now();
  auto progress = [&] {
    if (o.on_progress)
      o.on_progress({outcome.total_runs, outcome.resumed_runs + finished.load(), outcome.resumed_runs,
                     seconds_since(start)});
  };
  const int jobs = static_cast<int>(std::min<std::size_t>(o.jobs, work.size()));
  std::vector<std::thread> threads;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    active = jobs;
  }
  for (int j = 0; j < jobs; ++j) threads.emplace_back(worker);
  progress();
  {
    std::unique_lock<std::mutex> lock(mutex);
    const auto period = std::chrono::duration<double>(o.progress_period_s);
    while (active > 0) {
      changed.wait_for(lock, period);
      lock.unlock();
      progress();
      lock.lock();
    }
  }
  for (std::thread& t : threads) t.join();
  outcome.wall_s = seconds_since(start);
  outcome.computed_runs = finished.load();
  if (error) std::rethrow_exception(error);

  outcome.complete = outcome.resumed_runs + outcome.computed_runs == outcome.total_runs;
  if (!outcome.complete) return outcome;
  const ReproduceFiles files = make_reproduce_files(o.base, o.runs, settings);
  // All result files (and the figures, through on_files) are staged and moved into place together: a full
  // disk part way leaves the directory as it was, with the journal whole, for --resume.
  StagedOutput staged(o.out_dir);
  const std::filesystem::path dir(staged.dir());
  write_file_atomic((dir / "runs.csv").string(), files.runs_csv);
  write_file_atomic((dir / "curves.csv").string(), files.curves_csv);
  write_file_atomic((dir / "summary.csv").string(), files.summary_csv);
  write_file_atomic((dir / "comparisons.csv").string(), files.comparisons_csv);
  write_file_atomic((dir / "summary.json").string(), files.summary_json);
  write_file_atomic((dir / "claims.md").string(), files.claims_md);
  if (o.on_files) {
    // The figures' thin lines come from the journal: a hard link shows it in the staging directory for free.
    namespace fs = std::filesystem;
    const fs::path link = dir / kReproduceJournal;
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
