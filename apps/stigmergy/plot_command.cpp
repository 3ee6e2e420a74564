// stigmergy plot: redraw every figure and report.html of an output directory from its files, without running
// the simulation again (restyled scripts, a newer renderer, other snapshot minutes).
#include <cstdio>

#include <fmt/format.h>

#include "commands.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/render.hpp"

namespace stigmergy::cli {

namespace {

struct PlotArgs {
  std::string dir;
  std::vector<int> snapshot_minutes;
  bool snapshot_sensors = false;
  std::string snapshot_formats = "png,svg";
  int snapshot_width_px = 0;
};

int plot(const PlotArgs& args) {
  PlotOptions options;
  options.snapshot_minutes = args.snapshot_minutes;
  for (int m : args.snapshot_minutes)
    if (m < 0) throw InputError(Problem{"--snapshots", "", fmt::format("{}", m), "minutes from 0"});
  options.snapshot_formats = parse_image_formats(args.snapshot_formats, "--snapshot-formats");
  options.snapshot_style.sensors = args.snapshot_sensors;
  if (args.snapshot_width_px != 0 && (args.snapshot_width_px < 200 || args.snapshot_width_px > 8000))
    throw InputError(Problem{"--snapshot-width", "", fmt::format("{}", args.snapshot_width_px),
                             "0 (automatic) or 200 to 8000 pixels"});
  options.snapshot_style.width_px = args.snapshot_width_px;
  for (const std::string& note : plot_output_dir(args.dir, options))
    std::fprintf(stderr, "stigmergy: note: %s\n", note.c_str());
  return 0;
}

}  // namespace

Action add_plot_command(CLI::App& app) {
  auto args = std::make_shared<PlotArgs>();
  CLI::App* cmd = app.add_subcommand(
      "plot",
      "Redraw the figures and report.html of an output directory (of run --out or reproduce) from its CSV files");
  cmd->add_option("DIR", args->dir, "The output directory")->required()->type_name("DIR");
  cmd->add_option("--snapshots", args->snapshot_minutes,
                  "Draw the arena at these recorded minutes (default: redraw the snapshots already there)")
      ->delimiter(',')
      ->type_name("M,...");
  cmd->add_flag("--snapshot-sensors", args->snapshot_sensors, "Draw each robot's IR and concentration sectors");
  cmd->add_option("--snapshot-formats", args->snapshot_formats, "png, svg, pdf (default png,svg)")->type_name("LIST");
  cmd->add_option("--snapshot-width", args->snapshot_width_px,
                  "Width of the snapshots in pixels, 200 to 8000 (default 0: 800, or up to 4000 for a large arena)")
      ->type_name("PX");
  return [args] { return plot(*args); };
}

}  // namespace stigmergy::cli
