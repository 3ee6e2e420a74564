#include "stigmergy/staged_output.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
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

// Staging directories are named PREFIX<host>-<pid>-<n>: unique per StagedOutput, and the host tells a
// directory shared between machines (NFS, a container volume) where a pid means nothing.
std::atomic<unsigned> g_instances{0};

// A staging directory of this host whose process is gone: left by a kill, safe to remove. One of another
// host, or of a live process (this one included), is left alone.
bool is_orphan(const std::string& name, const std::string& host) {
  const std::string prefix = std::string(kStagingPrefix) + host + "-";
  if (name.rfind(prefix, 0) != 0) return false;
  const std::string rest = name.substr(prefix.size());
  const std::size_t dash = rest.find('-');
  const std::string digits = rest.substr(0, dash);
  if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) return false;
  const pid_t pid = static_cast<pid_t>(std::stol(digits));
  return pid != ::getpid() && ::kill(pid, 0) != 0 && errno == ESRCH;
}

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw InputError(Problem{where, "", "", what});
}

}  // namespace

std::string staging_host_name() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "host";
  std::string out(name);
  for (char& c : out)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-') c = '_';
  return out.empty() ? "host" : out;
}

StagedOutput::StagedOutput(std::string out_dir) : out_dir_(std::move(out_dir)) {
  created_out_dir_ = prepare_output_dir(out_dir_);
  const std::string host = staging_host_name();
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(out_dir_, ec))
    if (is_orphan(e.path().filename().string(), host)) fs::remove_all(e.path(), ec);
  staging_dir_ = (fs::path(out_dir_) / fmt::format("{}{}-{}-{}", kStagingPrefix, host, ::getpid(), g_instances++)).string();
  if (!fs::create_directory(staging_dir_, ec) || ec) {
    const std::string why = ec ? ec.message() : "it exists already";
    std::error_code ignored;
    if (created_out_dir_) fs::remove(out_dir_, ignored);
    throw InputError(Problem{"--out", "", out_dir_, fmt::format("cannot create {}: {}", staging_dir_, why)});
  }
}

StagedOutput::~StagedOutput() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_dir_, ec);
  if (created_out_dir_) fs::remove(out_dir_, ec);  // only if empty
}

void StagedOutput::commit(const std::function<bool(const std::string& name)>& obsolete) {
  std::error_code ec;
  std::set<std::string> staged;
  for (fs::directory_iterator it(staging_dir_, ec), end; !ec && it != end; it.increment(ec))
    staged.insert(it->path().filename().string());
  if (ec) fail(staging_dir_, fmt::format("cannot be listed: {}", ec.message()));
  // New files first, then the obsolete old ones: a failure or a kill in between leaves every new file and
  // no more than the old pictures of an earlier run, never a mix of the data files.
  for (const std::string& name : staged) {
    fs::rename(fs::path(staging_dir_) / name, fs::path(out_dir_) / name, ec);
    if (ec) fail((fs::path(out_dir_) / name).string(), fmt::format("cannot be moved into place: {}", ec.message()));
  }
  committed_ = true;
  if (obsolete) {
    for (fs::directory_iterator it(out_dir_, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string name = it->path().filename().string();
      std::error_code ignored;
      if (it->is_regular_file(ignored) && obsolete(name) && !staged.contains(name)) fs::remove(it->path(), ignored);
    }
    if (ec) fail(out_dir_, fmt::format("cannot be listed: {}", ec.message()));
  }
  fs::remove(staging_dir_, ec);
}

}  // namespace stigmergy
