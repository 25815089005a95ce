#pragma once
// A pipeline after `extend` chains and --set overrides are applied: the exact input a run used.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "framework/config/source_map.hpp"

namespace vb {

struct ResolvedPipeline {
  nlohmann::json value;
  SourceMap marks;
  std::string main_file;
  std::vector<std::string> files;  // every file read, main file last
};

// Reads `file`, follows `extend: other.yaml` (a path relative to the file, or a list of them;
// later entries override earlier ones, the file itself overrides them all), then applies each
// "path.to.key=value" override in order. In an override, a null value deletes the key, so a
// method file can remove a component that its scene file defines. Throws ConfigError.
ResolvedPipeline resolve_pipeline(const std::string& file, const std::vector<std::string>& overrides = {});

// The same from text, for tests: `name` stands in for the file name in messages.
ResolvedPipeline resolve_pipeline_text(const std::string& text, const std::string& name,
                                       const std::vector<std::string>& overrides = {});

// Deep merge of `over` into `base`; marks follow the values. A null in `over` deletes the key's
// value from `base` and stays there as a null, so that the deletion also applies to what is
// merged under `base` later (resolving an `extend` chain); resolve_pipeline removes the nulls.
void merge_into(nlohmann::json& base, SourceMap& base_marks, const nlohmann::json& over,
                const SourceMap& over_marks, const std::string& path = "");

// The resolved pipeline as YAML text, for the copy stored in every output file.
std::string to_yaml(const nlohmann::json& value);

}  // namespace vb
