// libFuzzer target: the journal reader, as --resume and merge read a journal back. Any bytes must give the
// journal's runs or an InputError, never a crash, a hang or undefined behaviour. Each input is read twice: as
// it is (checksums and all), and forged, every line's checksum made anew and the header made this
// experiment's (the input's shard kept), so that the JSON of the runs and the plausibility checks behind the
// checksums are reached too.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <string_view>

#include "experiment/sweep_journal.hpp"
#include "experiment/sweep_plan.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/sweep.hpp"

namespace {

using namespace stigmergy;

// The experiment of fuzz/corpus/journal/ (made by `stigmergy sweep fuzz.toml` with this text).
constexpr const char* kExperiment =
    "replicates = 2\nmax_minutes = 2\nseed = 4\n[[factor]]\nkey = \"controller\"\nvalues = [\"rules\", \"random\"]\n";

const Experiment& experiment() {
  static const Experiment e = parse_experiment(kExperiment, "fuzz.toml");
  return e;
}

const SweepPlan& plan() {
  static const SweepPlan p = make_plan(experiment());
  return p;
}

// The line's JSON object without its check member, or the line as it is.
std::string_view content(std::string_view line) {
  const std::size_t at = line.rfind(",\"check\":\"");
  return at == std::string_view::npos ? line : line.substr(0, at);
}

std::string forged(std::string_view text, const Shard& shard) {
  JournalHeader h = journal_header(experiment(), plan(), shard, "");
  std::string out = journal_header_line(h);
  std::size_t start = text.find('\n');
  while (start != std::string_view::npos && start + 1 < text.size()) {
    const std::size_t end = text.find('\n', start + 1);
    const std::string_view line = text.substr(start + 1, end == std::string_view::npos ? end : end - start - 1);
    const std::string_view body = content(line);
    if (!body.empty() && body.front() == '{') {
      std::string object(body);
      if (object.back() != '}') object += '}';
      out += checksummed_line(object);
    } else {
      out += line;
    }
    if (end == std::string_view::npos) break;  // a torn last line stays torn
    out += '\n';
    start = end;
  }
  return out;
}

// What --resume (shard {0, 0}) or merge (a shard) does with a journal whose header is the plan's.
void read_back(const std::string& text, const Shard& shard) {
  try {
    JournalContents c = parse_journal(text, "fuzz/.journal.jsonl", kResumeAdvice);
    if (!c.header) return;
    JournalHeader whole = *c.header;
    whole.recipe.clear();
    if (!same_sweep(whole, journal_header(experiment(), plan(), shard, ""))) return;
    check_journal_runs(c, plan(), shard, "fuzz/.journal.jsonl", kMergeAdvice);
  } catch (const InputError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // The shard the input's header names, if it names one that exists for this plan.
  Shard shard;
  try {
    const JournalContents c = parse_journal(text.substr(0, text.find('\n') + 1), "fuzz", kResumeAdvice);
    if (c.header && c.header->shards > 0 && c.header->shards <= plan().total_runs())
      shard = Shard{c.header->shard, c.header->shards};
  } catch (const InputError&) {
  }
  read_back(text, shard);
  read_back(forged(text, shard), shard);
  // A rank's line to rank 0 (MPI): the same reader, one line.
  try {
    (void)parse_journal_run_line(text);
  } catch (const std::exception&) {
  }
  return 0;
}
