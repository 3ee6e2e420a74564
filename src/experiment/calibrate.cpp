// The calibration engine (issue 25): ABC-SMC (abc_smc.cpp) with the simulator as its model, on the sweep's
// runner, journal and statistics. A batch of proposals is simulated setting by setting, every particle still in
// the running at once (all of a setting's runs in one round of the runner, threads or MPI ranks): after each
// setting the targets it completes are added to each particle's distance, and a particle already beyond epsilon
// is rejected without its remaining settings (early rejection). Which runs are simulated depends on the runs'
// results alone, never on which worker ran them or when, so the results are the same bits for any --jobs, under
// MPI and after a kill and --resume.
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include <fmt/format.h>

#include "experiment/abc_smc.hpp"
#include "experiment/calibration_journal.hpp"
#include "report/calibration_results.hpp"
#include "experiment/calibration_runs.hpp"
#include "cluster/rank_runner.hpp"
#include "experiment/sweep_journal.hpp"
#include "experiment/sweep_results.hpp"
#include "experiment/sweep_runner.hpp"
#include "stigmergy/calibration.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/mpi_job.hpp"
#include "stigmergy/outputs.hpp"
#include "stigmergy/staged_output.hpp"
#include "stigmergy/sweep.hpp"
#include "stigmergy/world.hpp"

namespace stigmergy {

namespace {

constexpr int kMaxJobs = 1024;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

void check_options(const CalibrateOptions& o) {
  std::vector<Problem> problems;
  if (o.jobs < 1 || o.jobs > kMaxJobs)
    problems.push_back({"--jobs", "", fmt::format("{}", o.jobs), fmt::format("must be in [1, {}]", kMaxJobs)});
  if (o.out_dir.empty()) problems.push_back({"--out", "", "\"\"", "must name a directory"});
  if (!problems.empty()) throw InputError(problems);
}

// A run for another MPI rank, as one line: the setting, the replicate, how many minutes it runs, and the
// parameters, exactly (17 significant digits read back as the same doubles).
std::string describe_task(int setting, int replicate, int minutes, const std::vector<double>& theta) {
  std::string out = fmt::format("{} {} {}", setting, replicate, minutes);
  for (double x : theta) out += fmt::format(" {:.17g}", x);
  return out;
}

RunTask remake_task(const Calibration& c, const std::string& line) {
  std::istringstream in(line);
  int setting = -1, replicate = -1, minutes = 0;
  in >> setting >> replicate >> minutes;
  std::vector<double> theta(c.parameters.size());
  for (double& x : theta) in >> x;
  if (!in || setting < 0 || setting >= static_cast<int>(c.settings.size()) || replicate < 0 ||
      replicate >= c.replicates || minutes < 1 || minutes > c.settings[setting].max_minutes)
    throw InputError(Problem{"rank 0", "", line, "is not a run of this calibration"});
  Scenario run = calibration_scenario(c, setting, theta);
  run.measure.max_minutes = minutes;
  RunTask t;
  t.replicate = replicate;
  t.scenario = std::make_shared<const Scenario>(std::move(run));
  t.seed = common_seed(c.scenario.seed, replicate);
  return t;
}

// One proposal's evaluation under way.
struct ParticleState {
  ParticleRuns runs;          // [setting][replicate]
  std::vector<bool> counted;  // targets already in the distance
  double distance = 0.0;      // the sum of their squares so far
  bool rejected = false;      // early: beyond epsilon before its last setting
};

// The simulator as ABC-SMC's model.
class SimulatorModel final : public AbcModel {
 public:
  SimulatorModel(const CalibrateOptions& o, SweepRunner& runner, JournalPump& pump, const CalibrationJournal& journal,
                 std::string journal_path, std::string fingerprint)
      : o_(o),
        c_(o.calibration),
        runner_(runner),
        pump_(pump),
        journal_(journal),
        journal_path_(std::move(journal_path)),
        fingerprint_(std::move(fingerprint)) {
    for (std::size_t s = 0; s < c_.settings.size(); ++s) minutes_.push_back(setting_minutes(c_, static_cast<int>(s)));
    for (int r = 0; r < c_.replicates; ++r) seeds_.push_back(common_seed(c_.scenario.seed, r));
  }

