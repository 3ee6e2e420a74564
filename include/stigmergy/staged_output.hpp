// All of one command's output files, written first into a hidden staging directory inside the output
// directory and moved into place together once every one is written. A failure part way (a full disk, a
// file that cannot be written) or a kill leaves the output directory as it was: no new file beside old ones,
// no old file replaced, nothing half written.
#pragma once

#include <functional>
#include <string>

namespace stigmergy {

class StagedOutput {
 public:
  // Prepares `out_dir` (prepare_output_dir: created if missing, checked writable) and an empty staging
  // directory in it. Staging directories left by killed processes are removed first.
  explicit StagedOutput(std::string out_dir);
  // Without commit(): removes the staging directory, and `out_dir` too if this created it and it is empty.
  ~StagedOutput();
  StagedOutput(const StagedOutput&) = delete;
  StagedOutput& operator=(const StagedOutput&) = delete;

  // Where the command writes its files.
  const std::string& dir() const { return staging_dir_; }
  const std::string& out_dir() const { return out_dir_; }

  // Moves every file of the staging directory into the output directory (renames within one file system),
  // then removes the output directory's files that `obsolete` names and that were not staged again (e.g.
  // snapshots of an earlier run), then the staging directory. Between the first and the last rename a kill
  // leaves some files new and some old: the window is a few renames long.
  void commit(const std::function<bool(const std::string& name)>& obsolete = {});

 private:
  std::string out_dir_;
  std::string staging_dir_;
  bool created_out_dir_ = false;
  bool committed_ = false;
};

// The staging directories' name prefix (followed by host, process id and a counter).
inline constexpr const char* kStagingPrefix = ".stigmergy-staging-";
// This host's name as staging directory names spell it: letters, digits and '-' kept, the rest '_'.
std::string staging_host_name();

}  // namespace stigmergy
