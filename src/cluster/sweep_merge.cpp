// stigmergy merge: the shards of a job array (sweep --shard K/N) checked against each other and the experiment,
// then the whole sweep's result files written from their runs, byte-identical to the sweep on one machine.
#include <algorithm>
#include <filesystem>
#include <map>

#include <fmt/format.h>

#include "experiment/sweep_journal.hpp"
#include "experiment/sweep_plan.hpp"
#include "experiment/sweep_results.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/outputs.hpp"
#include "stigmergy/sweep.hpp"

namespace stigmergy {

namespace {

namespace fs = std::filesystem;

std::string journal_of(const std::string& dir) { return (fs::path(dir) / kSweepJournal).string(); }

// The shard's journal, read; a problem (and nothing) when `dir` holds none.
std::optional<JournalContents> read_shard(const std::string& dir, std::vector<Problem>& problems) {
  const std::string path = journal_of(dir);
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    problems.push_back({dir, "", "", fmt::format("holds no journal ({}): not a shard of a sweep", kSweepJournal)});
    return std::nullopt;
  }
  JournalContents c;
  try {
    c = read_journal(path);
  } catch (const InputError& e) {
    for (const Problem& p : e.problems()) problems.push_back(p);
    return std::nullopt;
  }
  if (!c.header) {
    problems.push_back({path, "", "", "holds no complete header: the shard never started; run it"});
    return std::nullopt;
  }
  if (c.header->shards == 0) {
    problems.push_back({dir, "", "", "holds a whole sweep, not a shard (shards are run with sweep --shard K/N)"});
    return std::nullopt;
  }
  return c;
}

std::string describe(const JournalHeader& h) {
  return fmt::format("\"{}\", fingerprint {}, {} points x {} replicates, seed {}, max-minutes {}", h.experiment,
                     h.fingerprint, h.points, h.replicates, h.seed, h.max_minutes);
}

}  // namespace

std::string shard_recipe(const std::string& dir) {
  std::vector<Problem> problems;
  const std::optional<JournalContents> c = read_shard(dir, problems);
  if (!c) throw InputError(problems);
  if (c->header->recipe.empty())
    throw InputError(Problem{journal_of(dir), "", "", "has no recipe to rebuild its experiment from"});
  return c->header->recipe;
}

