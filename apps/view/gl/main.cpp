// stigmergy-view: the window of `stigmergy view` (GLFW, OpenGL 3.3, Dear ImGui). Started by `stigmergy view`
// with the same arguments; runnable on its own too. Exit status as stigmergy's: 0, 2 bad input (or no
// display), 1 internal error.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>

#include <CLI/CLI.hpp>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <fmt/format.h>
#include <imgui.h>

#include "view/options.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/outputs.hpp"
#include "stigmergy/staged_output.hpp"
#include "view/gl/gl.hpp"
#include "view/gl/viewer.hpp"
#include "view/model/view_output.hpp"

namespace {

using namespace stigmergy;
using namespace stigmergy::view;
namespace fs = std::filesystem;

std::string g_glfw_error;

// Every input checked before a window opens or a file is written.
Prepared prepare(const ViewOptions& o) {
  Prepared p;
  p.options = o;
  o.window_size(p.width_px, p.height_px);
  if (!std::isfinite(o.speed) || o.speed < 0.0 || o.speed > 1e6)
    throw InputError(Problem{"--speed", "", fmt::format("{}", o.speed),
                             "a real-time factor in [0, 1000000] (0: as fast as it goes)"});
  if (!std::isfinite(o.quit_after_s) || o.quit_after_s < 0.0 || o.quit_after_s > 1e7)
    throw InputError(Problem{"--quit-after", "", fmt::format("{}", o.quit_after_s), "seconds in [0, 10000000]"});
  int robots = 0, pucks = 0;
  if (!o.replay_dir.empty()) {
    p.recording = std::make_unique<Recording>(o.replay_dir);
    robots = p.recording->robots();
    pucks = p.recording->scenario().pucks.count;
  } else {
    p.scenario = o.scenario.build();
    robots = p.scenario->robots.count;
    pucks = p.scenario->pucks.count;
  }
  if (!o.script_file.empty()) {
    ScriptContext context{!o.replay_dir.empty(), robots, pucks, !o.screenshot_dir.empty()};
    p.script = load_script(o.script_file, context);
    p.scripted = true;
  }
  // Last, once everything else is known good: made (if missing) and tried with a file, as --out is, so that
  // the first screenshot cannot fail on it.
  if (!o.screenshot_dir.empty()) p.created_screenshot_dir = prepare_output_dir(o.screenshot_dir, "--screenshot-dir");
  return p;
}

void open_display() {
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || *display == '\0')
    throw InputError(Problem{"no display", "", "", "set DISPLAY or use xvfb-run"});
  glfwSetErrorCallback([](int, const char* text) { g_glfw_error = text; });
  if (glfwInit() != GLFW_TRUE)
    throw InputError(Problem{"no display", "", "",
                             fmt::format("set DISPLAY or use xvfb-run (DISPLAY={}: {})", display, g_glfw_error)});
}

int view_main(const ViewOptions& options) {
  Prepared prepared = prepare(options);
  try {
    open_display();
  } catch (const InputError&) {
    std::error_code ec;
    if (prepared.created_screenshot_dir) fs::remove(options.screenshot_dir, ec);  // only if still empty
    throw;
  }
  struct Terminate {
    ~Terminate() { glfwTerminate(); }
  } terminate;
  // --out is checked (made, writable) before the window opens; its files are written when the viewer ends.
  std::optional<StagedOutput> out;
  if (!options.out_dir.empty()) out.emplace(options.out_dir);

  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_SAMPLES, 0);  // no multisampling: a pixel has exactly its thing's colour
  glfwWindowHint(GLFW_RESIZABLE, prepared.scripted ? GLFW_FALSE : GLFW_TRUE);
  GLFWwindow* window = glfwCreateWindow(prepared.width_px, prepared.height_px, "stigmergy view", nullptr, nullptr);
  if (window == nullptr)
    throw InputError(Problem{"OpenGL 3.3", "", "",
                             fmt::format("no such window on this display ({}); Mesa's software OpenGL is in Debian's "
                                         "libgl1-mesa-dri",
                                         g_glfw_error)});
  glfwMakeContextCurrent(window);
  glfwSwapInterval(prepared.scripted ? 0 : 1);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini left in the working directory
  ImGui::StyleColorsLight();
  ImGui::GetStyle().FramePadding = ImVec2(4.0f, 1.0f);
  ImGui::GetStyle().ItemSpacing = ImVec2(6.0f, 3.0f);
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
  int status = 0;
  {
    Viewer viewer(std::move(prepared), window);
    status = viewer.run();
    if (out && viewer.live_run() != nullptr) write_view_output(*viewer.live_run(), *out);
  }
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"stigmergy-view: the window of `stigmergy view` (see stigmergy view --help)"};
  ViewOptions options;
  options.add_to(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "stigmergy: error: %s (see stigmergy view --help)\n", e.what());
    return 2;
  }
  try {
    return view_main(options);
  } catch (const InputError& e) {
    for (const Problem& p : e.problems()) std::fprintf(stderr, "stigmergy: error: %s\n", p.line().c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stigmergy: internal error: %s\n", e.what());
    return 1;
  }
}
