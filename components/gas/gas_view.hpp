#pragma once
// What the gas component publishes for its readers (coupling, probes): read-only access to its
// fields, the boundary layout and the gas properties. Readers see the fields of the gas's last
// completed step, which is what a lagged read means.
#include "components/gas/gas_solver.hpp"
#include "framework/core/ports.hpp"

namespace vb {

struct GasView {
  const gas::GasFields* fields = nullptr;
  const gas::BoundaryLayout* layout = nullptr;
  gas::GasProperties properties;
  std::function<double(double)> wall_velocity_z;  // tangential side-wall velocity at t
  // The gas's split over ranks (nullptr: whole on every rank): the coupling sums the reaction of
  // the particles onto the ranks that own its nodes only, and the solid volume onto the ranks
  // whose windows read it (where nothing else reads the void fraction whole).
  const gas::RankBoxes* boxes = nullptr;
  const gas::RankBoxes* windows = nullptr;
  // Where the gas is split: the cells each rank reads from it beyond its window, a box
  // [x0, x1) x [z0, z1) per rank (every rank passes the same list; collective), so that a step
  // ends with the fields current there only (GasSolver::read_boxes); empty while split is false.
  // `reader` names the caller: each keeps its own boxes.
  std::function<void(const void* reader, const std::vector<std::array<int, 4>>&)> read_boxes;
  double wall_velocity_at(double t) const { return wall_velocity_z ? wall_velocity_z(t) : 0.0; }
};

template <> struct DataTypeName<GasView> { static constexpr const char* value = "gas"; };
// A copy of the view still looks at the solver's live fields: never a snapshot of the gas.
template <> struct CopyIsSnapshot<GasView> : std::false_type {};
template <> struct DataTypeName<gas::InterphaseExchange> { static constexpr const char* value = "interphase_exchange"; };

}  // namespace vb
