// libFuzzer target: the immune network file parser and validator.
#include <cstddef>
#include <cstdint>
#include <string>

#include "stigmergy/error.hpp"
#include "stigmergy/network.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)stigmergy::parse_network(text, "fuzz-network.toml");
  } catch (const stigmergy::InputError&) {
  }
  return 0;
}
