// Helpers for tests of the real `stigmergy` binary (its path is the compile definition STIGMERGY_BINARY).
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace stigmergy::testing {

struct CliResult {
  int status = -1;  // the exit status, or -1 when the program did not exit normally
  std::string out, err;
};

// Runs the binary with `args` (each quoted for the shell), capturing stdout and stderr through files in
// `scratch`. `prefix`, when given, is put before the binary as shell words (e.g. "setpriv ...").
CliResult run_cli(const std::vector<std::string>& args, const std::filesystem::path& scratch,
                  const std::string& prefix = "");

std::string read_file(const std::filesystem::path& path);
void write_file(const std::filesystem::path& path, const std::string& content);

// The lines of a file (its '\n's).
int count_lines(const std::filesystem::path& path);

// The lines of a text, without their '\n's.
std::vector<std::string> lines_of(const std::string& text);

// Every file and directory under `root` with its bytes ("<dir>" for a directory), but the CLI's captures
// (cli.stdout, cli.stderr): to check that a command wrote nothing.
std::map<std::string, std::string> tree(const std::filesystem::path& root);

// Starts the binary with `args`, stdout and stderr to files; returns its pid (for tests that signal it).
int spawn(const std::vector<std::string>& args, const std::filesystem::path& out, const std::filesystem::path& err);

// The exit status of a spawned child, or 128 + the signal that killed it (the shell's convention).
int wait_for(int pid);

// Waits until `file` holds at least `lines` lines, or the child has ended; false if it ended first.
bool wait_for_lines(const std::filesystem::path& file, int lines, int pid);

// Starts the binary with `args` (stdout and stderr to `out` and `err`) and kills it with SIGKILL once `file`
// holds at least `lines` lines: a failure when it ended before, or did not die of the signal.
::testing::AssertionResult kill_at_lines(const std::vector<std::string>& args, const std::filesystem::path& out,
                                         const std::filesystem::path& err, const std::filesystem::path& file,
                                         int lines);

// A fresh scratch directory per test (CTest runs tests in parallel processes), removed afterwards.
class CliTest : public ::testing::Test {
 protected:
  void SetUp() override;
  void TearDown() override;
  std::filesystem::path scratch_;
};

}  // namespace stigmergy::testing