  bool valid(const std::vector<double>& theta) const override {
    try {
      for (std::size_t s = 0; s < c_.settings.size(); ++s) (void)calibration_scenario(c_, static_cast<int>(s), theta);
      return true;
    } catch (const InputError&) {
      return false;  // outside the prior's support: a combination no scenario can have
    }
  }

  bool evaluate(const std::vector<AbcProposal>& batch, double epsilon, std::vector<AbcEvaluation>& out) override {
    const int settings = static_cast<int>(c_.settings.size()), replicates = c_.replicates;
    if (!batch.empty()) begin_generation(batch.front().generation, epsilon);
    std::vector<ParticleState> states(batch.size());
    for (std::size_t i = 0; i < batch.size(); ++i) {
      states[i].runs.assign(settings, std::vector<CalibrationRun>(replicates));
      states[i].counted.assign(c_.targets.size(), false);
      out[i].simulated.assign(c_.targets.size(), kNaN);
    }
    for (int s = 0; s < settings; ++s) {
      std::vector<std::size_t> alive;
      for (std::size_t i = 0; i < batch.size(); ++i)
        if (!states[i].rejected) alive.push_back(i);
      if (alive.empty()) break;
      // This setting's runs of every particle still in the running: from the journal, or to simulate, each no
      // longer than a median within epsilon needs (setting_horizon).
      const int horizon = setting_horizon(c_, s, epsilon);
      std::vector<RunTask> tasks;
      for (std::size_t a = 0; a < alive.size(); ++a) {
        const AbcProposal& p = batch[alive[a]];
        std::shared_ptr<const Scenario> scenario;
        for (int r = 0; r < replicates; ++r) {
          const auto found = journal_.runs.find({p.generation, p.index, s, r});
          if (found != journal_.runs.end()) {
            if (found->second.theta != p.theta)
              throw InputError(Problem{journal_path_, "", "",
                                       fmt::format("line {}: generation {} proposal {} was made at other parameter "
                                                   "values than this calibration proposes: delete the file or run "
                                                   "without --resume",
                                                   found->second.line, p.generation, p.index)});
            states[alive[a]].runs[s][r] = found->second.run;
            ++resumed_;
            continue;
          }
          if (!scenario) {
            Scenario run = calibration_scenario(c_, s, p.theta);
            run.measure.max_minutes = horizon;
            scenario = std::make_shared<const Scenario>(std::move(run));
          }
          tasks.push_back({static_cast<int>(a), r, scenario, seeds_[r]});
        }
      }
      if (!tasks.empty() && !run_round(batch, alive, s, tasks, states)) return false;
      for (std::size_t i : alive) {
        ParticleState& st = states[i];
        for (std::size_t k = 0; k < c_.targets.size(); ++k) {
          if (st.counted[k] || !target_ready(c_.targets[k], s + 1)) continue;
          out[i].simulated[k] = target_value(c_, c_.targets[k], st.runs);
          st.distance += target_distance(c_.targets[k], out[i].simulated[k]);
          st.counted[k] = true;
        }
        // Beyond epsilon already: the other settings cannot bring the sum of squares back below it.
        if (st.distance > epsilon && s + 1 < settings) {
          st.rejected = true;
          out[i].runs_saved = static_cast<std::int64_t>(settings - 1 - s) * replicates;
        }
      }
    }
    for (std::size_t i = 0; i < batch.size(); ++i) {
      out[i].distance = states[i].distance;
      out[i].complete = !states[i].rejected;
      for (const auto& setting : states[i].runs)
        for (const CalibrationRun& r : setting)
          if (r.done) {
            ++out[i].runs;
            out[i].cpu_s += r.cpu_s;
          }
      saved_ += out[i].runs_saved;
    }
    return true;
  }

