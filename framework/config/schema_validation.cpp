#include "framework/config/schema_validation.hpp"

#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validator.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>

#include "framework/core/errors.hpp"

namespace vb {
namespace {

// A schema holding this key is the schema it names (relative to the schema directory) with the
// rest of the file applied as a JSON merge patch (RFC 7386).
const std::string kExtends = "x-vibrobed-extends";

std::string fmt_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// valijson reports unknown keys tersely; the unknown-key pass below reports them better, so
// valijson sees the schema without `additionalProperties: false`.
nlohmann::json without_closed_objects(const nlohmann::json& schema) {
  if (schema.is_array()) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& s : schema) out.push_back(without_closed_objects(s));
    return out;
  }
  if (!schema.is_object()) return schema;
  nlohmann::json out = nlohmann::json::object();
  for (auto it = schema.begin(); it != schema.end(); ++it) {
    if (it.key() == "additionalProperties" && it.value().is_boolean() && !it.value().get<bool>()) continue;
    out[it.key()] = without_closed_objects(it.value());
  }
  return out;
}

struct CompiledSchema {
  valijson::Schema schema;
};

const valijson::Schema& compiled(const nlohmann::json& schema) {
  static std::mutex mutex;
  static std::map<const nlohmann::json*, std::unique_ptr<CompiledSchema>> cache;
  static std::map<const nlohmann::json*, nlohmann::json> open_copies;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(&schema);
  if (it != cache.end()) return it->second->schema;
  auto& open = open_copies[&schema] = without_closed_objects(schema);
  auto c = std::make_unique<CompiledSchema>();
  valijson::SchemaParser parser;
  valijson::adapters::NlohmannJsonAdapter adapter(open);
  parser.populateSchema(adapter, c->schema);
  return cache.emplace(&schema, std::move(c)).first->second->schema;
}

// The subschema that governs the value reached by `steps` (object keys or array indices).
const nlohmann::json* subschema_at(const nlohmann::json& schema, const nlohmann::json& value,
                                   const std::vector<std::string>& steps) {
  const nlohmann::json* s = &schema;
  const nlohmann::json* v = &value;
  for (const auto& step : steps) {
    if (v->is_array()) {
      const std::size_t i = std::stoul(step);
      if (!s->contains("items") || i >= v->size()) return nullptr;
      s = &(*s)["items"];
      v = &(*v)[i];
    } else if (v->is_object()) {
      if (s->contains("properties") && (*s)["properties"].contains(step)) s = &(*s)["properties"][step];
      else if (s->contains("additionalProperties") && (*s)["additionalProperties"].is_object())
        s = &(*s)["additionalProperties"];
      else return nullptr;
      if (!v->contains(step)) return nullptr;
      v = &(*v)[step];
    } else {
      return nullptr;
    }
  }
  return s;
}

// valijson context ["<root>", "[a]", "[0]"] -> steps {"a", "0"} and a user path "a[0]".
std::vector<std::string> steps_of(const std::vector<std::string>& context) {
  std::vector<std::string> steps;
  for (std::size_t i = 1; i < context.size(); ++i) {
    std::string c = context[i];
    if (c.size() >= 2 && c.front() == '[' && c.back() == ']') c = c.substr(1, c.size() - 2);
    if (c.size() >= 2 && c.front() == '"' && c.back() == '"') c = c.substr(1, c.size() - 2);
    steps.push_back(c);
  }
  return steps;
}

std::string path_of(const std::string& base, const nlohmann::json& value, const std::vector<std::string>& steps) {
  std::string path = base;
  const nlohmann::json* v = &value;
  for (const auto& step : steps) {
    if (v && v->is_array()) {
      path = SourceMap::index(path, std::stoul(step));
      const std::size_t i = std::stoul(step);
      v = i < v->size() ? &(*v)[i] : nullptr;
    } else {
      path = SourceMap::join(path, step);
      v = (v && v->is_object() && v->contains(step)) ? &(*v)[step] : nullptr;
    }
  }
  return path;
}

const nlohmann::json* value_at(const nlohmann::json& value, const std::vector<std::string>& steps) {
  const nlohmann::json* v = &value;
  for (const auto& step : steps) {
    if (v->is_array()) {
      const std::size_t i = std::stoul(step);
      if (i >= v->size()) return nullptr;
      v = &(*v)[i];
    } else if (v->is_object() && v->contains(step)) {
      v = &(*v)[step];
    } else {
      return nullptr;
    }
  }
  return v;
}

bool is_wrapper_error(const std::string& d) {
  return d.rfind("Failed to validate against schema associated with property", 0) == 0 ||
         d.rfind("Failed to validate item #", 0) == 0 ||
         d.rfind("Failed to validate against child schema", 0) == 0 ||
         d.rfind("Failed to validate value against", 0) == 0 ||
         d.rfind("Failed to validate against additional properties schema", 0) == 0 ||
         d.rfind("Failed to validate against schema associated with pattern", 0) == 0;
}

