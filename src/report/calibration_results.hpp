// The result files of a calibration, from the sampler's generations alone (never from timing, workers or the
// order runs finished in), so that they are byte-identical for any --jobs, under MPI and after any resume, but
// for generations.csv's last column, cpu_s, which is a measurement.
#pragma once

#include <string>

#include "experiment/abc_smc.hpp"
#include "stigmergy/calibration.hpp"

namespace stigmergy {

struct CalibrationFiles {
  std::string particles_csv;          // every complete generation's particles
  std::string generations_csv;        // one row per generation
  std::string posterior_csv;          // the posterior generation's particles, as particles.csv
  std::string posterior_summary_csv;  // per parameter: prior, weighted median, 5% and 95% points
  std::string targets_csv;            // per target: observed, scale, and the posterior's simulated values
  std::string calibrated_toml;        // the scenario at the posterior medians
  std::string calibrated_network_toml;  // its network, when a parameter changed it (empty otherwise)
};

inline constexpr const char* kCalibratedNetworkFile = "calibrated-network.toml";

// `result.posterior` must be a complete generation.
CalibrationFiles make_calibration_files(const Calibration& c, const AbcResult& result);

// The priors of the sampler: uniform over each parameter's range, or log-uniform.
std::vector<AbcPrior> calibration_priors(const Calibration& c);

}  // namespace stigmergy
