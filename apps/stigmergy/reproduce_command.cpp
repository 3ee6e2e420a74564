// stigmergy reproduce: the paper's comparison (every controller with 1 and 2 robots, many seeded runs),
// with a progress line, clean stops on SIGINT / SIGTERM, and --resume from the journal.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <thread>

#include <fmt/format.h>

#include "commands.hpp"
#include "stigmergy/render.hpp"
#include "stigmergy/reproduce.hpp"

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
  void operator()(const ReproduceProgress& p) {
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
      std::fprintf(stderr, "reproduce: %d/%d runs (%d%%), %s elapsed, ETA %s\n", p.done_runs, p.total_runs,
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
  bool tty_ = ::isatty(STDERR_FILENO) != 0;
  bool drawn_ = false;
  double last_s_ = -std::numeric_limits<double>::infinity();
  int last_decile_ = -1;
};

struct ReproduceArgs {
  ScenarioOptions scenario;
  int runs = kReproduceDefaultRuns;
  int jobs = std::max(1u, std::thread::hardware_concurrency());
  std::string out_dir = "results";
  bool resume = false;
  bool figures = true;
  bool check_invariants = kInvariantsByDefault;
};

int reproduce_command(const ReproduceArgs& args) {
  ReproduceOptions o;
  // The design sets the controller of every run: the file's own controller must not fail validation.
  ScenarioOptions scenario = args.scenario;
  scenario.controller = std::string(kReproduceControllers[0]);
  o.base = scenario.build();  // all input checked before anything is written
  if (args.figures) require_gnuplot();  // a missing gnuplot fails before hours of runs, not after
  o.runs = args.runs;
  o.jobs = args.jobs;
  o.out_dir = args.out_dir;
  o.resume = args.resume;
  o.check_invariants = args.check_invariants;
  o.stop = &g_stop;
  ProgressPrinter printer;
  o.on_progress = [&](const ReproduceProgress& p) { printer(p); };
  // The figures (median and 10-90% bands, a few runs as thin lines) and report.html, from the files just
  // written: the same code as `stigmergy plot DIR`.
  if (args.figures) o.on_files = [](const std::string& dir) { plot_output_dir(dir, PlotOptions{}); };
  o.on_note = [&](const std::string& text) {
    printer.finish();
    std::fprintf(stderr, "stigmergy: note: %s\n", text.c_str());
  };

  g_stop.store(false);
  g_signal = 0;
  ReproduceOutcome outcome;
  {
    const StopSignals signals;
    outcome = reproduce(o);
  }
  printer.finish();
  const std::string journal = (std::filesystem::path(args.out_dir) / kReproduceJournal).string();
  if (!outcome.complete) {
    const int signal = g_signal;
    std::fprintf(stderr,
                 "stigmergy: stopped%s: %d of %d runs kept in %s; continue with the same options and --resume\n",
                 signal == SIGINT ? " by SIGINT" : signal == SIGTERM ? " by SIGTERM" : "",
                 outcome.resumed_runs + outcome.computed_runs, outcome.total_runs, journal.c_str());
    return 128 + (signal ? signal : SIGINT);  // the shell's convention for a death by signal
  }
  const double capacity_s = outcome.wall_s * outcome.jobs;
  fmt::print("reproduce: {} runs ({} resumed, {} computed) in {:.1f} s on {} workers; simulation {:.1f} s = {:.0f}% "
             "of wall x workers ({:.1f} s of CPU); results in {}\n",
             outcome.total_runs, outcome.resumed_runs, outcome.computed_runs, outcome.wall_s, outcome.jobs,
             outcome.simulation_s, capacity_s > 0 ? 100.0 * outcome.simulation_s / capacity_s : 0.0,
             outcome.simulation_cpu_s, args.out_dir);
  return 0;
}

}  // namespace

Action add_reproduce_command(CLI::App& app) {
  auto args = std::make_shared<ReproduceArgs>();
  CLI::App* cmd = app.add_subcommand(
      "reproduce",
      fmt::format("Reproduce the paper's comparison: controllers {{random, rules, immune}} x {{1, 2}} robots, N runs "
                  "each; writes runs.csv, curves.csv, summary.csv, comparisons.csv, summary.json and claims.md"));
  cmd->add_option("--runs", args->runs,
                  fmt::format("Runs per setting (default {}: about two minutes on two idle cores)", kReproduceDefaultRuns))
      ->type_name("N");
  cmd->add_option("--jobs", args->jobs, "Worker threads (default: the number of cores); results do not depend on it")
      ->type_name("J");
  cmd->add_option("--max-minutes", args->scenario.max_minutes,
                  "Cap on simulated minutes; a run reaching it is right-censored")
      ->type_name("M");
  cmd->add_option("--scenario", args->scenario.scenario_file, "Scenario file (TOML); default: the paper's scenario")
      ->type_name("FILE");
  cmd->add_option("--network", args->scenario.network_file, "Immune network file (TOML) for the immune settings")
      ->type_name("FILE");
  cmd->add_option("--set", args->scenario.sets,
                  "Set one scenario key for every run, as a scenario file would (repeatable): --set "
                  "robots.speed_mps=0.08")
      ->type_name("KEY=VALUE");
  cmd->add_option("--seed", args->scenario.seed, "Base seed; each run's seed is derived from it")->type_name("S");
  cmd->add_option("--out", args->out_dir, "Output directory (default results/)")->type_name("DIR");
  cmd->add_flag("--resume", args->resume, "Continue an interrupted sweep from DIR/.journal.jsonl");
  cmd->add_flag("--check-invariants,!--no-check-invariants", args->check_invariants,
                "Check the world after every step of every run (pucks conserved, robots inside and apart, values "
                "finite); a violation stops the sweep with the step, robot and values (default: on in Debug builds)");
  cmd->add_flag("!--no-figures", args->figures,
                "Skip the figures and report.html (which need gnuplot); redraw them later with stigmergy plot DIR");
  return [args] { return reproduce_command(*args); };
}

}  // namespace stigmergy::cli
