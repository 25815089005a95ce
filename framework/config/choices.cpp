#include "framework/config/choices.hpp"

#include <cctype>
#include <set>
#include <stdexcept>

namespace vb {
namespace {

// "a.b[2][0].c" -> {"a", "b[][]", "c"}
std::vector<std::string> segments(const std::string& path, bool drop_indices) {
  std::vector<std::string> out(1);
  for (std::size_t i = 0; i < path.size(); ++i) {
    const char c = path[i];
    if (c == '.') {
      out.emplace_back();
    } else if (c == '[' && drop_indices) {
      std::size_t j = i + 1;
      while (j < path.size() && std::isdigit(static_cast<unsigned char>(path[j]))) ++j;
      out.back() += "[]";
      i = j;  // at the closing bracket
    } else {
      out.back() += c;
    }
  }
  return out;
}

bool segment_matches(const std::string& actual, const std::string& registered) {
  if (registered.empty() || registered[0] != '*') return actual == registered;
  const auto cut = actual.find('[');
  return (cut == std::string::npos ? std::string() : actual.substr(cut)) == registered.substr(1);
}

}  // namespace

ChoiceRegistry& ChoiceRegistry::instance() {
  static ChoiceRegistry registry;
  return registry;
}

void ChoiceRegistry::add(ChoiceTableInfo info) {
  if (info.keys.empty()) throw std::logic_error("choice table of '" + info.component + "' names no key");
  for (const auto& k : info.keys)
    if (find(info.component, k))
      throw std::logic_error("choice table for '" + info.component + "' key '" + k + "' registered twice");
  const std::set<std::string> distinct(info.names.begin(), info.names.end());
  if (info.names.empty() || distinct.size() != info.names.size())
    throw std::logic_error("choice table for '" + info.component + "' key '" + info.keys[0] +
                           "' is empty or repeats a name");
  tables_.push_back(std::move(info));
}

const ChoiceTableInfo* ChoiceRegistry::find(const std::string& component, const std::string& key) const {
  for (const auto& t : tables_)
    if (t.component == component)
      for (const auto& k : t.keys)
        if (k == key) return &t;
  return nullptr;
}

bool choice_key_matches(const std::string& full_path, const std::string& registered) {
  const auto actual = segments(full_path, true), wanted = segments(registered, false);
  if (wanted.size() > actual.size()) return false;
  const std::size_t skip = actual.size() - wanted.size();
  for (std::size_t i = 0; i < wanted.size(); ++i)
    if (!segment_matches(actual[skip + i], wanted[i])) return false;
  return true;
}

std::string quoted_list(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "\"" : ", \"") + n + "\"";
  return out;
}

}  // namespace vb
