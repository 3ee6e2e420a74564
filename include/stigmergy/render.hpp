// Pictures of a run: arena snapshots (Cairo), curves (gnuplot), the replay record and the HTML report.
// Everything here only reads: a const World, or the files of an output directory. Nothing is drawn or written
// from inside step(); the run command records through RunOptions' hooks and draws between steps.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "stigmergy/scene_style.hpp"  // the palette and colouring the snapshots share with the viewer
#include "stigmergy/world.hpp"

namespace stigmergy {

// The paper's names of the controllers, for titles: "random walk", "Rules 1-5", "immune navigator".
std::string controller_display_name(const std::string& controller);

// ---- Snapshots (paper Fig. 5) ----

enum class ImageFormat { kPng, kSvg, kPdf };
const char* extension(ImageFormat format);  // "png", "svg", "pdf"

// "png,svg,pdf" (any non-empty subset, any order); throws InputError naming `option` when a name is unknown.
std::vector<ImageFormat> parse_image_formats(const std::string& list, const std::string& option);

struct SnapshotStyle {
  int width_px = 0;      // of the PNG (SVG and PDF: the same in points), clamped to [200, 8000]; 0: 800, or up
                         // to 4,000 for a large arena, so that a robot is at least 3 px in radius
  bool sensors = false;  // each robot's IR sectors (reach R + ir_range, filled when they see something) and
                         // its concentration sectors (to the walls, with N_i)
};

// The picture of the world at `minute` as the bytes of one file: walls, pucks coloured by cluster (singletons
// grey, stacked pucks offset with a count), robots with heading, U-shaped gripper and held puck, and a title
// (controller, robots, seed, minute, clusters). The world's grids must be current (as after any step).
std::string render_snapshot(const Scenario& s, const World& w, int minute, ImageFormat format,
                            const SnapshotStyle& style = {});

// The same picture as pixels, as the PNG holds them: rgba has height rows of width x 4 bytes (red, green,
// blue, alpha = 255), top row first (Python's Simulation.snapshot_array()).
struct SnapshotPixels {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;
};
SnapshotPixels render_snapshot_pixels(const Scenario& s, const World& w, int minute, const SnapshotStyle& style = {});

// Where the arena lies in a snapshot, in device units (the PNG's pixels), for tests and overlays.
struct SnapshotFrame {
  double width = 0.0, height = 0.0;  // of the whole picture
  double left = 0.0, top = 0.0;      // the arena's top-left corner (x = 0, y = arena height)
  double px_per_m = 0.0;
  double arena_height_m = 0.0;
  double x_px(double x_m) const { return left + x_m * px_per_m; }
  double y_px(double y_m) const { return top + (arena_height_m - y_m) * px_per_m; }
};
SnapshotFrame snapshot_frame(const Scenario& s, const SnapshotStyle& style = {});
// The width a snapshot is drawn at (SnapshotStyle::width_px, or the automatic one). Below 6 px of robot
// radius the arena is drawn as a swarm: robots as discs with their heading, pucks coloured by the size of
// their cluster (2-4, 5-9, 10-24, 25-99, 100+), no puck outlines, stack counts or robot numbers.
int snapshot_width_px(const Scenario& s, const SnapshotStyle& style = {});

// "snapshot-06.png": the minute zero-padded to two digits (more when needed), so that files sort by time.
std::string snapshot_file_name(int minute, ImageFormat format);
// The minutes of the snapshots in `dir` in any of `formats`, ascending, each once.
std::vector<int> snapshot_minutes_in(const std::string& dir, const std::vector<ImageFormat>& formats);

// ---- The replay record (report.html) ----

// The default period of trajectory.csv: fine enough to follow a robot at v_r = 5 cm/s, small enough for a
// day-long run (2 robots x 86,400 rows).
inline constexpr double kTrajectoryPeriodS = 1.0;
inline constexpr const char* kRobotsCsvHeader = "minute,robot,x_m,y_m,theta_rad,held_puck\n";
inline constexpr const char* kTrajectoryCsvHeader = "time_s,robot,x_m,y_m,theta_rad,held_puck\n";
inline constexpr const char* kPuckEventsCsvHeader = "time_s,puck,x_m,y_m,held_by\n";

// robots.csv rows for one record: every robot's pose and held puck (-1: none) at `minute`.
void append_robots_csv(std::string& out, const World& w, int minute);

// Records trajectory.csv (every robot at every observation) and puck_events.csv (at the first observation
// every puck, then only the pucks whose holder or floor position changed since the previous one: the pucks
// move only when carried, so a replay needs the pucks' state at a few instants and the robots' poses).
class ReplayRecorder {
 public:
  void observe(const World& w, double time_s);
  const std::string& trajectory_csv() const { return trajectory_; }
  const std::string& puck_events_csv() const { return puck_events_; }

