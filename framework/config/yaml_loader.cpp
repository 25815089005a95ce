#include "framework/config/yaml_loader.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/mark.h>
#include <yaml-cpp/parser.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
#include <set>
#include <cstdio>
#include <sstream>

#include "framework/core/errors.hpp"

namespace vb {
namespace {

SourceLocation to_location(const std::string& file, const YAML::Mark& m) {
  return {file, m.line + 1, m.column + 1};
}

// YAML 1.2 core schema for plain scalars.
const std::regex& int_pattern() {
  static const std::regex r("[-+]?[0-9]+");
  return r;
}
const std::regex& float_pattern() {
  static const std::regex r("[-+]?(\\.[0-9]+|[0-9]+(\\.[0-9]*)?)([eE][-+]?[0-9]+)?");
  return r;
}

class JsonBuilder final : public YAML::EventHandler {
 public:
  JsonBuilder(std::string file, std::string prefix) : file_(std::move(file)), prefix_(std::move(prefix)) {}

  LoadedYaml result() {
    if (!errors_.empty()) {
      std::string msg;
      for (const auto& e : errors_) msg += e + "\n";
      msg.pop_back();
      throw ConfigError(msg);
    }
    return {std::move(root_), std::move(marks_)};
  }

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ > 1)
      errors_.push_back(to_location(file_, mark).str() + ": a pipeline file holds one YAML document, found a second");
  }
  void OnDocumentEnd() override {}
  int documents() const { return documents_; }
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    add_value(nullptr, mark, anchor, true);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    auto it = anchors_.find(anchor);
    add_value(it == anchors_.end() ? nlohmann::json() : it->second, mark, 0, false);
  }
  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                const std::string& value) override {
    if (!stack_.empty() && stack_.back().is_map && !stack_.back().have_key) {
      take_key(mark, value);
      return;
    }
    const bool quoted = tag == "!" || (tag.size() >= 4 && tag.compare(tag.size() - 4, 4, ":str") == 0);
    add_value(quoted ? nlohmann::json(value) : plain_scalar_value(value), mark, anchor, false);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open(mark, anchor, nlohmann::json::array(), false);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    open(mark, anchor, nlohmann::json::object(), true);
  }
  void OnMapEnd() override { close(); }

 private:
  struct Frame {
    nlohmann::json value;
    bool is_map = false;
    std::string path;
    YAML::anchor_t anchor = 0;
    bool have_key = false;
    bool key_is_duplicate = false;
    std::string key;
    std::map<std::string, SourceLocation> key_marks;
  };

  void take_key(const YAML::Mark& mark, const std::string& key) {
    Frame& f = stack_.back();
    f.have_key = true;
    f.key = key;
    const auto loc = to_location(file_, mark);
    auto prev = f.key_marks.find(key);
    f.key_is_duplicate = prev != f.key_marks.end();
    if (f.key_is_duplicate) {
      errors_.push_back(loc.str() + ": " + SourceMap::join(f.path, key) + ": duplicate key '" + key +
                        "' (first given at " + prev->second.str() + ")");
    } else {
      f.key_marks.emplace(key, loc);
      marks_.set(SourceMap::join(f.path, key), loc);
    }
  }

  // Path of the value about to be added in the current container.
  std::string child_path() const {
    if (stack_.empty()) return prefix_;
    const Frame& f = stack_.back();
    return f.is_map ? SourceMap::join(f.path, f.key) : SourceMap::index(f.path, f.value.size());
  }

  void open(const YAML::Mark& mark, YAML::anchor_t anchor, nlohmann::json empty, bool is_map) {
    if (!stack_.empty() && stack_.back().is_map && !stack_.back().have_key) {
      errors_.push_back(to_location(file_, mark).str() + ": " + stack_.back().path +
                        ": a key must be a plain name, found a collection");
      take_key(mark, "<collection>");
    }
    Frame f;
    f.value = std::move(empty);
    f.is_map = is_map;
    f.path = child_path();
    f.anchor = anchor;
    if (stack_.empty() || !stack_.back().is_map) marks_.set(f.path, to_location(file_, mark));
    stack_.push_back(std::move(f));
  }

  void close() {
    Frame f = std::move(stack_.back());
    stack_.pop_back();
    insert(std::move(f.value), f.anchor);
  }

  void add_value(nlohmann::json v, const YAML::Mark& mark, YAML::anchor_t anchor, bool is_null) {
    if (!stack_.empty() && stack_.back().is_map && !stack_.back().have_key) {
      // A null key (e.g. "? " or ": value") is meaningless in a pipeline.
      errors_.push_back(to_location(file_, mark).str() + ": " + stack_.back().path + ": empty key");
      take_key(mark, "<empty>");
      return;
    }
    if (!stack_.empty() && !stack_.back().is_map)
      marks_.set(child_path(), to_location(file_, mark));
    if (stack_.empty()) marks_.set(prefix_, to_location(file_, mark));
    insert(std::move(v), anchor);
    (void)is_null;
  }

  void insert(nlohmann::json v, YAML::anchor_t anchor) {
    if (anchor != 0) anchors_[anchor] = v;
    if (stack_.empty()) {
      if (documents_ <= 1) root_ = std::move(v);
      return;
    }
    Frame& f = stack_.back();
    if (f.is_map) {
      if (!f.key_is_duplicate) f.value[f.key] = std::move(v);
      f.have_key = false;
      f.key_is_duplicate = false;
    } else {
      f.value.push_back(std::move(v));
    }
  }

  std::string file_, prefix_;
  std::vector<Frame> stack_;
  nlohmann::json root_;
  SourceMap marks_;
  std::map<YAML::anchor_t, nlohmann::json> anchors_;
  std::vector<std::string> errors_;
  int documents_ = 0;
};

}  // namespace

