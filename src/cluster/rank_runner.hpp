// The runner of an MPI job. Rank 0 hands the runs out one at a time to whichever rank asks (a rank asks once for
// each of its idle worker threads, and again with each run it returns), so that fast and slow runs balance and
// no rank idles while runs are left; its own threads take from the same list. Rank 0 alone journals the runs
// and writes the files. A run's seed is the plan's, whoever runs it: the files are those of one machine.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cluster/rank_link.hpp"
#include "experiment/sweep_runner.hpp"

namespace stigmergy {

// Rank 0's hello to every other rank and their answers: each rank's worker threads, and what else came
// meanwhile (a rank asks for runs right after its hello), for the runner to take first.
struct Greeting {
  std::vector<int> jobs;  // by rank
  std::vector<RankMessage> early;
};

// Rank 0, before it writes anything (the journal, the progress): greets every other rank with its plan's
// fingerprint and waits for each answer, so that a rank that made another experiment (InputError) or ends on
// bad input of its own (JobEnded) stops the job before any file is touched. RankLost when a rank is lost.
Greeting greet_ranks(RankLink& link, const std::string& fingerprint);

// Rank 0's runner: `jobs` threads of its own beside the other ranks'. Throws RankLost naming the rank and its
// runs when a rank is lost, InputError when a rank made another experiment. With a greeting (greet_ranks) the
// ranks are not greeted again.
std::unique_ptr<SweepRunner> rank_runner(RankLink& link, int jobs, std::optional<Greeting> greeting = std::nullopt);

struct ServeOutcome {
  bool complete = false;  // rank 0 said the sweep is complete (rather than stopped)
  // Rank 0 said stop before this round began (finish_ranks): an experiment of rounds is over, complete or not.
  bool finished = false;
  RunnerStats stats;
};

// Any other rank: runs on `jobs` threads what rank 0 hands out, until rank 0 says stop. `context.fingerprint`
// is this rank's plan's, which rank 0 checks against its own. Throws RankLost when rank 0 is lost. An
// experiment that runs its runs in rounds (calibrate: each a call of rank 0's runner) calls it again for each
// round, until it returns `finished`.
ServeOutcome serve_runs(RankLink& link, int jobs, const RunnerContext& context);

// Rank 0 of an experiment of rounds, after its last: the other ranks' serve_runs return `finished`.
void finish_ranks(RankLink& link, bool complete);

}  // namespace stigmergy
