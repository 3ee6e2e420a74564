#include "cli.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <thread>
#include <fstream>
#include <sstream>

namespace stigmergy::testing {

namespace fs = std::filesystem;

namespace {
std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}
}  // namespace

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::map<std::string, std::string> tree(const std::filesystem::path& root) {
  std::map<std::string, std::string> out;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(root)) {
    const std::string name = fs::relative(e.path(), root).string();
    if (name == "cli.stdout" || name == "cli.stderr") continue;
    out[name] = e.is_directory() ? std::string("<dir>") : read_file(e.path());
  }
  return out;
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void write_file(const std::filesystem::path& path, const std::string& content) {
  std::ofstream(path, std::ios::binary) << content;
}

CliResult run_cli(const std::vector<std::string>& args, const std::filesystem::path& scratch,
                  const std::string& prefix) {
  const std::filesystem::path out = scratch / "cli.stdout", err = scratch / "cli.stderr";
  std::string command = prefix.empty() ? std::string() : prefix + " ";
  command += shell_quote(STIGMERGY_BINARY);
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on `" >" + std::string`.
  for (const std::string& a : args) {
    command += ' ';
    command += shell_quote(a);
  }
  command += " >";
  command += shell_quote(out.string());
  command += " 2>";
  command += shell_quote(err.string());
  const int raw = std::system(command.c_str());
  CliResult r;
  r.status = raw != -1 && WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = read_file(out);
  r.err = read_file(err);
  return r;
}

void CliTest::SetUp() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(info->test_suite_name()) + "-" + info->name();
  for (char& c : name)
    if (c == '/') c = '-';  // parameterised test names
  scratch_ = std::filesystem::temp_directory_path() / ("stigmergy-test-" + std::to_string(::getpid()) + "-" + name);
  std::filesystem::remove_all(scratch_);
  std::filesystem::create_directories(scratch_);
}

void CliTest::TearDown() {
  std::error_code ec;
  std::filesystem::remove_all(scratch_, ec);
}

int count_lines(const fs::path& p) {
  const std::string text = read_file(p);
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

// Starts the binary with stdout and stderr to files; returns its pid.
int spawn(const std::vector<std::string>& args, const fs::path& out, const fs::path& err) {
  std::vector<std::string> all{STIGMERGY_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string out_path = out.string(), err_path = err.string();  // no allocation after fork
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int o = ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(o, 1);
    ::dup2(e, 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

// The exit status, or 128 + the signal that killed it (the shell's convention).
int wait_for(int pid) {
  int raw = 0;
  ::waitpid(pid, &raw, 0);
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
}

// Waits until the journal holds at least `lines` lines, or the child has ended; false if it ended first.
bool wait_for_lines(const fs::path& journal, int lines, int pid) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < deadline) {
    if (fs::exists(journal) && count_lines(journal) >= lines) return true;
    int raw = 0;
    if (::waitpid(pid, &raw, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

::testing::AssertionResult kill_at_lines(const std::vector<std::string>& args, const fs::path& out,
                                         const fs::path& err, const fs::path& file, int lines) {
  const int pid = spawn(args, out, err);
  if (!wait_for_lines(file, lines, pid))
    return ::testing::AssertionFailure() << args.front() << " ended before it could be killed (" << file << " has "
                                         << (fs::exists(file) ? count_lines(file) : 0) << " of " << lines << " lines)";
  ::kill(pid, SIGKILL);
  if (const int status = wait_for(pid); status != 128 + SIGKILL)
    return ::testing::AssertionFailure() << args.front() << " ended with " << status << ", not killed by SIGKILL";
  return ::testing::AssertionSuccess();
}

}  // namespace stigmergy::testing