// JSON Schema has no notion of NaN or infinity; YAML has (.nan, .inf). No pipeline value may be
// either: a NaN time step or an infinite end time can only be a mistake.
void check_finite(const nlohmann::json& value, const std::string& path, const SourceMap& marks, Diagnostics& out) {
  if (value.is_number_float() && !std::isfinite(value.get<double>())) {
    out.error(marks, path, "expected a finite number, found " + std::string(std::isnan(value.get<double>()) ? ".nan" : ".inf"));
  } else if (value.is_object()) {
    for (auto it = value.begin(); it != value.end(); ++it) check_finite(it.value(), SourceMap::join(path, it.key()), marks, out);
  } else if (value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i) check_finite(value[i], SourceMap::index(path, i), marks, out);
  }
}

void check_unknown_keys(const nlohmann::json& value, const nlohmann::json& schema, const std::string& path,
                        const SourceMap& marks, Diagnostics& out) {
  if (!schema.is_object()) return;
  if (value.is_object()) {
    const bool closed = schema.contains("additionalProperties") && schema["additionalProperties"].is_boolean() &&
                        !schema["additionalProperties"].get<bool>();
    std::vector<std::string> known;
    if (schema.contains("properties"))
      for (auto it = schema["properties"].begin(); it != schema["properties"].end(); ++it) known.push_back(it.key());
    for (auto it = value.begin(); it != value.end(); ++it) {
      const std::string child = SourceMap::join(path, it.key());
      if (schema.contains("properties") && schema["properties"].contains(it.key())) {
        check_unknown_keys(it.value(), schema["properties"][it.key()], child, marks, out);
      } else if (closed) {
        out.error(marks, child, "unknown key '" + it.key() + "'; " + did_you_mean(it.key(), known));
      } else if (schema.contains("additionalProperties") && schema["additionalProperties"].is_object()) {
        check_unknown_keys(it.value(), schema["additionalProperties"], child, marks, out);
      }
    }
  } else if (value.is_array() && schema.contains("items")) {
    for (std::size_t i = 0; i < value.size(); ++i)
      check_unknown_keys(value[i], schema["items"], SourceMap::index(path, i), marks, out);
  }
}

}  // namespace

std::string resolve_schema_directory(const char* env, const std::string& executable, const std::string& relative,
                                     const std::string& built_in) {
  namespace fs = std::filesystem;
  if (env && *env) return env;
  if (!executable.empty() && !relative.empty()) {
    const fs::path beside = (fs::path(executable).parent_path() / relative).lexically_normal();
    std::error_code ec;
    if (fs::is_regular_file(beside / "pipeline.json", ec)) return beside.string();
  }
  return built_in;
}

std::string schema_directory() {
  // The executable's own path, from the kernel (not argv[0], which may be a bare name); read once.
  static const std::string executable = [] {
    std::error_code ec;
    const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
    return ec ? std::string() : p.string();
  }();
  return resolve_schema_directory(std::getenv("VIBROBED_SCHEMA_DIR"), executable, VIBROBED_SCHEMA_RELATIVE,
                                  VIBROBED_SCHEMA_DIR);
}

const nlohmann::json& load_schema(const std::string& name) {
  // Recursive: a schema that extends another loads its base under the same lock.
  static std::recursive_mutex mutex;
  static std::map<std::string, std::unique_ptr<nlohmann::json>> cache;
  static std::vector<std::string> loading;  // the chain of schemas being extended, outermost first
  std::lock_guard<std::recursive_mutex> lock(mutex);
  auto it = cache.find(name);
  if (it != cache.end()) return *it->second;
  const std::string file = schema_directory() + "/" + name;
  if (std::find(loading.begin(), loading.end(), name) != loading.end()) {
    std::string chain;
    for (const auto& l : loading) chain += l + " -> ";
    throw ConfigError("schema file " + file + ": " + kExtends + " makes a cycle: " + chain + name);
  }
  std::ifstream in(file);
  if (!in) throw ConfigError("schema file " + file + " not found (set VIBROBED_SCHEMA_DIR?)");
  auto parsed = std::make_unique<nlohmann::json>();
  try {
    in >> *parsed;
  } catch (const std::exception& e) {
    throw ConfigError("schema file " + file + " is not valid JSON: " + e.what());
  }
  if (parsed->is_object() && parsed->contains(kExtends)) {
    const nlohmann::json base_name = (*parsed)[kExtends];
    if (!base_name.is_string())
      throw ConfigError("schema file " + file + ": " + kExtends + " must name a schema file (relative to " +
                        schema_directory() + ")");
    parsed->erase(kExtends);
    loading.push_back(name);
    struct Pop {
      std::vector<std::string>& v;
      ~Pop() { v.pop_back(); }
    } pop{loading};
    nlohmann::json derived = load_schema(base_name.get<std::string>());
    derived.merge_patch(*parsed);
    *parsed = std::move(derived);
  }
  return *cache.emplace(name, std::move(parsed)).first->second;
}

