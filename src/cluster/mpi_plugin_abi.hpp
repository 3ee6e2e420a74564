// The C interface of the MPI plugin (stigmergy_mpi.so, built from src/mpi/mpi_plugin.cpp): the only code that
// includes mpi.h and links libmpi. The binary loads it with dlopen only when an MPI launcher started the
// process (mpi_job.cpp), so that run, bench, the tests and a sweep on one machine never load MPI, and the
// binary starts on a machine without it. Plain C types, so that nothing of MPI crosses the boundary.
#pragma once

#include <cstddef>

extern "C" {

struct StigmergyMpiPlugin {
  int abi_version;  // kStigmergyMpiAbi
  // MPI_Init_thread (MPI_THREAD_FUNNELED: MPI is called from the thread that joined only), errors returned
  // rather than fatal. 0, or an MPI error code with its text in `error`.
  int (*init)(int* rank, int* size, char* error, std::size_t error_size);
  // A blocking MPI_Send of bytes to rank `to` with `tag`; 0 or an MPI error code.
  int (*send)(int to, int tag, const char* data, std::size_t size);
  // MPI_Iprobe for any message: 1 with its source, tag and size when one waits, 0 when none, < 0 on error.
  int (*probe)(int* from, int* tag, std::size_t* size);
  // MPI_Recv of the message that probe found; 0 or an MPI error code.
  int (*receive)(int from, int tag, char* data, std::size_t size);
  // MPI_Abort on MPI_COMM_WORLD: ends every rank of the job.
  void (*abort)(int status);
  // MPI_Finalize.
  void (*finalize)();
  // MPI_Get_library_version, for messages.
  const char* (*library)();
  // The text of an MPI error code.
  void (*error_text)(int code, char* text, std::size_t size);
};

// The plugin's one exported symbol.
const StigmergyMpiPlugin* stigmergy_mpi_plugin();
}

inline constexpr int kStigmergyMpiAbi = 1;
inline constexpr const char* kStigmergyMpiEntry = "stigmergy_mpi_plugin";
