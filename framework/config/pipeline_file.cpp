#include "framework/config/pipeline_file.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <set>
#include <sstream>

#include "framework/config/yaml_loader.hpp"
#include "framework/core/errors.hpp"

namespace vb {
namespace fs = std::filesystem;
namespace {

void copy_marks(SourceMap& to, const SourceMap& from, const std::string& root) {
  for (const auto& [p, loc] : from.entries())
    if (SourceMap::is_within(p, root)) to.set(p, loc);
}

ResolvedPipeline resolve_loaded(LoadedYaml loaded, const std::string& file, std::set<std::string>& chain,
                                std::vector<std::string>& files) {
  ResolvedPipeline out;
  out.main_file = file;
  // Errors about the document as a whole (a missing top-level key) point at its start.
  if (loaded.marks.entries().count("") == 0) loaded.marks.set("", SourceLocation{file, 1, 1});
  if (loaded.value.is_null()) loaded.value = nlohmann::json::object();
  if (!loaded.value.is_object())
    throw ConfigError(loaded.marks.find("").str() + ": a pipeline must be a mapping of keys, found " +
                      std::string(loaded.value.type_name()));
  out.value = nlohmann::json::object();
  if (loaded.value.contains("extend")) {
    nlohmann::json bases = loaded.value["extend"];
    if (bases.is_string()) bases = nlohmann::json::array({bases});
    if (!bases.is_array())
      throw ConfigError(loaded.marks.find("extend").str() + ": extend: expected a file name or a list of them");
    for (std::size_t i = 0; i < bases.size(); ++i) {
      const std::string where = loaded.marks.find(bases.size() == 1 && loaded.value["extend"].is_string()
                                                      ? "extend" : SourceMap::index("extend", i)).str();
      if (!bases[i].is_string()) throw ConfigError(where + ": extend: expected a file name");
      fs::path base = fs::path(bases[i].get<std::string>());
      if (base.is_relative()) base = fs::path(file).parent_path() / base;
      const std::string key = fs::weakly_canonical(base).string();
      if (chain.count(key)) throw ConfigError(where + ": extend: '" + base.string() + "' extends itself (cycle)");
      if (!fs::exists(base)) throw ConfigError(where + ": extend: file '" + base.string() + "' not found");
      chain.insert(key);
      ResolvedPipeline parent = resolve_loaded(load_yaml_file(base.string()), base.string(), chain, files);
      chain.erase(key);
      merge_into(out.value, out.marks, parent.value, parent.marks);
    }
    loaded.value.erase("extend");
  }
  merge_into(out.value, out.marks, loaded.value, loaded.marks);
  files.push_back(file);
  return out;
}

// "a.b[2].c" -> {"a", "b", "[2]", "c"}
std::vector<std::string> split_key_path(const std::string& path, const std::string& where) {
  std::vector<std::string> parts;
  std::string cur;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const char c = path[i];
    if (c == '.') {
      if (cur.empty() && (parts.empty() || parts.back().front() != '['))
        throw ConfigError(where + ": empty key in path '" + path + "'");
      if (!cur.empty()) parts.push_back(cur);
      cur.clear();
    } else if (c == '[') {
      if (!cur.empty()) parts.push_back(cur);
      cur.clear();
      const auto close = path.find(']', i);
      if (close == std::string::npos) throw ConfigError(where + ": unclosed '[' in '" + path + "'");
      parts.push_back(path.substr(i, close - i + 1));
      i = close;
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) parts.push_back(cur);
  if (parts.empty()) throw ConfigError(where + ": empty key path");
  return parts;
}

void apply_override(ResolvedPipeline& p, const std::string& text) {
  const std::string where = "command line (--set " + text + ")";
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError(where + ": expected --set path.to.key=value");
  const std::string key_path = text.substr(0, eq);
  const auto parts = split_key_path(key_path, where);
  std::string user_path;
  for (const auto& part : parts) user_path = part.front() == '[' ? user_path + part : SourceMap::join(user_path, part);
  LoadedYaml v = parse_yaml(text.substr(eq + 1), where, user_path);

  nlohmann::json* node = &p.value;
  std::string path;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    const auto& part = parts[i];
    if (part.front() == '[') {
      const std::size_t idx = std::stoul(part.substr(1, part.size() - 2));
      if (!node->is_array() || idx >= node->size())
        throw ConfigError(where + ": '" + path + "' has no item " + part);
      node = &(*node)[idx];
      path = SourceMap::index(path, idx);
    } else {
      if (node->is_null()) *node = nlohmann::json::object();
      if (!node->is_object()) throw ConfigError(where + ": '" + path + "' is not a mapping, cannot set '" + part + "'");
      node = &(*node)[part];
      path = SourceMap::join(path, part);
    }
  }
  const auto& last = parts.back();
  p.marks.erase_subtree(user_path);
  if (last.front() == '[') {
    const std::size_t idx = std::stoul(last.substr(1, last.size() - 2));
    if (!node->is_array() || idx >= node->size())
      throw ConfigError(where + ": '" + path + "' has no item " + last);
    (*node)[idx] = v.value;
  } else {
    if (node->is_null()) *node = nlohmann::json::object();
    if (!node->is_object()) throw ConfigError(where + ": '" + path + "' is not a mapping");
    if (v.value.is_null()) node->erase(last);
    else (*node)[last] = v.value;
  }
  copy_marks(p.marks, v.marks, user_path);
}

void emit(YAML::Emitter& out, const nlohmann::json& v) {
  switch (v.type()) {
    case nlohmann::json::value_t::object:
      out << YAML::BeginMap;
      for (auto it = v.begin(); it != v.end(); ++it) {
        out << YAML::Key << it.key() << YAML::Value;
        emit(out, it.value());
      }
      out << YAML::EndMap;
      break;
    case nlohmann::json::value_t::array: {
      bool flat = true;
      for (const auto& x : v) flat = flat && x.is_primitive();
      if (flat) out << YAML::Flow;
      out << YAML::BeginSeq;
      for (const auto& x : v) emit(out, x);
      out << YAML::EndSeq;
      break;
    }
    case nlohmann::json::value_t::string: {
      const auto& s = v.get_ref<const std::string&>();
      // Quote strings that would otherwise read back as numbers, booleans or null.
      if (!plain_scalar_value(s).is_string()) out << YAML::DoubleQuoted;
      out << s;
      break;
    }
    case nlohmann::json::value_t::null: out << YAML::Null; break;
    case nlohmann::json::value_t::boolean: out << v.get<bool>(); break;
    case nlohmann::json::value_t::number_float: {
      std::ostringstream s;
      s.precision(17);
      s << v.get<double>();
      std::string t = s.str();
      if (t.find_first_of(".eEn") == std::string::npos) t += ".0";  // stay a float on re-read
      out << t;
      break;
    }
    default: out << v.dump();
  }
}

}  // namespace

