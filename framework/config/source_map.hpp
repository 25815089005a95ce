#pragma once
// Where each value of a resolved pipeline came from, so every message can say file:line:col.
// Paths are written the way users write --set keys: "components.gas.dt", "points[1]".
#include <map>
#include <string>

namespace vb {

struct SourceLocation {
  std::string file;
  int line = 0;    // 1-based
  int column = 0;  // 1-based
  std::string str() const {
    if (file.empty()) return "<unknown>";
    return file + ":" + std::to_string(line) + ":" + std::to_string(column);
  }
};

class SourceMap {
 public:
  void set(const std::string& path, SourceLocation loc) { by_path_[path] = std::move(loc); }
  // The location of `path`, or of its nearest ancestor that has one.
  SourceLocation find(std::string path) const {
    while (true) {
      auto it = by_path_.find(path);
      if (it != by_path_.end()) return it->second;
      if (path.empty()) return {};
      path = parent(path);
    }
  }
  // Drop every entry at or below `path` (used when an override replaces a whole subtree).
  void erase_subtree(const std::string& path) {
    for (auto it = by_path_.begin(); it != by_path_.end();) {
      if (is_within(it->first, path)) it = by_path_.erase(it);
      else ++it;
    }
  }
  const std::map<std::string, SourceLocation>& entries() const { return by_path_; }

  static std::string parent(const std::string& path) {
    const auto cut = path.find_last_of(".[");
    return cut == std::string::npos ? std::string() : path.substr(0, cut);
  }
  static std::string join(const std::string& base, const std::string& key) {
    return base.empty() ? key : base + "." + key;
  }
  static std::string index(const std::string& base, std::size_t i) {
    return base + "[" + std::to_string(i) + "]";
  }
  static bool is_within(const std::string& p, const std::string& root) {
    if (root.empty()) return true;
    if (p.compare(0, root.size(), root) != 0) return false;
    return p.size() == root.size() || p[root.size()] == '.' || p[root.size()] == '[';
  }

 private:
  std::map<std::string, SourceLocation> by_path_;
};

}  // namespace vb
