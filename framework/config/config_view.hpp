#pragma once
// A component's validated configuration, with the source location of every key. Values are
// already checked against the component's schema and defaults are filled in, so lookups of
// schema keys succeed; semantic checks use fail() to report with file:line:col and key path.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "framework/config/choices.hpp"
#include "framework/config/source_map.hpp"
#include "framework/core/errors.hpp"

namespace vb {

class ConfigView {
 public:
  ConfigView(const nlohmann::json& node, std::string path, const SourceMap& marks)
      : node_(&node), path_(std::move(path)), marks_(&marks) {}

  bool has(const std::string& key) const { return node_->is_object() && node_->contains(key) && !(*node_)[key].is_null(); }
  const nlohmann::json& raw(const std::string& key) const;
  double number(const std::string& key) const;
  std::int64_t integer(const std::string& key) const;
  bool boolean(const std::string& key) const;
  std::string string(const std::string& key) const;
  std::vector<double> numbers(const std::string& key) const;
  std::vector<std::string> strings(const std::string& key) const;
  // The enumerated setting `key`, decoded through `table` (framework/config/choices.hpp). A value
  // the table does not know is an error naming file:line:col, the key and the known values; a
  // table that is not registered for this key is a programming error (std::logic_error).
  template <class E>
  E choice(const std::string& key, const Choices<E>& table) const {
    check_choice_table(key, table.component(), table.keys());
    const std::string value = string(key);
    if (const E* e = table.find(value)) return *e;
    fail_choice(key, value, table.names());
  }
  ConfigView child(const std::string& key) const;
  ConfigView item(std::size_t i) const;
  std::size_t size() const { return node_->size(); }
  std::vector<std::string> keys() const;

  const nlohmann::json& json() const { return *node_; }
  const std::string& path() const { return path_; }
  std::string key_path(const std::string& key) const { return SourceMap::join(path_, key); }
  SourceLocation location(const std::string& key = "") const {
    return marks_->find(key.empty() ? path_ : key_path(key));
  }
  // A file named under `key`, resolved relative to the pipeline file that set the key.
  std::string resolve_path(const std::string& key) const;

  [[noreturn]] void fail(const std::string& key, const std::string& message) const {
    throw ConfigError(location(key).str() + ": " + (key.empty() ? path_ : key_path(key)) + ": " + message);
  }

 private:
  void check_choice_table(const std::string& key, const std::string& component,
                          const std::vector<std::string>& keys) const;
  [[noreturn]] void fail_choice(const std::string& key, const std::string& value,
                                const std::vector<std::string>& names) const;

  const nlohmann::json* node_;
  std::string path_;
  const SourceMap* marks_;
};

}  // namespace vb