  void set_accepted(int accepted, std::int64_t evaluated) {
    accepted_ = accepted;
    evaluated_ = evaluated;
  }
  CalibrateProgress progress() const {
    CalibrateProgress p;
    p.generation = generation_;
    p.generations = c_.generations;
    p.epsilon = epsilon_;
    p.accepted = accepted_;
    p.population = c_.population;
    p.evaluated = evaluated_;
    p.resumed_runs = resumed_;
    p.runs = resumed_ + pump_.durable_lines();
    p.elapsed_s = seconds_since(start_);
    p.generation_elapsed_s = seconds_since(generation_start_);
    // Counted as the runs finish (the journal's durable lines lag behind them), so each generation has its own.
    p.generation_computed_runs = computed_.load() - generation_computed_start_;
    p.generation_runs = p.generation_computed_runs + resumed_ - generation_resumed_start_;
    if (generation_ == 0)
      p.generation_runs_planned =
          static_cast<std::int64_t>(c_.population) * static_cast<std::int64_t>(c_.settings.size()) * c_.replicates;
    return p;
  }
  void tick() const {
    if (o_.on_progress) o_.on_progress(progress());
  }

  std::int64_t resumed() const { return resumed_; }
  std::int64_t computed() const { return computed_.load(); }
  std::int64_t saved() const { return saved_; }
  const RunnerStats& totals() const { return totals_; }

 private:
  void begin_generation(int generation, double epsilon) {
    if (generation == generation_ && started_) return;
    started_ = true;
    generation_ = generation;
    epsilon_ = epsilon;
    accepted_ = 0;
    evaluated_ = 0;
    generation_start_ = Clock::now();
    generation_computed_start_ = computed_.load();
    generation_resumed_start_ = resumed_;
  }

  // One round of the runner: `tasks` (setting s of the particles `alive`), each finished run kept in its
  // particle's slot and journalled. False when stopped part way.
  bool run_round(const std::vector<AbcProposal>& batch, const std::vector<std::size_t>& alive, int s,
                 const std::vector<RunTask>& tasks, std::vector<ParticleState>& states) {
    std::atomic<std::size_t> finished{0};
    RunnerContext ctx;
    ctx.check_invariants = o_.check_invariants;
    ctx.stop = o_.stop;
    ctx.abort = &pump_.failed();
    ctx.fingerprint = fingerprint_;
    ctx.tick_period_s = o_.progress_period_s;
    ctx.tick = [this] { tick(); };
    ctx.on_done = [&](SweepRun&& run) {
      const AbcProposal& p = batch[alive[static_cast<std::size_t>(run.point)]];
      CalibrationRun& slot = states[alive[static_cast<std::size_t>(run.point)]].runs[s][run.replicate];
      slot = compact_run(run, minutes_[s]);  // its own slot: no other thread touches it
      pump_.push([line = calibration_journal_line({p.generation, p.index, s, run.replicate}, run.seed, p.theta, slot)] {
        return line;
      });
      computed_.fetch_add(1);
      finished.fetch_add(1);
    };
    ctx.describe = [&](const RunTask& t) {
      return describe_task(s, t.replicate, t.scenario->measure.max_minutes,
                           batch[alive[static_cast<std::size_t>(t.point)]].theta);
    };
    const RunnerStats stats = runner_.run(tasks, ctx);
    totals_.simulation_s += stats.simulation_s;
    totals_.simulation_cpu_s += stats.simulation_cpu_s;
    totals_.workers = stats.workers;
    if (totals_.runs_by_rank.size() < stats.runs_by_rank.size()) totals_.runs_by_rank.resize(stats.runs_by_rank.size(), 0);
    for (std::size_t r = 0; r < stats.runs_by_rank.size(); ++r) totals_.runs_by_rank[r] += stats.runs_by_rank[r];
    if (!stats.stopped_by.empty()) totals_.stopped_by = stats.stopped_by;
    return finished.load() == tasks.size();
  }