void merge_into(nlohmann::json& base, SourceMap& base_marks, const nlohmann::json& over, const SourceMap& over_marks,
                const std::string& path) {
  if (!over.is_object() || !base.is_object()) {
    base_marks.erase_subtree(path);
    base = over;
    copy_marks(base_marks, over_marks, path);
    return;
  }
  if (over_marks.entries().count(path)) base_marks.set(path, over_marks.find(path));
  for (auto it = over.begin(); it != over.end(); ++it) {
    const std::string child = SourceMap::join(path, it.key());
    if (it.value().is_null()) {  // null deletes: a method can drop a scene's component
      // The null stays as the deletion's marker: inside a file that is itself extended, the
      // deletion must also reach the files merged before it (its siblings in the extending
      // file's list). strip_deletions removes the markers once the whole chain is merged.
      base[it.key()] = nullptr;
      base_marks.erase_subtree(child);
      continue;
    }
    if (!base.contains(it.key())) {
      base[it.key()] = it.value();
      base_marks.erase_subtree(child);
      copy_marks(base_marks, over_marks, child);
    } else {
      merge_into(base[it.key()], base_marks, it.value(), over_marks, child);
    }
  }
}

namespace {

// The nulls merge_into kept for deletions, removed once every file is merged (a null in the
// final pipeline would read as a key that is there).
void strip_deletions(nlohmann::json& v) {
  if (!v.is_object()) return;
  for (auto it = v.begin(); it != v.end();) {
    if (it.value().is_null()) {
      it = v.erase(it);
    } else {
      strip_deletions(it.value());
      ++it;
    }
  }
}

// The merged chain as the run sees it: no deletion markers, the files read, then the overrides.
ResolvedPipeline finish(ResolvedPipeline p, std::vector<std::string> files, const std::vector<std::string>& overrides) {
  strip_deletions(p.value);
  p.files = std::move(files);
  for (const auto& o : overrides) apply_override(p, o);
  return p;
}

}  // namespace

ResolvedPipeline resolve_pipeline(const std::string& file, const std::vector<std::string>& overrides) {
  if (!fs::exists(file)) throw ConfigError(file + ": pipeline file not found");
  std::set<std::string> chain{fs::weakly_canonical(file).string()};
  std::vector<std::string> files;
  ResolvedPipeline p = resolve_loaded(load_yaml_file(file), file, chain, files);  // fills `files`
  return finish(std::move(p), std::move(files), overrides);
}

ResolvedPipeline resolve_pipeline_text(const std::string& text, const std::string& name,
                                       const std::vector<std::string>& overrides) {
  std::set<std::string> chain;
  std::vector<std::string> files;
  ResolvedPipeline p = resolve_loaded(parse_yaml(text, name), name, chain, files);  // fills `files`
  return finish(std::move(p), std::move(files), overrides);
}

std::string to_yaml(const nlohmann::json& value) {
  YAML::Emitter out;
  emit(out, value);
  return std::string(out.c_str()) + "\n";
}

}  // namespace vb
