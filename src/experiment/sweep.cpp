// The sweep engine: the design and every point's scenario and seeds, the journal (resumed on --resume), the
// runs still to do on a runner, and the result files once every run is done, staged and moved into place
// together.
#include "stigmergy/sweep.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <filesystem>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "cluster/rank_runner.hpp"
#include "experiment/sweep_journal.hpp"
#include "experiment/sweep_plan.hpp"
#include "experiment/sweep_results.hpp"
#include "experiment/sweep_runner.hpp"
#include "report/sweep_report.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/mpi_job.hpp"
#include "stigmergy/outputs.hpp"
#include "stigmergy/world.hpp"

namespace stigmergy {

namespace {

constexpr int kMaxJobs = 1024;

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

void check_options(const SweepOptions& o) {
  std::vector<Problem> problems;
  if (o.jobs < 1 || o.jobs > kMaxJobs)
    problems.push_back({"--jobs", "", fmt::format("{}", o.jobs), fmt::format("must be in [1, {}]", kMaxJobs)});
  if (o.threads < 1 || o.threads > kMaxThreads)
    problems.push_back({"--threads", "", fmt::format("{}", o.threads), fmt::format("must be in [1, {}]", kMaxThreads)});
  if (o.out_dir.empty()) problems.push_back({"--out", "", "\"\"", "must name a directory"});
  if (o.shard.count < 0 || (o.shard.count > 0 && (o.shard.index < 1 || o.shard.index > o.shard.count)))
    problems.push_back({"--shard", "", fmt::format("{}/{}", o.shard.index, o.shard.count), "must be K/N with 1 <= K <= N"});
  if (!problems.empty()) throw InputError(problems);
}

// What every runner of the plan's runs needs, on rank 0 and on a worker rank alike.
RunnerContext runner_context(const SweepPlan& plan, const SweepOptions& o) {
  RunnerContext ctx;
  ctx.scenarios = &plan.scenarios;
  ctx.seeds = &plan.seeds;
  ctx.check_invariants = o.check_invariants;
  ctx.threads = o.threads;
  ctx.stop = o.stop;
  ctx.fingerprint = plan.fingerprint;
  return ctx;
}

}  // namespace

SweepOutcome sweep(const SweepOptions& o) {
  check_options(o);
  const Experiment& e = o.experiment;
  SweepOutcome outcome;
  outcome.jobs = o.jobs;
  auto note = [&](const std::string& text) {
    if (o.on_note) o.on_note(text);
  };

  const SweepPlan plan = make_plan(e);
  const int points = plan.points;
  outcome.points = points;
  outcome.shard = o.shard;
  if (o.shard.count > plan.total_runs())
    throw InputError(Problem{"--shard", "", to_string(o.shard),
                             fmt::format("N must be at most the sweep's {} runs ({} points x {} replicates)",
                                         plan.total_runs(), points, e.replicates)});
  std::vector<std::vector<bool>> done(points, std::vector<bool>(e.replicates, false));
  outcome.total_runs = static_cast<int>(shard_tasks(plan, o.shard, done).size());

  RankLink* link = nullptr;
  if (o.mpi) {
    link = dynamic_cast<RankLink*>(o.mpi);
    if (!link) throw std::logic_error("SweepOptions::mpi is not a job that join_mpi_job made");
    outcome.rank = link->rank();
    outcome.ranks = link->size();
  }
  if (link && link->rank() != 0) {
    // A worker rank: the runs rank 0 hands out, nothing written here.
    const Clock::time_point start = Clock::now();
    const ServeOutcome served = serve_runs(*link, o.jobs, runner_context(plan, o));
    outcome.complete = served.complete;
    outcome.wall_s = seconds_since(start);
    outcome.computed_runs = served.stats.runs_by_rank.empty() ? 0 : served.stats.runs_by_rank[0];
    outcome.simulation_s = served.stats.simulation_s;
    outcome.simulation_cpu_s = served.stats.simulation_cpu_s;
    return outcome;
  }

  // Every rank of an MPI job agrees before anything is written: another experiment or another rank's bad input
  // stops the job here (MpiJob::end), with no journal begun and no progress shown.
  std::optional<Greeting> greeting;
  if (link && link->size() > 1) greeting = greet_ranks(*link, plan.fingerprint);

  prepare_output_dir(o.out_dir);
  const std::string journal_path = (std::filesystem::path(o.out_dir) / kSweepJournal).string();
  const JournalHeader header = journal_header(e, plan, o.shard, o.recipe);
  const bool is_shard = o.shard.count > 0;
  const bool resume = o.resume || is_shard;  // a job array's task that is rerun continues its shard
  const char* resume_key = o.resume ? "--resume" : "--shard";
  SweepRuns runs(points, std::vector<SweepRun>(e.replicates));
  std::uint64_t keep_bytes = 0;
  // One experiment per directory: another's journal, or result files beside no journal of this one, are not
  // written over (its effects.csv would stay beside this one's files, and plot would draw it) unless --force
  // removes them first. Under --resume or --shard a journal there, another's or damaged, has its own message
  // below.
  const std::optional<JournalHeader> there = read_journal_header(journal_path);
  const std::vector<std::string> present = result_files(o.out_dir);
  const bool theirs = there ? !same_sweep(*there, header)
                            : std::any_of(present.begin(), present.end(),
                                          [](const std::string& f) { return f != kSweepJournal; });
  if (theirs && o.force) {
    for (const std::string& name : present) {
      std::error_code ec;
      if (!std::filesystem::remove(std::filesystem::path(o.out_dir) / name, ec) && ec)
        throw InputError(Problem{"--force", "", o.out_dir, fmt::format("cannot remove {}: {}", name, ec.message())});
    }
    note(fmt::format("--force: removed {} files of another experiment from {}", present.size(), o.out_dir));
  } else if (theirs && (!resume || !std::filesystem::exists(journal_path))) {
    std::vector<std::string> shown;  // the first four result files, the journal apart
    std::size_t others = 0;
    for (const std::string& f : present)
      if (f != kSweepJournal && ++others <= 4) shown.push_back(f);
    const std::string whose =
        there ? fmt::format("another experiment's results (\"{}\", fingerprint {}, {} points x {} replicates{})",
                            there->experiment, there->fingerprint, there->points, there->replicates,
                            there->shards > 0 ? fmt::format(", shard {}/{}", there->shard, there->shards) : "")
              : fmt::format("results that are not this experiment's ({}{}, and {})",
                            fmt::join(shown, ", "), others > shown.size() ? ", ..." : "",
                            std::filesystem::exists(journal_path)
                                ? "a journal whose header cannot be read: damaged, or of an older stigmergy"
                                : "no journal of it");
    throw InputError(Problem{"--out", "", o.out_dir,
                             fmt::format("holds {}: give another --out, or --force to replace them", whose)});
  }
  if (resume && !(theirs && o.force) && std::filesystem::exists(journal_path)) {
    const char* advice = is_shard ? kShardAdvice : kResumeAdvice;
    JournalContents journal = read_journal(journal_path, advice);
    if (journal.header) {
      const JournalHeader& h = *journal.header;
      if (!same_sweep(h, header)) {
        // A whole sweep's message as it always was; a shard's says which shard each is.
        const bool shards = is_shard || h.shards > 0;
        auto shard_text = [](int k, int n) { return n > 0 ? fmt::format("shard {}/{}", k, n) : std::string("no shard"); };
        throw InputError(Problem{
            resume_key, "", journal_path,
            fmt::format("was made with another experiment, scenario, replicates, seed or cap{} (\"{}\": fingerprint {}, "
                        "{} points x {} replicates, seed {}, max-minutes {}; now \"{}\": {}, {} x {}, {}, {}{}){}",
                        shards ? " or shard" : "", h.experiment, h.fingerprint, h.points, h.replicates, h.seed,
                        h.max_minutes, header.experiment, header.fingerprint, header.points, header.replicates,
                        header.seed, header.max_minutes,
                        shards ? fmt::format("; {}, now {}", shard_text(h.shard, h.shards),
                                             shard_text(header.shard, header.shards))
                               : "",
                        is_shard ? ": give this shard another --out, or delete the journal to start it again"
                                 : ": run without --resume to start again")});
      }
      // Every run a point and replicate of this design (and shard), with its seed, plausible, and none twice
      // with other results: a damaged journal is refused, never half used.
      const std::size_t lines = journal.runs.size();
      check_journal_runs(journal, plan, o.shard, journal_path, advice);
      const std::size_t repeated = lines - journal.runs.size();
      for (SweepRun& r : journal.runs) {
        done[r.point][r.replicate] = true;
        runs[r.point][r.replicate] = std::move(r);
        ++outcome.resumed_runs;
      }
      keep_bytes = journal.valid_bytes;
      note(fmt::format("resuming{}: {} of {} runs found in {}{}{}", is_shard ? " shard " + to_string(o.shard) : "",
                       outcome.resumed_runs, outcome.total_runs, journal_path,
                       journal.torn_tail ? "; a torn last line was discarded" : "",
                       repeated ? fmt::format("; {} repeated lines ignored (the same run with the same results)",
                                              repeated)
                                : ""));
    } else {
      note(fmt::format("resuming: {} holds no complete header; starting afresh", journal_path));
    }
  } else if (o.resume) {
    note(fmt::format("resuming: no journal in {}; starting afresh", o.out_dir));
  }
  JournalWriter journal(journal_path, keep_bytes);
  if (keep_bytes == 0) journal.append(journal_header_line(header));

  const std::vector<RunTask> tasks = shard_tasks(plan, o.shard, done);

  const Clock::time_point start = Clock::now();
  JournalPump pump(journal);
  RunnerContext ctx = runner_context(plan, o);
  ctx.abort = &pump.failed();
  ctx.tick_period_s = o.progress_period_s;
  ctx.on_done = [&](SweepRun&& r) {
    SweepRun& slot = runs[r.point][r.replicate];  // its own slot: no other thread touches it
    slot = std::move(r);
    pump.push([&slot] { return journal_run_line(slot); });
  };
  ctx.tick = [&] {
    if (o.on_progress)
      o.on_progress({outcome.total_runs, outcome.resumed_runs + pump.durable_lines(), outcome.resumed_runs,
                     seconds_since(start)});
  };
  const std::unique_ptr<SweepRunner> runner =
      link ? rank_runner(*link, o.jobs, std::move(greeting)) : thread_runner(o.jobs);
  RunnerStats stats;
  try {
    stats = runner->run(tasks, ctx);
  } catch (const RankLost& lost) {
    try {
      pump.close();
    } catch (...) {
    }
    throw RankLost(fmt::format("{}; {} of {} runs are kept in {}: the same command with --resume finishes the sweep",
                               lost.what(), outcome.resumed_runs + pump.durable_lines(), outcome.total_runs,
                               journal_path));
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
  outcome.runs_by_rank = stats.runs_by_rank;
  outcome.stopped_by = stats.stopped_by;
  if (link) outcome.jobs = stats.workers;
  if (o.on_progress)
    o.on_progress({outcome.total_runs, outcome.resumed_runs + outcome.computed_runs, outcome.resumed_runs,
                   outcome.wall_s});
  outcome.complete = outcome.resumed_runs + outcome.computed_runs == outcome.total_runs;
  if (!outcome.complete) return outcome;

  if (!outcome.complete || is_shard) return outcome;  // a shard's files are merge's to write

  // All result files (and the figures, through on_files) are staged and moved into place together: a full
  // disk part way leaves the directory as it was, with the journal whole, for --resume.
  write_result_files(e, plan, runs, o.out_dir, ResultJournal{journal_path}, o.on_files);
  return outcome;
}

}  // namespace stigmergy
