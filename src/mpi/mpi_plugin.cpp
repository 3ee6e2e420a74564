// The MPI plugin: each function of StigmergyMpiPlugin is one MPI call on MPI_COMM_WORLD. The only file of
// stigmergy that includes mpi.h (STYLE: MPI behind the runner's interface; the core never includes it).
// MPI's C interface only: a C++ file would otherwise get Open MPI's deprecated C++ bindings, whose symbols live
// in libmpi_cxx, which the plugin does not link (dlopen then fails on MPI::Datatype::Free).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <cstdio>
#include <cstring>

#include "cluster/mpi_plugin_abi.hpp"

namespace {

void copy_text(const char* from, char* to, std::size_t size) {
  if (size == 0) return;
  std::snprintf(to, size, "%s", from);
}

void error_text(int code, char* text, std::size_t size) {
  char buffer[MPI_MAX_ERROR_STRING];
  int length = 0;
  if (MPI_Error_string(code, buffer, &length) != MPI_SUCCESS) std::snprintf(buffer, sizeof buffer, "MPI error %d", code);
  copy_text(buffer, text, size);
}

int init(int* rank, int* size, char* error, std::size_t error_size) {
  int provided = 0;
  int code = MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  if (code != MPI_SUCCESS) {
    error_text(code, error, error_size);
    return code;
  }
  // Errors come back as codes, so that a failure is reported with the rank and run, not as MPI's abort.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  if (provided < MPI_THREAD_FUNNELED) {
    copy_text("the MPI library does not provide MPI_THREAD_FUNNELED (worker threads beside MPI calls)", error, error_size);
    return MPI_ERR_OTHER;
  }
  MPI_Comm_rank(MPI_COMM_WORLD, rank);
  MPI_Comm_size(MPI_COMM_WORLD, size);
  return 0;
}

int send(int to, int tag, const char* data, std::size_t size) {
  return MPI_Send(data, static_cast<int>(size), MPI_BYTE, to, tag, MPI_COMM_WORLD);
}

int probe(int* from, int* tag, std::size_t* size) {
  int flag = 0;
  MPI_Status status;
  const int code = MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
  if (code != MPI_SUCCESS) return -code;
  if (!flag) return 0;
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  *from = status.MPI_SOURCE;
  *tag = status.MPI_TAG;
  *size = static_cast<std::size_t>(count);
  return 1;
}

int receive(int from, int tag, char* data, std::size_t size) {
  return MPI_Recv(data, static_cast<int>(size), MPI_BYTE, from, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
}

void abort_job(int status) { MPI_Abort(MPI_COMM_WORLD, status); }

void finalize() { MPI_Finalize(); }

const char* library() {
  static char version[MPI_MAX_LIBRARY_VERSION_STRING] = {0};
  int length = 0;
  if (version[0] == 0) MPI_Get_library_version(version, &length);
  return version;
}

const StigmergyMpiPlugin kPlugin{kStigmergyMpiAbi, init, send, probe, receive, abort_job, finalize, library, error_text};

}  // namespace

extern "C" __attribute__((visibility("default"))) const StigmergyMpiPlugin* stigmergy_mpi_plugin() { return &kPlugin; }
