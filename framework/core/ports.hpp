#pragma once
// Typed data handles. A component declares each datum it reads or writes once, as an Input<T> or
// an Output<T> member made by Component::input / Component::output; the declaration is also the
// access. The scheduler wires the graph from these declarations and binds each handle to its
// slot before the component's set-up, so there is no second spelling of a name to get wrong, and
// no way to reach a datum that was not declared.
//
// When a handle is read. Every step of a component covers an interval [t_b, t_e]:
//   - a same-step input (Read::same_step) sees the writer's value for the end of this step: the
//     value after the writer's last step ending at t_e, or, for a writer with a longer step, the
//     writer's step that covers this one (such a writer runs at the start of its interval);
//   - a lagged input (Read::lagged) sees the writer's value from before this step began: after
//     the writer's last step that ended at or before t_b, whatever the components are called
//     and in whichever order they are declared. Where ordering alone cannot give that (a slow
//     reader of a fast writer that must run at the end of its interval), the scheduler keeps a
//     copy of the writer's value taken at t_b.
// framework/scheduler/schedule.hpp builds and checks the plan that guarantees this.
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <typeindex>

#include "framework/core/data_store.hpp"

namespace vb {

enum class Read { same_step, lagged };

// Whether a copy of T is a copy of its value (not of a view onto someone's live state). A view
// type specialises this to false; a lagged read that needs a copy of it is then refused.
template <class T> struct CopyIsSnapshot : std::is_copy_assignable<T> {};

// What the framework knows about one declared port; owned by the component, stable in memory.
struct PortRecord {
  std::string name;
  std::string type_name;  // DataTypeName<T>::value
  std::type_index type = std::type_index(typeid(void));
  bool output = false;
  Read read = Read::same_step;
  void* bound = nullptr;                                                // the slot, after binding
  std::function<void*(DataStore&, const std::string& slot)> slot_of;    // creates/finds a slot of T
  std::function<void(DataStore&, const std::string& from, const std::string& to)> copy;  // null: no snapshot
};

[[noreturn]] void throw_unbound_port(const PortRecord& rec);

template <class T> class Input {
 public:
  Input() = default;
  const T& operator*() const { return *get(); }
  const T* operator->() const { return get(); }
  const T* get() const {
    if (!rec_ || !rec_->bound) throw_unbound_port(rec_ ? *rec_ : PortRecord{});
    return static_cast<const T*>(rec_->bound);
  }
  const std::string& name() const { return rec_->name; }
  bool declared() const { return rec_ != nullptr; }
  // The value of an optional input, or `fallback` where the configuration named none.
  T value_or(T fallback) const { return declared() ? *get() : fallback; }

 private:
  friend class Component;
  explicit Input(PortRecord* rec) : rec_(rec) {}
  PortRecord* rec_ = nullptr;
};

template <class T> class Output {
 public:
  Output() = default;
  T& operator*() const { return *get(); }
  T* operator->() const { return get(); }
  T* get() const {
    if (!rec_ || !rec_->bound) throw_unbound_port(rec_ ? *rec_ : PortRecord{});
    return static_cast<T*>(rec_->bound);
  }
  const std::string& name() const { return rec_->name; }
  bool declared() const { return rec_ != nullptr; }

 private:
  friend class Component;
  explicit Output(PortRecord* rec) : rec_(rec) {}
  PortRecord* rec_ = nullptr;
};

}  // namespace vb
