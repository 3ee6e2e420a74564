// stigmergy run: one seeded run, a one-line summary, and with --out its files.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "commands.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/experiment.hpp"
#include "stigmergy/invariants.hpp"
#include "stigmergy/network_trace.hpp"
#include "stigmergy/outputs.hpp"
#include "stigmergy/run_record.hpp"
#include "stigmergy/staged_output.hpp"
#include "run_pictures.hpp"

namespace stigmergy::cli {

namespace {

struct RunArgs {
  ScenarioOptions scenario;
  std::string out_dir;
  bool check_invariants = kInvariantsByDefault;
  std::string trace_file;
  PictureOptions pictures;
  int threads = 1;
  int pucks_every = 1;
};

// The --trace rows of one robot, with the time of each: robots decide in parallel, each into its own record,
// and the file lists them by time, then robot, as one thread would have written them.
struct RobotTrace {
  std::string rows;
  std::vector<std::pair<double, std::size_t>> starts;  // time_s and offset of each row
};

std::string merge_traces(std::string out, const std::vector<RobotTrace>& traces) {
  std::vector<std::size_t> next(traces.size(), 0);
  for (;;) {
    double t = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < traces.size(); ++i)
      if (next[i] < traces[i].starts.size()) t = std::min(t, traces[i].starts[next[i]].first);
    if (t == std::numeric_limits<double>::infinity()) return out;
    for (std::size_t i = 0; i < traces.size(); ++i) {
      const RobotTrace& r = traces[i];
      for (; next[i] < r.starts.size() && r.starts[next[i]].first == t; ++next[i]) {
        const std::size_t end = next[i] + 1 < r.starts.size() ? r.starts[next[i] + 1].second : r.rows.size();
        out.append(r.rows, r.starts[next[i]].second, end - r.starts[next[i]].second);
      }
    }
  }
}

int run(const RunArgs& args) {
  const Scenario s = args.scenario.build();  // all input checked before anything is written
  check_threads(args.threads);
  if (args.pucks_every < 0)
    throw InputError(Problem{"--pucks-every", "", fmt::format("{}", args.pucks_every),
                             "must be a whole number of records >= 0 (0: only the first and the last)"});
  if (!args.trace_file.empty() && !observe_network(*make_controller(s), {}))
    throw InputError(Problem{"--trace", "", args.trace_file,
                             fmt::format("needs a controller with an immune network (--controller immune), not {}",
                                         s.controller)});
  if (!args.trace_file.empty()) {
    const std::filesystem::path parent = std::filesystem::path(args.trace_file).parent_path();
    if (!parent.empty() && !std::filesystem::is_directory(parent))
      throw InputError(Problem{"--trace", "", args.trace_file, "its directory does not exist"});
  }
  RunPictures pictures(args.pictures, s, args.out_dir);  // checks its options
  // Every file of --out is written into a staging directory and moved into place only when all are written.
  std::optional<StagedOutput> staged;
  if (!args.out_dir.empty()) staged.emplace(args.out_dir);

  // pucks.csv: every --pucks-every-th record, and always the first and the last (kept aside until the run
  // ends, then added if it was not one of them).
  std::string pucks, last_pucks;
  RunOptions options;
  options.check_invariants = args.check_invariants;
  options.threads = args.threads;
  if (!args.out_dir.empty()) {
    pucks = kPucksCsvHeader;
    options.on_record = [&](const World& w, const MinuteRecord& r) {
      const int k = r.minute;  // the record's index: minutes count records
      last_pucks.clear();
      append_pucks_csv(k == 0 || (args.pucks_every > 0 && k % args.pucks_every == 0) ? pucks : last_pucks, w, k);
    };
  }
  pictures.attach(options);
  // --trace: every robot's network updates are recorded in memory and written once, after the run.
  std::vector<RobotTrace> traces;
  if (!args.trace_file.empty()) {
    traces.resize(s.robots.count);
    options.on_start = [&traces](World& w) {
      for (int i = 0; i < static_cast<int>(w.robots.size()); ++i)
        observe_network(*w.controls[i].controller, [t = &traces[i], i](const NetworkUpdate& u) {
          t->starts.emplace_back(u.time_s, t->rows.size());
          append_network_trace_row(t->rows, i, u);
        });
    };
  }
  const auto start = std::chrono::steady_clock::now();
  const RunResult result = run_experiment(s, options);
  pucks += last_pucks;
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const RunRecord record = run_record(result);
  const std::string outcome = record.minutes_to_single_cluster
                                  ? fmt::format("one cluster at minute {}", *record.minutes_to_single_cluster)
                                  : fmt::format("censored at minute {}", record.minutes_recorded);
  fmt::print("{} controller={} robots={} seed={}: {}; clusters={} largest={}; pickups={} drops={} "
             "contacts={}; {:.2f} s wall\n",
             s.name, s.controller, s.robots.count, s.seed, outcome, record.final_clusters,
             record.final_largest_cluster, record.counters.pickups, record.counters.drops,
             record.counters.wall_contacts + record.counters.robot_contacts, wall_s);

  if (!args.out_dir.empty()) {
    RunFiles files;
    files.minutes_csv = minutes_csv(result.minutes);
    files.pucks_csv = std::move(pucks);
    pictures.add_record_files(files);
    write_run_files(staged->dir(), run_json(s, record), files);
    pictures.write(result, staged->dir());
    staged->commit(is_run_picture);
  }
  if (!args.trace_file.empty())
    write_file_atomic(args.trace_file,
                      merge_traces(network_trace_header(static_cast<int>(s.network.antibodies.size())), traces));
  return 0;
}

}  // namespace

Action add_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand("run", "Run one seeded experiment and print its summary");
  args->scenario.add_to(*cmd);
  cmd->add_flag("--check-invariants,!--no-check-invariants", args->check_invariants,
                "Check after every step that pucks are conserved, each has at most one holder, robots are inside "
                "the arena and apart, and every value is finite; a violation stops with exit 1 (default: on in "
                "Debug builds)");
  cmd->add_option("--out", args->out_dir,
                  "Write minutes.csv, pucks.csv, robots.csv, trajectory.csv, puck_events.csv, run.json, curves and "
                  "report.html into this directory")
      ->type_name("DIR");
  args->pictures.add_to(*cmd);
  add_threads_option(*cmd, args->threads);
  cmd->add_option("--pucks-every", args->pucks_every,
                  "pucks.csv: every puck at every N-th record (default 1: every minute), and always at the first and "
                  "the last; 0: those two only")
      ->type_name("N");
  cmd->add_option("--trace", args->trace_file,
                  "Write one CSV row per immune network update (time, robot, pose, antigens, winner, a_i) to FILE")
      ->type_name("FILE.csv");
  return [args] { return run(*args); };
}

}  // namespace stigmergy::cli
