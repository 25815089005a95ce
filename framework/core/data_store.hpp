#pragma once
// Named data shared between components. Components never call each other: a writer puts its
// results into a slot, readers take them from the slot. The scheduler wires the graph from the
// names each component declares.
#include <Eigen/Core>
#include <any>
#include <map>
#include <memory>
#include <string>
#include <typeindex>
#include <vector>

#include "framework/core/errors.hpp"
#include "framework/data/grid_field.hpp"
#include "framework/data/particle_set.hpp"
#include "framework/data/scene.hpp"
#include "framework/motion/motion_law.hpp"
#include "framework/motion/vector_law.hpp"

namespace vb {

// The names users see for data types in ports and error messages.
template <class T> struct DataTypeName;
template <> struct DataTypeName<double> { static constexpr const char* value = "scalar"; };
template <> struct DataTypeName<Eigen::Vector3d> { static constexpr const char* value = "vector"; };
template <> struct DataTypeName<MotionLawPtr> { static constexpr const char* value = "motion_law"; };
template <> struct DataTypeName<VectorLawPtr> { static constexpr const char* value = "vector_law"; };
template <> struct DataTypeName<ParticleSet> { static constexpr const char* value = "particles"; };
template <> struct DataTypeName<ParticleForces> { static constexpr const char* value = "particle_forces"; };
template <> struct DataTypeName<ParticleCounts> { static constexpr const char* value = "particle_counts"; };
template <> struct DataTypeName<WallSet> { static constexpr const char* value = "walls"; };
template <> struct DataTypeName<ParticleGroup> { static constexpr const char* value = "particle_group"; };
template <> struct DataTypeName<GridField> { static constexpr const char* value = "grid_field"; };

class DataStore {
 public:
  // The slot named `name`, created default-initialised on first use. Asking for a slot with a
  // different type than it was created with is a programming error in a component and throws.
  template <class T> T& get(const std::string& name) {
    auto it = slots_.find(name);
    if (it == slots_.end()) {
      it = slots_.emplace(name, Slot{std::type_index(typeid(T)), DataTypeName<T>::value,
                                     std::make_shared<T>()})
               .first;
    }
    if (it->second.type != std::type_index(typeid(T)))
      throw RunError("data '" + name + "' is a " + it->second.type_name + ", asked for as a " +
                     DataTypeName<T>::value);
    return *static_cast<T*>(it->second.value.get());
  }
  bool contains(const std::string& name) const { return slots_.count(name) != 0; }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& [k, v] : slots_) out.push_back(k);
    return out;
  }

 private:
  struct Slot {
    std::type_index type;
    std::string type_name;
    std::shared_ptr<void> value;
  };
  std::map<std::string, Slot> slots_;
};

}  // namespace vb
