#include "stigmergy/staged_output.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <set>
#include <string_view>

#include <fmt/format.h>

#include "stigmergy/error.hpp"
#include "stigmergy/outputs.hpp"

namespace stigmergy {

namespace fs = std::filesystem;

namespace {

// A staging directory whose process is gone: left by a kill, safe to remove.
bool is_orphan(const std::string& name) {
  const std::string_view prefix(kStagingPrefix);
  if (name.rfind(prefix, 0) != 0) return false;
  const std::string digits = name.substr(prefix.size());
  if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) return false;
  const pid_t pid = static_cast<pid_t>(std::stol(digits));
  return pid != ::getpid() && ::kill(pid, 0) != 0 && errno == ESRCH;
}

}  // namespace

StagedOutput::StagedOutput(std::string out_dir) : out_dir_(std::move(out_dir)) {
  created_out_dir_ = prepare_output_dir(out_dir_);
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(out_dir_, ec))
    if (is_orphan(e.path().filename().string())) fs::remove_all(e.path(), ec);
  staging_dir_ = (fs::path(out_dir_) / fmt::format("{}{}", kStagingPrefix, ::getpid())).string();
  fs::remove_all(staging_dir_, ec);
  if (!fs::create_directory(staging_dir_, ec) || ec)
    throw InputError(Problem{"--out", "", out_dir_, fmt::format("cannot create {}: {}", staging_dir_, ec.message())});
}

StagedOutput::~StagedOutput() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_dir_, ec);
  if (created_out_dir_) fs::remove(out_dir_, ec);  // only if empty
}

void StagedOutput::commit(const std::function<bool(const std::string& name)>& obsolete) {
  std::set<std::string> staged;
  for (const fs::directory_entry& e : fs::directory_iterator(staging_dir_)) staged.insert(e.path().filename().string());
  if (obsolete) {
    for (const fs::directory_entry& e : fs::directory_iterator(out_dir_)) {
      const std::string name = e.path().filename().string();
      if (e.is_regular_file() && obsolete(name) && !staged.contains(name)) fs::remove(e.path());
    }
  }
  for (const std::string& name : staged) {
    std::error_code ec;
    fs::rename(fs::path(staging_dir_) / name, fs::path(out_dir_) / name, ec);
    if (ec)
      throw InputError(Problem{(fs::path(out_dir_) / name).string(), "", "",
                               fmt::format("cannot be moved into place: {}", ec.message())});
  }
  fs::remove(staging_dir_);
  committed_ = true;
}

}  // namespace stigmergy
