// What the rank runner needs of an MPI job: messages between rank 0 and each other rank (a star: workers never
// talk to each other), a wait that sleeps until a message may have come, and word of a rank that was lost.
// mpi_job.cpp implements it over the MPI plugin and TCP lifelines; the tests over in-process queues, so that
// the protocol runs under ThreadSanitizer without MPI.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "stigmergy/mpi_job.hpp"

namespace stigmergy {

struct RankMessage {
  int from = 0;
  int tag = 0;
  std::string body;
};

class RankLink : public MpiJob {
 public:
  // Sends `body` to rank `to` (rank 0 to any, the others to rank 0 only). Throws RankLost when it cannot.
  virtual void send(int to, int tag, const std::string& body) = 0;
  // A message that has come, if any; never blocks.
  virtual std::optional<RankMessage> receive() = 0;
  // Sleeps up to `timeout_s`, less when a message comes, a rank is lost or wake() is called. Returns the ranks
  // whose lifeline broke since the last call (each once).
  virtual std::vector<int> wait(double timeout_s) = 0;
  // Ends a wait() of this process from another of its threads; async-signal-safe.
  virtual void wake() = 0;
};

// The protocol's messages (MPI tags).
enum class RankTag : int {
  kHello = 1,    // 0 -> r: the experiment's fingerprint; r -> 0: its own fingerprint
  kAsk = 2,      // r -> 0: n more runs, one for each idle worker thread (the body is n)
  kRun = 3,      // 0 -> r: run this one: "point replicate"
  kDone = 4,     // r -> 0: a finished run, its journal line; asks for one more
  kStop = 5,     // 0 -> r: take no new run, abandon the current ones; "complete" or "stopped"
  kBye = 6,      // r -> 0: stopped; nothing more comes from it
  kFailed = 7,   // r -> 0: a run failed (an invariant, say) with this message
  kSignal = 8,   // r -> 0: it was sent SIGINT or SIGTERM (a job's time limit): stop the whole job
};

}  // namespace stigmergy