SweepOutcome merge_shards(const MergeOptions& o) {
  const Experiment& e = o.experiment;
  if (o.shard_dirs.empty()) throw InputError(Problem{"merge", "", "", "needs the directories of the shards"});
  if (o.out_dir.empty()) throw InputError(Problem{"--out", "", "\"\"", "must name a directory"});
  const SweepPlan plan = make_plan(e);
  const JournalHeader expected = journal_header(e, plan, Shard{}, "");

  std::vector<Problem> problems;
  std::error_code ec;
  const fs::path out = fs::weakly_canonical(o.out_dir, ec);
  struct Given {
    std::string dir;
    JournalContents journal;
  };
  std::vector<Given> shards;
  int count = 0;            // N, of the first shard that has one
  std::string count_dir;    // where it came from
  for (const std::string& dir : o.shard_dirs) {
    if (!ec && fs::weakly_canonical(dir, ec) == out)
      problems.push_back({"--out", "", o.out_dir, fmt::format("is the shard {} itself: merge into another directory", dir)});
    std::optional<JournalContents> c = read_shard(dir, problems);
    if (!c) continue;
    const JournalHeader& h = *c->header;
    JournalHeader whole = h;
    whole.shard = whole.shards = 0;
    if (!same_sweep(whole, expected)) {
      problems.push_back({dir, "", "",
                          fmt::format("is a shard of another experiment ({}) than the first shard's ({})", describe(h),
                                      describe(expected))});
      continue;
    }
    if (count == 0) {
      count = h.shards;
      count_dir = dir;
    } else if (h.shards != count) {
      problems.push_back({dir, "", "",
                          fmt::format("is shard {}/{}, but {} is one of {} shards: the shards of one sweep share N",
                                      h.shard, h.shards, count_dir, count)});
      continue;
    }
    shards.push_back({dir, std::move(*c)});
  }

  // Each shard once, none missing.
  std::map<int, std::vector<std::string>> by_index;
  for (const Given& g : shards) by_index[g.journal.header->shard].push_back(g.dir);
  for (const auto& [k, dirs] : by_index)
    if (dirs.size() > 1)
      problems.push_back({"merge", "", "",
                          fmt::format("shard {}/{} is given {} times: {}", k, count, dirs.size(), fmt::join(dirs, ", "))});
  std::vector<std::string> missing;
  for (int k = 1; k <= count; ++k)
    if (!by_index.contains(k)) missing.push_back(fmt::format("{}/{}", k, count));
  if (!missing.empty())
    problems.push_back({"merge", "", "",
                        fmt::format("{} {} {} missing: every shard of the sweep must be given",
                                    missing.size() == 1 ? "shard" : "shards", fmt::join(missing, ", "),
                                    missing.size() == 1 ? "is" : "are")});

  // Every run of each shard present once, each in its shard and of this design.
  SweepRuns runs(plan.points, std::vector<SweepRun>(plan.replicates));
  std::vector<std::vector<bool>> done(plan.points, std::vector<bool>(plan.replicates, false));
  for (Given& g : shards) {
    const Shard shard{g.journal.header->shard, g.journal.header->shards};
    if (by_index[shard.index].size() > 1) continue;  // named above; its runs would overlap
    int mine = 0, foreign = 0;
    for (SweepRun& r : g.journal.runs) {
      if (r.point < 0 || r.point >= plan.points || r.replicate < 0 || r.replicate >= plan.replicates ||
          r.seed != plan.seeds[r.point][r.replicate] || !in_shard(plan, shard, r.point, r.replicate) ||
          r.clusters.size() > static_cast<std::size_t>(e.scenario.measure.max_minutes) + 1) {
        ++foreign;
        continue;
      }
      if (done[r.point][r.replicate]) continue;  // journalled twice within the shard: resume ignores it too
      done[r.point][r.replicate] = true;
      runs[r.point][r.replicate] = std::move(r);
      ++mine;
    }
    const int share = static_cast<int>(shard_tasks(plan, shard, std::vector<std::vector<bool>>(
                                                                     plan.points, std::vector<bool>(plan.replicates, false)))
                                            .size());
    if (foreign > 0)
      problems.push_back({journal_of(g.dir), "", "",
                          fmt::format("holds {} runs that are not of shard {} of this design", foreign, to_string(shard))});
    if (mine < share)
      problems.push_back({g.dir, "", "",
                          fmt::format("shard {} is incomplete: {} of its {} runs; rerun it with the same options (it "
                                      "resumes where it stopped)",
                                      to_string(shard), mine, share)});
  }
  if (!problems.empty()) throw InputError(problems);

  // A journal of the whole sweep, in the sweep's order, so that out_dir is as any finished sweep's directory.
  std::string journal = journal_header_line(expected);
  for (int r = 0; r < plan.replicates; ++r)
    for (int p = 0; p < plan.points; ++p) journal += journal_run_line(runs[p][r]);
  write_result_files(e, plan, runs, o.out_dir, ResultJournal{"", &journal}, o.on_files);

  SweepOutcome outcome;
  outcome.complete = true;
  outcome.points = plan.points;
  outcome.total_runs = outcome.resumed_runs = plan.total_runs();
  outcome.shard = Shard{0, count};
  for (const auto& point : runs)
    for (const SweepRun& r : point) {
      outcome.simulation_s += r.wall_s;
      outcome.simulation_cpu_s += r.cpu_s;
    }
  return outcome;
}

}  // namespace stigmergy
