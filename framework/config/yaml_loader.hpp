#pragma once
// Reads YAML into JSON values while recording each node's source location. Built on yaml-cpp's
// event parser rather than its Node tree, because the Node tree silently keeps the last of two
// duplicate keys (STYLE.md: NaluCFD, flow123d); here a duplicate is an error at its own line.
#include <nlohmann/json.hpp>
#include <string>

#include "framework/config/source_map.hpp"

namespace vb {

struct LoadedYaml {
  nlohmann::json value;
  SourceMap marks;
};

// Parses `text` as one YAML document. `file` is used in messages. Throws ConfigError naming
// file:line:col on syntax errors and duplicate keys. Plain scalars become null, bool, integer
// or floating point where they read as such; quoted scalars stay strings.
LoadedYaml parse_yaml(const std::string& text, const std::string& file,
                      const std::string& path_prefix = "");
LoadedYaml load_yaml_file(const std::string& file);

// The YAML scalar rules used for plain scalars, exposed for --set values.
nlohmann::json plain_scalar_value(const std::string& text);

}  // namespace vb
