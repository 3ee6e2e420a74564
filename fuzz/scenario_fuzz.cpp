// libFuzzer target: the scenario parser and validator must turn any bytes into a Scenario or an InputError,
// never a crash, a hang or undefined behaviour.
#include <cstddef>
#include <cstdint>
#include <string>

#include "stigmergy/error.hpp"
#include "stigmergy/scenario.hpp"
#include "stigmergy/world.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const stigmergy::Scenario s = stigmergy::parse_scenario(text, "fuzz.toml");
    // A valid scenario must also build its world; keep it small so one input stays fast.
    if (s.pucks.count <= 2000 && s.robots.count <= 200) (void)stigmergy::make_world(s, 0);
  } catch (const stigmergy::InputError&) {
  }
  return 0;
}
