#include "experiment/sweep_results.hpp"

#include <algorithm>
#include <filesystem>
#include <regex>

#include "stigmergy/outputs.hpp"
#include "stigmergy/staged_output.hpp"

namespace stigmergy {

bool is_result_file(const std::string& name) {
  // sweep_results, sweep_figures, the reproduce report and figures, report.html, run --out's files, and a
  // calibration's (calibration_files, calibration_figures).
  static const std::regex kResult(
      R"((design|runs|points|effects|response|claims|claims_map|main_effects|interaction|curves|summary|comparisons|)"
      R"(sample_runs|minutes|pucks|robots|trajectory|puck_events|particles|generations|posterior|posterior_summary|)"
      R"(targets)\.csv|(summary|run)\.json|claims\.md|report\.html|calibrated(-network)?\.toml|\.journal\.jsonl|)"
      R"((response-.+|interaction|morris|claims-map|curves|clusters|largest|targets|marginals|pairs|progress)\.)"
      R"((png|svg|gp|pdf)|snapshot-\d+\.(png|svg|pdf))");
  return std::regex_match(name, kResult);
}

std::vector<std::string> result_files(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    std::error_code ignored;
    if (it->is_regular_file(ignored) && is_result_file(name)) out.push_back(name);
  }
  std::sort(out.begin(), out.end());
  return out;
}

void draw_with_journal(const std::string& dir, const std::string& journal,
                       const std::function<void(const std::string&)>& on_files) {
  namespace fs = std::filesystem;
  const fs::path link = fs::path(dir) / kSweepJournal;
  std::error_code ec;
  fs::create_hard_link(journal, link, ec);
  if (ec) fs::copy_file(journal, link, ec);
  on_files(dir);
  fs::remove(link, ec);
}

void write_result_files(const Experiment& e, const SweepPlan& plan, const SweepRuns& runs, const std::string& out_dir,
                        const ResultJournal& journal, const std::function<void(const std::string&)>& on_files) {
  namespace fs = std::filesystem;
  StagedOutput staged(out_dir);
  const fs::path dir(staged.dir());
  auto write = [&](const char* name, const std::string& text) { write_file_atomic((dir / name).string(), text); };
  if (e.report == ReportKind::kReproduce) {
    std::vector<int> all(plan.points);
    for (int p = 0; p < plan.points; ++p) all[p] = p;
    const ReproduceFiles files =
        make_reproduce_files(e.scenario, e.replicates, reproduce_settings(e, plan.design, runs, all));
    write("runs.csv", files.runs_csv);
    write("curves.csv", files.curves_csv);
    write("summary.csv", files.summary_csv);
    write("comparisons.csv", files.comparisons_csv);
    write("summary.json", files.summary_json);
    write("claims.md", files.claims_md);
    write("sample_runs.csv", files.sample_runs_csv);
  } else {
    const SweepFiles files = make_sweep_files(e, plan.design, runs);
    write("design.csv", files.design_csv);
    write("runs.csv", files.runs_csv);
    write("points.csv", files.points_csv);
    if (!files.effects_csv.empty()) write("effects.csv", files.effects_csv);
    if (!files.response_csv.empty()) write("response.csv", files.response_csv);
    if (!files.claims_csv.empty()) write("claims.csv", files.claims_csv);
    if (!files.main_effects_csv.empty()) write("main_effects.csv", files.main_effects_csv);
    if (!files.interaction_csv.empty()) write("interaction.csv", files.interaction_csv);
  }
  const fs::path link = dir / kSweepJournal;
  if (journal.text) {
    write(kSweepJournal, *journal.text);  // moved into place with the files
    if (on_files) on_files(staged.dir());
  } else if (on_files) {
    draw_with_journal(staged.dir(), journal.path, on_files);
  }
  staged.commit();
}

}  // namespace stigmergy
