// The result files of a sweep, from the complete set of its runs alone: what sweep() writes once its last run
// is journalled and what merge writes from the shards, the same code so that the files are the same bytes.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "experiment/sweep_plan.hpp"
#include "report/sweep_report.hpp"

namespace stigmergy {

struct ResultJournal {
  // The sweep's journal, linked into the staging directory while on_files draws (it reads every run), then
  // left where it is; or, when `text` is set, a journal written into out_dir with the files (merge's).
  std::string path;
  const std::string* text = nullptr;
};

// Whether `name` is a file that a sweep, reproduce, merge or run writes into its output directory (tables,
// figures, the report, the journal, a run's records): what marks a directory as holding results, and what
// replacing them removes.
bool is_result_file(const std::string& name);

// The result files in `dir` (is_result_file), by name; none when it does not exist.
std::vector<std::string> result_files(const std::string& dir);
// Calls on_files(dir) (figures, report.html, drawn in a staging directory) with `journal` hard-linked (or copied)

// into `dir` as its .journal.jsonl, so that what it draws can read every run; the link goes again afterwards.
void draw_with_journal(const std::string& dir, const std::string& journal,
                       const std::function<void(const std::string&)>& on_files);

// Stages the result files of `runs` (every run done) in out_dir, lets on_files add its figures, and moves
// everything into place together: a failure part way leaves out_dir as it was.
void write_result_files(const Experiment& e, const SweepPlan& plan, const SweepRuns& runs, const std::string& out_dir,
                        const ResultJournal& journal, const std::function<void(const std::string&)>& on_files);

}  // namespace stigmergy
