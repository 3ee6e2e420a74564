// gnuplot, run as a subprocess on the CSV files we write; each figure's script is kept beside it.
#include "render/gnuplot.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

#include "stigmergy/error.hpp"
#include "stigmergy/outputs.hpp"
#include "stigmergy/render.hpp"

namespace stigmergy {

namespace fs = std::filesystem;

namespace {

constexpr const char* kGnuplotPackage = "gnuplot-nox";

std::string find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/local/bin:/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t colon = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = dirs.substr(start, colon - start);
    const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/" + name;
    if (::access(candidate.c_str(), X_OK) == 0 && !fs::is_directory(candidate)) return candidate;
    start = colon + 1;
  }
  return {};
}

std::string gnuplot_path() {
  const std::string path = find_on_path("gnuplot");
  if (path.empty())
    throw InputError(Problem{"gnuplot", "", "not found on PATH",
                             fmt::format("the figures are drawn by gnuplot: install the Debian package {} "
                                         "(apt-get install {}, or scripts/install-deps.sh)",
                                         kGnuplotPackage, kGnuplotPackage)});
  return path;
}

// Runs `gnuplot SCRIPT` with DIR as its working directory (the script's paths are relative to it). A failure
// of a script we wrote, on data we wrote, is our fault: an internal error with gnuplot's message.
}  // namespace

void require_gnuplot() { (void)gnuplot_path(); }

void run_gnuplot(const std::string& dir, const std::string& script) {
  const std::string gnuplot = gnuplot_path();
  int err[2];
  if (::pipe(err) != 0) throw std::runtime_error(fmt::format("pipe: {}", std::strerror(errno)));
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(fmt::format("fork: {}", std::strerror(errno)));
  if (pid == 0) {
    ::close(err[0]);
    ::dup2(err[1], STDERR_FILENO);
    const int null = ::open("/dev/null", O_RDWR);
    if (null >= 0) {
      ::dup2(null, STDIN_FILENO);
      ::dup2(null, STDOUT_FILENO);
    }
    if (::chdir(dir.c_str()) != 0) ::_exit(126);
    const char* argv[] = {"gnuplot", script.c_str(), nullptr};
    ::execv(gnuplot.c_str(), const_cast<char* const*>(argv));
    ::_exit(127);
  }
  ::close(err[1]);
  std::string message;
  char buffer[4096];
  for (;;) {
    const ssize_t got = ::read(err[0], buffer, sizeof buffer);
    if (got > 0)
      message.append(buffer, static_cast<std::size_t>(got));
    else if (got == 0 || errno != EINTR)
      break;
  }
  ::close(err[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(fmt::format("gnuplot {} in {} failed (status {}): {}", script, dir,
                                         WIFEXITED(status) ? WEXITSTATUS(status) : -1, message));
}

std::string gp_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '\n') {  // a line break in a title: gnuplot's escape in a double-quoted string
      out += "\\n";
      continue;
    }
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// The terminals, shared by every script: one loop draws the PNG and the SVG from the same commands.
std::string terminal_loop_head(const std::string& name, int width, int height) {
  return fmt::format(
      "do for [format in \"png svg\"] {{\n"
      "  if (format eq \"png\") {{\n"
      "    set terminal pngcairo size {0},{1} enhanced font \"DejaVu Sans,12\" linewidth 1.2\n"
      "  }} else {{\n"
      "    set terminal svg size {0},{1} enhanced font \"DejaVu Sans,12\" linewidth 1.2 background rgb \"white\"\n"
      "  }}\n"
      "  set output \"{2}.\" . format\n",
      width, height, name);
}

const char* const kCommonStyle =
    "set datafile separator comma\n"
    "set encoding utf8\n"
    "set border 3 lw 1.2\n"
    "set tics nomirror out scale 0.6\n"
    "set grid xtics ytics lc rgb \"#e4e4e4\" lw 1 dt 1\n"
    "set key noopaque samplen 2.5 spacing 1.15\n"
    "set xlabel \"time (min)\"\n";

void write_script(const std::filesystem::path& path, const std::string& text) { write_file_atomic(path.string(), text); }


}  // namespace stigmergy
