// libFuzzer target: the calibration-file parser and its validation must turn any bytes into a calibration or an
// InputError, never a crash, a hang or undefined behaviour; a valid calibration must also make each setting's
// scenario at its parameters' midpoints (or refuse that combination with an InputError).
#include <cstddef>
#include <cstdint>
#include <string>

#include "stigmergy/calibration.hpp"
#include "stigmergy/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const stigmergy::Calibration c = stigmergy::parse_calibration(text, "fuzz.toml");
    std::vector<double> middle;
    for (const stigmergy::CalibrationParameter& p : c.parameters) middle.push_back(0.5 * (p.from + p.to));
    for (std::size_t s = 0; s < c.settings.size() && s < 50; ++s) {
      try {
        (void)stigmergy::calibration_scenario(c, static_cast<int>(s), middle);
      } catch (const stigmergy::InputError&) {
      }
    }
  } catch (const stigmergy::InputError&) {
  }
  return 0;
}