nlohmann::json plain_scalar_value(const std::string& s) {
  if (s.empty() || s == "~" || s == "null" || s == "Null" || s == "NULL") return nullptr;
  if (s == "true" || s == "True" || s == "TRUE") return true;
  if (s == "false" || s == "False" || s == "FALSE") return false;
  if (std::regex_match(s, int_pattern())) {
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(s.c_str(), &end, 10);
    if (errno == 0 && *end == '\0') return v;
  }
  if (std::regex_match(s, float_pattern())) return std::strtod(s.c_str(), nullptr);
  if (s == ".inf" || s == ".Inf" || s == "+.inf") return std::numeric_limits<double>::infinity();
  if (s == "-.inf" || s == "-.Inf") return -std::numeric_limits<double>::infinity();
  if (s == ".nan" || s == ".NaN") return std::numeric_limits<double>::quiet_NaN();
  return s;
}

namespace {
// Pipelines are UTF-8 text (JSON Schema and the stored copy need it). The first invalid byte is
// reported where it is, instead of failing later, far from it.
void check_utf8(const std::string& text, const std::string& file) {
  int line = 1, col = 1;
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    std::size_t len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    bool ok = len > 0 && i + len <= text.size();
    for (std::size_t k = 1; ok && k < len; ++k) ok = (static_cast<unsigned char>(text[i + k]) >> 6) == 0x2;
    if (ok && len == 2) ok = c >= 0xC2;  // no overlong encodings
    if (!ok || c == 0) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", unsigned(c));
      throw ConfigError(file + ":" + std::to_string(line) + ":" + std::to_string(col) + ": not UTF-8 text (byte " + hex +
                        "); save the pipeline as UTF-8");
    }
    if (c == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
    i += len;
  }
}
}  // namespace

LoadedYaml parse_yaml(const std::string& text, const std::string& file, const std::string& prefix) {
  check_utf8(text, file);
  std::istringstream in(text);
  JsonBuilder builder(file, prefix);
  try {
    YAML::Parser parser(in);
    // One document is all a pipeline may hold; stopping at the second also avoids yaml-cpp 0.7
    // looping forever on some malformed input (an endless stream of empty documents, found by
    // fuzzing).
    while (parser.HandleNextDocument(builder) && builder.documents() < 2) {
    }
  } catch (const YAML::Exception& e) {
    throw ConfigError(to_location(file, e.mark).str() + ": invalid YAML: " + e.msg);
  }
  return builder.result();
}

LoadedYaml load_yaml_file(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(file + ": cannot open pipeline file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_yaml(ss.str(), file);
}

}  // namespace vb
