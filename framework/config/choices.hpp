#pragma once
// Enumerated settings ("drag_law: gidaspow") decoded through a table that knows the code's own
// list of values. A table is a named constant declared once beside the code that uses the enum,
// and it registers itself with the component type and the key paths it decodes, so a test can
// check every table against the schema's `enum` (tests/unit/test_choices.cpp). A value that is
// not in the table is an error (ConfigView::choice), never a default.
//
//   const Choices<gas::DragLaw> kDragLaws{"coupling/cfd_dem", "drag_law",
//       {{"gidaspow", gas::DragLaw::gidaspow}, {"wen_yu", gas::DragLaw::wen_yu}}};
//   drag_.law = cfg.choice("drag_law", kDragLaws);
//
// Key paths are dotted and relative to the component's mapping: "solver.convection"; "x[]"
// stands for every item of the list x and "*" for every key of a mapping.
#include <initializer_list>
#include <string>
#include <vector>

namespace vb {

struct ChoiceTableInfo {
  std::string component;           // "coupling/cfd_dem"
  std::vector<std::string> keys;   // "drag_law", "void_fraction_method.method"
  std::vector<std::string> names;  // the values the code knows, in the table's order
};

class ChoiceRegistry {
 public:
  static ChoiceRegistry& instance();
  // A second table for the same component and key, or a table with a repeated name, is a
  // programming error: std::logic_error (at start-up, as tables are static constants).
  void add(ChoiceTableInfo info);
  const std::vector<ChoiceTableInfo>& tables() const { return tables_; }
  const ChoiceTableInfo* find(const std::string& component, const std::string& key) const;

 private:
  std::vector<ChoiceTableInfo> tables_;
};

// Whether the full key path of a value ("components.gas.solver.convection", "a.b[2].c") is one
// that the registered key path ("solver.convection", "b[].c", "*.c") names: the registered path
// matches the last segments of the full one.
bool choice_key_matches(const std::string& full_path, const std::string& registered);

// "\"a\", \"b\", \"c\"" for messages.
std::string quoted_list(const std::vector<std::string>& names);

template <class E>
class Choices {
 public:
  struct Entry {
    std::string name;
    E value;
  };
  Choices(std::string component, std::vector<std::string> keys, std::initializer_list<Entry> entries)
      : component_(std::move(component)), keys_(std::move(keys)), entries_(entries) {
    ChoiceRegistry::instance().add({component_, keys_, names()});
  }
  Choices(std::string component, const char* key, std::initializer_list<Entry> entries)
      : Choices(std::move(component), std::vector<std::string>{key}, entries) {}
  Choices(const Choices&) = delete;
  Choices& operator=(const Choices&) = delete;

  const E* find(const std::string& name) const {
    for (const auto& e : entries_)
      if (e.name == name) return &e.value;
    return nullptr;
  }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& e : entries_) out.push_back(e.name);
    return out;
  }
  const std::string& component() const { return component_; }
  const std::vector<std::string>& keys() const { return keys_; }

 private:
  std::string component_;
  std::vector<std::string> keys_;
  std::vector<Entry> entries_;
};

}  // namespace vb
