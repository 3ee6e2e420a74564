// The progress line, the stop signals and the summary of a sweep on the command line.
#include "sweep_progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "stigmergy/mpi_job.hpp"

namespace stigmergy::cli {

namespace {

// Set by the signal handler; std::atomic<bool> is lock-free, hence async-signal-safe to store.
std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_stop_signal(int signal) {
  g_signal = signal;
  g_stop.store(true);
}

// Installs the handlers for the sweep and restores the previous ones after. SA_RESETHAND: a second Ctrl-C
// kills at once, which is safe since every finished run is already fsync'd in the journal.
class StopSignals {
 public:
  StopSignals() {
    struct sigaction action {};
    action.sa_handler = on_stop_signal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESETHAND;
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

std::string clock_text(double s) {
  const long t = std::lround(std::max(0.0, s));
  return t >= 3600 ? fmt::format("{}:{:02}:{:02}", t / 3600, t / 60 % 60, t % 60) : fmt::format("{}:{:02}", t / 60, t % 60);
}

// A bar redrawn in place on a terminal; otherwise a plain line every 10% of the runs or every 10 s, whichever
// comes first, so that logs stay short.
class ProgressPrinter {
 public:
  explicit ProgressPrinter(std::string what) : what_(std::move(what)) {}
  void operator()(const SweepProgress& p) {
    const int session_done = p.done_runs - p.resumed_runs;
    const int left = p.total_runs - p.done_runs;
    const std::string eta = session_done > 0 ? clock_text(p.elapsed_s / session_done * left) : std::string("--:--");
    const double fraction = p.total_runs > 0 ? static_cast<double>(p.done_runs) / p.total_runs : 1.0;
    if (tty_) {
      if (p.elapsed_s - last_s_ < kTtyPeriodS && p.done_runs != p.total_runs) return;
      constexpr int kWidth = 30;
      const int filled = static_cast<int>(fraction * kWidth);
      std::fprintf(stderr, "\r[%s%s] %d/%d runs %3d%%  %s elapsed  ETA %s\033[K",
                   std::string(filled, '#').c_str(), std::string(kWidth - filled, '-').c_str(), p.done_runs,
                   p.total_runs, static_cast<int>(fraction * 100), clock_text(p.elapsed_s).c_str(), eta.c_str());
      drawn_ = true;
    } else {
      const int decile = static_cast<int>(fraction * 10);
      if (decile <= last_decile_ && p.elapsed_s - last_s_ < kLogPeriodS) return;
      last_decile_ = decile;
      std::fprintf(stderr, "%s: %d/%d runs (%d%%), %s elapsed, ETA %s\n", what_.c_str(), p.done_runs, p.total_runs,
                   static_cast<int>(fraction * 100), clock_text(p.elapsed_s).c_str(), eta.c_str());
    }
    std::fflush(stderr);
    last_s_ = p.elapsed_s;
  }
  void finish() {
    if (drawn_) std::fputc('\n', stderr);
    drawn_ = false;
  }

 private:
  static constexpr double kTtyPeriodS = 0.25;
  static constexpr double kLogPeriodS = 10.0;
  std::string what_;
  bool tty_ = ::isatty(STDERR_FILENO) != 0;
  bool drawn_ = false;
  double last_s_ = -std::numeric_limits<double>::infinity();
  int last_decile_ = -1;
};

// " by SIGTERM" or " (rank 2 ... was sent ...)": what stopped a sweep or a calibration, for its closing line.
std::string stopped_by_text(const std::string& stopped_by, int signal) {
  if (!stopped_by.empty()) return " (" + stopped_by + ")";
  if (signal == SIGINT) return " by SIGINT";
  if (signal == SIGTERM) return " by SIGTERM";
  return "";
}

// "2 workers", or "3 MPI ranks (6 workers; runs per rank 410, 298, 292)".
std::string workers_text(int ranks, int jobs, const std::vector<int>& runs_by_rank, bool mpi) {
  if (ranks <= 1 && !mpi) return fmt::format("{} workers", jobs);
  return fmt::format("{} MPI ranks ({} workers; runs per rank {})", ranks, jobs, fmt::join(runs_by_rank, ", "));
}

// A calibration's line: its total is unknown until the last generation, so the ETA is the generation's, from
// the particles accepted so far; generation 0, which accepts its whole population at once when its runs are done,
// from its runs (an early one: its settings come in order and the last may be the dearest, the random walk's).
class CalibrationPrinter {
 public:
  void operator()(const CalibrateProgress& p) {
    std::string eta = "--:--";
    if (p.accepted > 0 && p.accepted < p.population)
      eta = clock_text(p.generation_elapsed_s / p.accepted * (p.population - p.accepted));
    else if (p.accepted == 0 && p.generation_computed_runs > 0 && p.generation_runs < p.generation_runs_planned)
      eta = clock_text(p.generation_elapsed_s / static_cast<double>(p.generation_computed_runs) *
                       static_cast<double>(p.generation_runs_planned - p.generation_runs));
    const std::string epsilon = std::isinf(p.epsilon) ? std::string("inf") : fmt::format("{:.4g}", p.epsilon);
    const std::string text =
        fmt::format("generation {}/{} (epsilon {}): {}/{} accepted of {} proposed, {} runs, {} elapsed, generation ETA {}",
                    p.generation, p.generations, epsilon, p.accepted, p.population, p.evaluated, p.runs,
                    clock_text(p.elapsed_s), eta);
    if (tty_) {
      if (p.elapsed_s - last_s_ < 0.25 && p.generation == last_generation_) return;
      std::fprintf(stderr, "\r%s\033[K", text.c_str());
      drawn_ = true;
    } else {
      if (p.generation == last_generation_ && p.elapsed_s - last_s_ < 10.0) return;
      std::fprintf(stderr, "calibrate: %s\n", text.c_str());
    }
    std::fflush(stderr);
    last_s_ = p.elapsed_s;
    last_generation_ = p.generation;
  }
  void finish() {
    if (drawn_) std::fputc('\n', stderr);
    drawn_ = false;
  }

 private:
  bool tty_ = ::isatty(STDERR_FILENO) != 0;
  bool drawn_ = false;
  double last_s_ = -std::numeric_limits<double>::infinity();
  int last_generation_ = -1;
};

}  // namespace

int run_calibration_with_progress(CalibrateOptions o) {
  o.stop = &g_stop;
  const bool worker = o.mpi && o.mpi->rank() != 0;
  CalibrationPrinter printer;
  if (!worker) o.on_progress = [&](const CalibrateProgress& p) { printer(p); };
  o.on_note = [&](const std::string& text) {
    printer.finish();
    std::fprintf(stderr, "stigmergy: note: %s\n", text.c_str());
  };
  g_stop.store(false);
  g_signal = 0;
  CalibrateOutcome outcome;
  {
    const StopSignals signals;
    outcome = calibrate(o);
  }
  printer.finish();
  const int signal = g_signal;
  if (worker) return outcome.complete ? 0 : 128 + (signal ? signal : SIGTERM);
  const std::string journal = (std::filesystem::path(o.out_dir) / kSweepJournal).string();
  if (!outcome.complete) {
    const std::string by = stopped_by_text(outcome.stopped_by, signal);
    std::fprintf(stderr, "stigmergy: stopped%s: %lld runs kept in %s; continue with the same options and --resume\n",
                 by.c_str(), static_cast<long long>(outcome.runs), journal.c_str());
    return 128 + (signal ? signal : SIGINT);
  }
  const double capacity_s = outcome.wall_s * outcome.jobs;
  const std::string where = workers_text(outcome.ranks, outcome.jobs, outcome.runs_by_rank, o.mpi != nullptr);
  fmt::print("calibrate: {} generation{} (stopped by {}), the posterior is generation {}; {} runs ({} resumed, {} "
             "computed; {} saved by early rejection) in {:.1f} s on {}; simulation {:.1f} s = {:.0f}% of wall x "
             "workers ({:.1f} s of CPU); results in {}\n",
             outcome.generations, outcome.generations == 1 ? "" : "s", outcome.stop_reason, outcome.posterior,
             outcome.runs, outcome.resumed_runs, outcome.computed_runs, outcome.runs_saved, outcome.wall_s, where,
             outcome.simulation_s, capacity_s > 0 ? 100.0 * outcome.simulation_s / capacity_s : 0.0,
             outcome.simulation_cpu_s, o.out_dir);
  return 0;
}

int run_sweep_with_progress(SweepOptions o, const std::string& what) {
  o.stop = &g_stop;
  const bool worker = o.mpi && o.mpi->rank() != 0;  // rank 0 alone speaks for an MPI job
  ProgressPrinter printer(what);
  if (!worker) o.on_progress = [&](const SweepProgress& p) { printer(p); };
  o.on_note = [&](const std::string& text) {
    printer.finish();
    std::fprintf(stderr, "stigmergy: note: %s\n", text.c_str());
  };
  g_stop.store(false);
  g_signal = 0;
  SweepOutcome outcome;
  {
    const StopSignals signals;
    outcome = sweep(o);
  }
  printer.finish();
  const int signal = g_signal;
  if (worker) return outcome.complete ? 0 : 128 + (signal ? signal : SIGTERM);
  const std::string journal = (std::filesystem::path(o.out_dir) / kSweepJournal).string();
  const std::string shard = outcome.shard.count > 0
                                ? fmt::format(" shard {}/{}", outcome.shard.index, outcome.shard.count)
                                : std::string();
  if (!outcome.complete) {
    const std::string by = stopped_by_text(outcome.stopped_by, signal);
    std::fprintf(stderr, "stigmergy: stopped%s: %d of %d runs%s kept in %s; continue with the same options%s\n",
                 by.c_str(), outcome.resumed_runs + outcome.computed_runs, outcome.total_runs,
                 shard.empty() ? "" : (" of" + shard).c_str(), journal.c_str(),
                 outcome.shard.count > 0 ? " (a shard resumes by itself)" : " and --resume");
    return 128 + (signal ? signal : SIGINT);  // the shell's convention for a death by signal
  }
  const double capacity_s = outcome.wall_s * outcome.jobs;
  const std::string where = workers_text(outcome.ranks, outcome.jobs, outcome.runs_by_rank, o.mpi != nullptr);
  fmt::print("{}{}: {} runs ({} resumed, {} computed) in {:.1f} s on {}; simulation {:.1f} s = {:.0f}% "
             "of wall x workers ({:.1f} s of CPU); {} {}\n",
             what, shard, outcome.total_runs, outcome.resumed_runs, outcome.computed_runs, outcome.wall_s, where,
             outcome.simulation_s, capacity_s > 0 ? 100.0 * outcome.simulation_s / capacity_s : 0.0,
             outcome.simulation_cpu_s, shard.empty() ? "results in" : "journal in",
             shard.empty() ? o.out_dir : journal);
  if (!shard.empty())
    std::fprintf(stderr, "stigmergy: note: once all %d shards are done: stigmergy merge SHARD-DIRS... --out DIR\n",
                 outcome.shard.count);
  return 0;
}

}  // namespace stigmergy::cli
