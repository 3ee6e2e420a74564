// This process as one rank of an MPI job (started by mpirun or srun), for `sweep` and `reproduce` across
// machines. The core library never includes mpi.h and links no MPI: the few MPI calls live in a plugin,
// stigmergy_mpi.so beside the binary, loaded only when the environment says an MPI launcher started the
// process, so that run, bench, the tests and a sweep on one machine never load or start MPI.
#pragma once

#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace stigmergy {

struct MpiLaunch {
  bool launched = false;  // an MPI launcher started this process
  int rank = -1;          // as the environment gives it; -1 when it does not
  int size = 0;           // likewise; 0 when it does not
  std::string variable;   // the variable that said so, for messages (e.g. OMPI_COMM_WORLD_SIZE)
};

// From the environment alone (Open MPI's mpirun, PMIx as under srun --mpi=pmix, PMI-1/2): nothing is loaded.
MpiLaunch detect_mpi_launch();

// One rank of the job: MPI initialised, and a lifeline to rank 0 (a TCP connection beside MPI, whose end tells
// at once that the process at the other end died, which MPI cannot; see docs/cluster.md).
class MpiJob {
 public:
  virtual ~MpiJob() = default;  // MPI_Finalize, unless the job was aborted
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // "rank 2 (pid 1234 on node07)".
  virtual std::string describe(int rank) const = 0;
  // Ends every rank of the job at once (MPI_Abort) with this exit status.
  [[noreturn]] virtual void abort(int status) = 0;
  // Ends the job on bad input without MPI_Abort (whose banner, and Open MPI's errors as the ranks are killed,
  // would follow the one line): the ranks agree through rank 0 (each tells it, rank 0 tells each), rank 0
  // prints the lines once (a rank's own when they differ, named), and every rank calls MPI_Finalize and exits
  // with `status`. `lines` are this rank's problems, or none when it ends because another rank did (JobEnded).
  [[noreturn]] virtual void end(int status, const std::vector<std::string>& lines) {
    (void)lines;
    abort(status);
    std::_Exit(status);  // not reached: abort does not return
  }
};

// This rank stops because another rank of the job met bad input (rank 0's word to a worker, or a worker's to
// rank 0): the command line ends it with MpiJob::end, printing nothing of its own.
class JobEnded : public std::runtime_error {
 public:
  explicit JobEnded(int status) : std::runtime_error("the job ends on another rank's bad input"), status_(status) {}
  int status() const { return status_; }

 private:
  int status_;
};

// Loads the plugin (STIGMERGY_MPI_PLUGIN, else stigmergy_mpi.so beside the executable), initialises MPI and
// connects every rank to rank 0. A plugin that cannot be loaded, MPI failing, or a rank that cannot reach rank 0
// within the time allowed is an InputError (on each rank).
std::unique_ptr<MpiJob> join_mpi_job(const MpiLaunch& launch);

// A rank died, or its connection to rank 0 broke, part way through an MPI sweep: the message names the rank
// and its runs. The journal is whole; the sweep finishes with --resume.
class RankLost : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace stigmergy
