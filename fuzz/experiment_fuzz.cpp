// libFuzzer target: the experiment-file parser, its validation and the design it gives must turn any bytes into
// a design or an InputError, never a crash, a hang or undefined behaviour.
#include <cstddef>
#include <cstdint>
#include <string>

#include "stigmergy/error.hpp"
#include "stigmergy/sweep.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const stigmergy::Experiment e = stigmergy::parse_experiment(text, "fuzz.toml");
    // A valid experiment must also give its design and every point's scenario; keep one input fast.
    const stigmergy::Design d = stigmergy::make_design(e);
    for (std::size_t i = 0; i < d.points.size() && i < 200; ++i) (void)stigmergy::point_scenario(e, d.points[i]);
  } catch (const stigmergy::InputError&) {
  }
  return 0;
}
