// libFuzzer target: the CSV particle-file reader. Success or ConfigError, nothing else.
#include <cstddef>
#include <cstdint>
#include <string>

#include "components/particles/packing/packing_file.hpp"
#include "framework/core/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    vb::parse_packing_csv(text, "fuzz.csv");
  } catch (const vb::ConfigError&) {
  }
  return 0;
}
