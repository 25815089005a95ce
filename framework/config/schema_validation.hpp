#pragma once
// Validation of pipeline values against JSON Schema files in schemas/. valijson decides what is
// valid; this layer turns its findings into messages with file:line:col, key path, what the
// schema expects and what was found, and adds "did you mean" for unknown keys.
#include <nlohmann/json.hpp>
#include <string>

#include "framework/config/diagnostics.hpp"
#include "framework/config/source_map.hpp"

namespace vb {

// The schema file `name` (relative to the schema directory), parsed and cached. A schema with
// the key "x-vibrobed-extends": "BASE" is the schema file BASE with the rest of its own file
// applied as a JSON merge patch (RFC 7386: objects merge key by key, null deletes a key, any
// other value replaces), so a variant holds only what differs; chains are followed, cycles are
// errors.
const nlohmann::json& load_schema(const std::string& name);

// Where the schemas are read from, the first that applies:
//  1. $VIBROBED_SCHEMA_DIR, when set and not empty (an explicit choice always wins);
//  2. <directory of the running executable>/VIBROBED_SCHEMA_RELATIVE (../share/vibrobed/schemas
//     with the default install directories), when it holds pipeline.json: an installed binary
//     uses the schemas installed with it, wherever the prefix was put or moved to;
//  3. the source tree's schemas/ as the build recorded it (build-tree binaries and tests).
std::string schema_directory();
// The rule above as a pure function of its inputs (tested without moving executables around).
std::string resolve_schema_directory(const char* env, const std::string& executable, const std::string& relative,
                                     const std::string& built_in);

// Checks `value` (found at `base_path` of the pipeline) against `schema`; appends every error.
void validate_against_schema(const nlohmann::json& value, const nlohmann::json& schema,
                             const std::string& base_path, const SourceMap& marks, Diagnostics& out);

// Fills in schema defaults for absent keys, recursively, so the stored resolved pipeline shows
// every value the run used.
void apply_defaults(nlohmann::json& value, const nlohmann::json& schema);

// "number > 0", "one of \"a\", \"b\"", ... for messages.
std::string describe_schema(const nlohmann::json& schema);
std::string describe_value(const nlohmann::json& value);

}  // namespace vb
