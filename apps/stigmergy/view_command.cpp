// stigmergy view: the live window (GLFW, OpenGL 3, Dear ImGui). The window is a program of its own,
// stigmergy-view, built beside this one: this binary, the core library and the tests link no GL and start
// without a display. The options are parsed here too, so that --help and a misspelt option behave as in every
// other subcommand; then stigmergy-view takes over this process with the same arguments.
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "../view/options.hpp"
#include "commands.hpp"
#include "stigmergy/error.hpp"

namespace stigmergy::cli {

namespace {

// stigmergy-view beside the running binary (not on PATH: the two are built and installed together).
std::filesystem::path viewer_path() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return (ec ? std::filesystem::path(".") : self.parent_path()) / "stigmergy-view";
}

int view(const std::vector<std::string>& args) {
  const std::filesystem::path viewer = viewer_path();
  if (::access(viewer.c_str(), X_OK) != 0)
    throw InputError(Problem{"view", "", "",
                             fmt::format("the viewer was not built ({} is missing): install its packages with "
                                         "`make deps` (libglfw3-dev, libimgui-dev, libgl-dev) and build again",
                                         viewer.string())});
  std::vector<char*> argv;
  std::string name = "stigmergy-view";
  argv.push_back(name.data());
  std::vector<std::string> copy = args;
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  ::execv(viewer.c_str(), argv.data());
  throw std::runtime_error(fmt::format("cannot start {}: {}", viewer.string(), std::strerror(errno)));
}

}  // namespace

Action add_view_command(CLI::App& app, int argc, char** argv) {
  auto options = std::make_shared<view::ViewOptions>();
  CLI::App* cmd = app.add_subcommand("view", "Watch a run live in a window, or replay a finished one (--replay)");
  options->add_to(*cmd);
  // The arguments after the subcommand's name, as typed: stigmergy-view parses them again itself.
  std::vector<std::string> rest;
  int at = 1;
  while (at < argc && std::string(argv[at]) != "view") ++at;
  for (int k = at + 1; k < argc; ++k) rest.emplace_back(argv[k]);
  return [options, rest] { return view(rest); };
}

}  // namespace stigmergy::cli
