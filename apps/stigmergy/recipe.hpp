// How `sweep` and `reproduce` make their experiment from the command line, and the same as a recipe: JSON
// kept in a shard's journal (with the working directory, since the files' names as given appear in the
// results) from which `stigmergy merge DIR...` makes the very same experiment again.
#pragma once

#include <optional>
#include <string>

#include "commands.hpp"
#include "stigmergy/sweep.hpp"

namespace stigmergy::cli {

struct SweepRecipe {
  std::string file;  // the experiment file, as given
  std::optional<int> replicates;
  std::optional<int> max_minutes;
};

struct ReproduceRecipe {
  ScenarioOptions scenario;
  int runs = 0;
};

// Every problem (a file, an option) is an InputError; nothing is written.
Experiment build_experiment(const SweepRecipe& recipe);
Experiment build_experiment(const ReproduceRecipe& recipe);

// The recipe as JSON text, with this process's working directory.
std::string recipe_json(const SweepRecipe& recipe);
std::string recipe_json(const ReproduceRecipe& recipe);

// The experiment of a recipe; `where` names the journal it came from in messages. `command` is set to "sweep"
// or "reproduce". Make it in the recipe's working directory (InRecipeDirectory): the files' names are as given
// there, and a design point's network file is read when the plan is made.
Experiment experiment_from_recipe(const std::string& json, const std::string& where, std::string& command);

// What a recipe makes its experiment from, for messages: "the experiment file g.toml in /dir", or reproduce's
// scenario ("reproduce of the scenario file s.toml in /dir"). Empty when the JSON cannot be read.
std::string recipe_inputs(const std::string& json);

// Enters the working directory a recipe was made in, and leaves it again however the scope is left.
class InRecipeDirectory {
 public:
  InRecipeDirectory(const std::string& json, const std::string& where);
  ~InRecipeDirectory();
  InRecipeDirectory(const InRecipeDirectory&) = delete;
  InRecipeDirectory& operator=(const InRecipeDirectory&) = delete;

 private:
  std::string before_;
  bool moved_ = false;
};

// The CPUs this process may run on (its affinity: a Slurm task's or an MPI rank's binding), the default --jobs.
int usable_cpus();

}  // namespace stigmergy::cli