  const CalibrateOptions& o_;
  const Calibration& c_;
  SweepRunner& runner_;
  JournalPump& pump_;
  const CalibrationJournal& journal_;
  std::string journal_path_;
  std::string fingerprint_;  // what every MPI rank must have made of the calibration file
  std::vector<std::vector<int>> minutes_;
  std::vector<std::uint64_t> seeds_;
  std::int64_t resumed_ = 0, saved_ = 0;
  std::atomic<std::int64_t> computed_{0};
  RunnerStats totals_;
  bool started_ = false;
  int generation_ = 0, accepted_ = 0;
  std::int64_t evaluated_ = 0;
  std::int64_t generation_resumed_start_ = 0, generation_computed_start_ = 0;  // the runs when the generation began
  double epsilon_ = 0.0;
  Clock::time_point start_ = Clock::now(), generation_start_ = Clock::now();
};

// Every rank but 0: the runs rank 0 hands out, round after round, until it finishes the ranks.
CalibrateOutcome serve_calibration(const CalibrateOptions& o, RankLink& link) {
  CalibrateOutcome outcome;
  outcome.rank = link.rank();
  outcome.ranks = link.size();
  RunnerContext ctx;
  ctx.check_invariants = o.check_invariants;
  ctx.stop = o.stop;
  ctx.fingerprint = calibration_fingerprint(o.calibration);
  ctx.remake = [&](const std::string& line) { return remake_task(o.calibration, line); };
  const Clock::time_point start = Clock::now();
  for (;;) {
    const ServeOutcome served = serve_runs(link, o.jobs, ctx);
    outcome.computed_runs += served.stats.runs_by_rank.empty() ? 0 : served.stats.runs_by_rank[0];
    outcome.simulation_s += served.stats.simulation_s;
    outcome.simulation_cpu_s += served.stats.simulation_cpu_s;
    if (served.finished || !served.complete) {
      outcome.complete = served.finished && served.complete;
      break;
    }
  }
  outcome.wall_s = seconds_since(start);
  return outcome;
}

}  // namespace

CalibrateOutcome calibrate(const CalibrateOptions& o) {
  check_options(o);
  const Calibration& c = o.calibration;
  RankLink* link = nullptr;
  if (o.mpi) {
    link = dynamic_cast<RankLink*>(o.mpi);
    if (!link) throw std::logic_error("CalibrateOptions::mpi is not a job that join_mpi_job made");
    if (link->rank() != 0) return serve_calibration(o, *link);
  }
  auto note = [&](const std::string& text) {
    if (o.on_note) o.on_note(text);
  };

  prepare_output_dir(o.out_dir);
  const std::string journal_path = (std::filesystem::path(o.out_dir) / kSweepJournal).string();
  CalibrationJournal journal;
  if (o.resume && std::filesystem::exists(journal_path)) {
    journal = read_calibration_journal(journal_path, c, "--resume");
    if (journal.has_header)
      note(fmt::format("resuming: {} runs found in {}{}{}", journal.runs.size(), journal_path,
                       journal.torn_tail ? "; a torn last line was discarded" : "",
                       journal.ignored ? fmt::format("; {} duplicate lines ignored", journal.ignored) : ""));
    else
      note(fmt::format("resuming: {} holds no complete header; starting afresh", journal_path));
  } else if (o.resume) {
    note(fmt::format("resuming: no journal in {}; starting afresh", o.out_dir));
  }
  JournalWriter writer(journal_path, journal.has_header ? journal.valid_bytes : 0);
  if (!journal.has_header) writer.append(calibration_journal_header(c));

  CalibrateOutcome outcome;
  outcome.jobs = o.jobs;
  if (link) {
    outcome.rank = link->rank();
    outcome.ranks = link->size();
  }
  const std::unique_ptr<SweepRunner> runner = link ? rank_runner(*link, o.jobs) : thread_runner(o.jobs);
  const Clock::time_point start = Clock::now();
  JournalPump pump(writer);
  SimulatorModel model(o, *runner, pump, journal, journal_path, calibration_fingerprint(c));
  AbcOptions abc;
  abc.priors = calibration_priors(c);
  abc.population = c.population;
  abc.generations = c.generations;
  abc.quantile = c.quantile;
  abc.min_acceptance = c.min_acceptance;
  abc.seed = c.scenario.seed;
  abc.on_progress = [&](const AbcProgress& p) {
    model.set_accepted(p.accepted, p.evaluated);
    model.tick();
  };
  AbcResult result;
  try {
    result = abc_smc(abc, model);
  } catch (const RankLost& lost) {
    try {
      pump.close();
    } catch (...) {
    }
    throw RankLost(fmt::format("{}; {} runs are kept in {}: the same command with --resume goes on", lost.what(),
                               model.resumed() + pump.durable_lines(), journal_path));
  } catch (const std::runtime_error& e) {
    try {
      pump.close();  // keep what finished; a journal failure of its own is secondary
    } catch (...) {
    }
    if (dynamic_cast<const InputError*>(&e)) throw;
    // The sampler found no valid parameters (a support all but empty): the file's ranges are at fault.
    if (std::string(e.what()).find("in a row") != std::string::npos)
      throw InputError(Problem{c.source, "parameter", "", std::string(e.what()) +
                                                            ": the parameters' ranges together allow (almost) no "
                                                            "valid scenario at some setting"});
    throw;
  } catch (...) {
    try {
      pump.close();
    } catch (...) {
    }
    throw;
  }
  pump.close();  // every finished run durable, or the journal's failure (a full disk) thrown
  outcome.wall_s = seconds_since(start);
  outcome.resumed_runs = model.resumed();
  outcome.computed_runs = model.computed();
  outcome.runs = outcome.resumed_runs + outcome.computed_runs;
  outcome.runs_saved = model.saved();
  outcome.simulation_s = model.totals().simulation_s;
  outcome.simulation_cpu_s = model.totals().simulation_cpu_s;
  outcome.runs_by_rank = model.totals().runs_by_rank;
  outcome.stopped_by = model.totals().stopped_by;
  if (link) outcome.jobs = std::max(o.jobs, model.totals().workers);
  outcome.stop_reason = result.stop_reason;
  outcome.posterior = result.posterior;
  for (const AbcGeneration& g : result.generations) outcome.generations += g.complete ? 1 : 0;
  model.tick();
  if (result.stopped) return outcome;  // the workers were told by the runner
  if (link) finish_ranks(*link, true);
  if (result.posterior < 0)
    throw std::runtime_error("no generation of the calibration completed (generation 0 draws from the prior and "
                             "accepts every proposal whose distance is defined)");

  // All result files (and the figures, through on_files) are staged and moved into place together.
  const CalibrationFiles files = make_calibration_files(c, result);
  {
    namespace fs = std::filesystem;
    StagedOutput staged(o.out_dir);
    const fs::path dir(staged.dir());
    auto write = [&](const char* name, const std::string& text) { write_file_atomic((dir / name).string(), text); };
    write("particles.csv", files.particles_csv);
    write("generations.csv", files.generations_csv);
    write("posterior.csv", files.posterior_csv);
    write("posterior_summary.csv", files.posterior_summary_csv);
    write("targets.csv", files.targets_csv);
    write("calibrated.toml", files.calibrated_toml);
    if (!files.calibrated_network_toml.empty()) write(kCalibratedNetworkFile, files.calibrated_network_toml);
    if (o.on_files) draw_with_journal(staged.dir(), journal_path, o.on_files);  // the report reads its header
    staged.commit([](const std::string& name) { return name == kCalibratedNetworkFile; });
  }
  outcome.complete = true;
  return outcome;
}

}  // namespace stigmergy