 private:
  std::string trajectory_ = kTrajectoryCsvHeader;
  std::string puck_events_ = kPuckEventsCsvHeader;
  std::vector<double> last_x_, last_y_;
  std::vector<int> last_holder_;
};

// ---- Figures (paper Figs. 6-9), drawn by gnuplot run as a subprocess ----

// Throws InputError naming the Debian package (gnuplot-nox) when no gnuplot is on PATH.
void require_gnuplot();

// A run directory (minutes.csv): curves.gp, curves.png, curves.svg, number of clusters and largest cluster
// against minutes, two panels. The .gp script reads its CSV by a relative path: `gnuplot curves.gp` in the
// directory redraws both images.
void write_run_figures(const std::string& dir);

// A reproduce directory (curves.csv): clusters.{gp,png,svg} and largest.{gp,png,svg}, one panel per
// controller with each robot count's median and 10-90% band, and thin lines of the first few runs of each
// setting when the sweep's journal is there (written to sample_runs.csv for the script to read).
void write_reproduce_figures(const std::string& dir);

// A sweep directory (design.csv, points.csv): response-KEY.{gp,png,svg} for each factor of a grid or
// one-at-a-time design (median minutes to one cluster and the restricted mean against the value, one line per
// combination of the other categorical factors; categories named, a median beyond the cap at the cap),
// interaction.{gp,png,svg} for a grid's two factors ranked first (interaction.csv), morris.{gp,png,svg} (mu*
// against sigma per metric), and claims-map.{gp,png,svg} when the sweep judged the paper's claims (each column
// named by its factors' values).
void write_sweep_figures(const std::string& dir);

// A calibration directory (particles.csv, posterior.csv, generations.csv, posterior_summary.csv):
// marginals.{gp,png,svg} (each parameter's marginal posterior in every generation, from marginals.csv, which it
// writes), pairs.{gp,png,svg} (the last generation's pairwise scatter) and progress.{gp,png,svg} (epsilon and
// the acceptance rate against generation).
void write_calibration_figures(const std::string& dir);

// ---- Output directories ----

enum class OutputKind { kRun, kReproduce, kSweep, kCalibration, kUnknown };
// minutes.csv + run.json: a run; curves.csv: a reproduce; design.csv + points.csv: a sweep; generations.csv +
// posterior.csv: a calibration.
OutputKind output_kind(const std::string& dir);

// What `stigmergy plot` and the report say a directory must be when it is none of these.
extern const char* const kOutputKinds;

// The scenario of a run directory, from its run.json (the fields a picture needs; the rest defaults).
Scenario recorded_scenario(const std::string& dir);

// The world of a run directory at a recorded minute, from pucks.csv and robots.csv, with its grids built, as
// render_snapshot needs it. Throws InputError when the files are missing or the minute was not recorded.
World recorded_world(const Scenario& s, const std::string& dir, int minute);

// The minutes recorded in a run directory's pucks.csv, ascending.
std::vector<int> recorded_minutes(const std::string& dir);

// ---- The report ----

// Writes DIR/report.html, one self-contained file (no network, no external script): for a run directory
// the run.json outcome, the curves, the snapshots present and an animated replay from pucks.csv,
// trajectory.csv and puck_events.csv; for a reproduce directory the summary.csv table, the claims.md
// verdicts and the figures. Draws nothing itself: call the figure writers first. Throws InputError when DIR
// is neither kind.
void write_report(const std::string& dir);

struct PlotOptions {
  std::vector<int> snapshot_minutes;  // empty: redraw the snapshots already in the directory
  std::vector<ImageFormat> snapshot_formats{ImageFormat::kPng, ImageFormat::kSvg};
  SnapshotStyle snapshot_style;
};

// `stigmergy plot`: every figure and the report of an output directory, from its files alone. Returns notes
// for stderr (minutes asked for but not recorded).
std::vector<std::string> plot_output_dir(const std::string& dir, const PlotOptions& options);

}  // namespace stigmergy
