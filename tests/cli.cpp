#include "cli.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace stigmergy::testing {

namespace {
std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}
}  // namespace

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

}  // namespace stigmergy::testing