std::string describe_value(const nlohmann::json& v) {
  std::string kind;
  switch (v.type()) {
    case nlohmann::json::value_t::null: return "nothing (null)";
    case nlohmann::json::value_t::boolean: kind = "boolean"; break;
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned: kind = "integer"; break;
    case nlohmann::json::value_t::number_float: kind = "number"; break;
    case nlohmann::json::value_t::string: kind = "string"; break;
    case nlohmann::json::value_t::array: return "a list of " + std::to_string(v.size()) + " items";
    case nlohmann::json::value_t::object: return "a mapping";
    default: kind = "value";
  }
  std::string text = v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return kind + " " + text;
}

std::string describe_schema(const nlohmann::json& s) {
  if (!s.is_object()) return "any value";
  if (s.contains("enum")) {
    std::string out = "one of ";
    for (std::size_t i = 0; i < s["enum"].size(); ++i) out += (i ? ", " : "") + s["enum"][i].dump();
    return out;
  }
  std::string out;
  if (s.contains("type")) {
    const auto& t = s["type"];
    if (t.is_array()) {
      for (std::size_t i = 0; i < t.size(); ++i) out += (i ? " or " : "") + t[i].get<std::string>();
    } else {
      out = t.get<std::string>();
    }
  } else {
    out = "value";
  }
  if (out == "object") out = "mapping";
  if (out == "array") out = "list";
  auto bound = [&](const char* key, const char* op) {
    if (s.contains(key) && s[key].is_number()) out += std::string(" ") + op + " " + fmt_number(s[key].get<double>());
  };
  bound("exclusiveMinimum", ">");
  bound("minimum", ">=");
  bound("exclusiveMaximum", "<");
  bound("maximum", "<=");
  if (s.contains("minItems") && s.contains("maxItems") && s["minItems"] == s["maxItems"])
    out += " of exactly " + s["minItems"].dump() + " items";
  else {
    if (s.contains("minItems")) out += " of at least " + s["minItems"].dump() + " items";
    if (s.contains("maxItems")) out += " of at most " + s["maxItems"].dump() + " items";
  }
  if (s.contains("minLength") && s["minLength"].get<int>() > 0) out += " (not empty)";
  if (s.contains("description")) out += " (" + s["description"].get<std::string>() + ")";
  return out;
}

void validate_against_schema(const nlohmann::json& value, const nlohmann::json& schema, const std::string& base_path,
                             const SourceMap& marks, Diagnostics& out) {
  check_unknown_keys(value, schema, base_path, marks, out);
  check_finite(value, base_path, marks, out);

  valijson::Validator validator;
  valijson::ValidationResults results;
  valijson::adapters::NlohmannJsonAdapter adapter(value);
  if (validator.validate(compiled(schema), adapter, &results)) return;

  valijson::ValidationResults::Error e;
  std::vector<std::pair<std::string, std::string>> seen;
  while (results.popError(e)) {
    if (is_wrapper_error(e.description)) continue;
    const auto steps = steps_of(e.context);
    const std::string path = path_of(base_path, value, steps);
    std::string msg = e.description;
    if (!msg.empty() && msg.back() == '.') msg.pop_back();
    const nlohmann::json* sub = subschema_at(schema, value, steps);
    const nlohmann::json* found = value_at(value, steps);
    if (msg.rfind("Missing required property", 0) != 0 && sub && found)
      msg = "expected " + describe_schema(*sub) + ", found " + describe_value(*found) + " [" + msg + "]";
    if (std::find(seen.begin(), seen.end(), std::make_pair(path, msg)) != seen.end()) continue;
    seen.emplace_back(path, msg);
    out.error(marks, path, msg);
  }
}

void apply_defaults(nlohmann::json& value, const nlohmann::json& schema) {
  if (!schema.is_object()) return;
  if (value.is_object() && schema.contains("properties")) {
    for (auto it = schema["properties"].begin(); it != schema["properties"].end(); ++it) {
      if (!value.contains(it.key()) && it.value().is_object() && it.value().contains("default"))
        value[it.key()] = it.value()["default"];
      if (value.contains(it.key())) apply_defaults(value[it.key()], it.value());
    }
  }
  if (value.is_object() && schema.contains("additionalProperties") && schema["additionalProperties"].is_object()) {
    for (auto it = value.begin(); it != value.end(); ++it) {
      if (schema.contains("properties") && schema["properties"].contains(it.key())) continue;
      apply_defaults(it.value(), schema["additionalProperties"]);
    }
  }
  if (value.is_array() && schema.contains("items"))
    for (auto& item : value) apply_defaults(item, schema["items"]);
}

}  // namespace vb
