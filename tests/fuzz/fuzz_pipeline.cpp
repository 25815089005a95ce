// libFuzzer target: the pipeline loader (YAML events -> JSON with marks, extend-free resolve,
// schema validation, component construction, scheduling). Any input must end in success or a
// ConfigError: never a crash, a hang or another exception type.
#include <cstddef>
#include <cstdint>
#include <string>

#include "framework/config/pipeline_file.hpp"
#include "framework/core/errors.hpp"
#include "framework/scheduler/simulation.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    vb::Simulation sim(vb::resolve_pipeline_text(text, "fuzz.yaml"));
  } catch (const vb::ConfigError&) {
  }
  return 0;
}
