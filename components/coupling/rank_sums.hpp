#pragma once
// The particles' reaction summed over ranks onto the ranks that own its nodes (issue 13).
//
// Each rank deposits the reaction (K, S on the three face lattices) of the particles it owns, so a
// node near the edge of a rank's particles holds a part of its sum on two or more ranks. Where the
// gas is split into slabs (gas::RankSpans), the gas reads the reaction only at the nodes it owns:
// the parts go to the owners and are added there (a reverse halo exchange: with the gas in
// x-slabs and the DEM cutting along x too, a rank sends the layers its particles reach beyond its
// slab to the neighbours that own them), instead of an allreduce of every field onto every rank.
// Each rank sends only the layers where its part is not zero, and each owner adds the parts in
// rank order, so the sums do not depend on when the messages arrive. Layers a rank does not own
// keep its own part.
#include <mpi.h>

#include <vector>

#include "components/gas/gas_solver.hpp"
#include "framework/data/grid_field.hpp"

namespace vb::gas {

// Layers [lo, hi) along an axis, in the node index of a GridField (its halo included: -halo ..
// cells + halo - 1).
struct LayerRange {
  int lo = 0, hi = 0;
  bool empty() const { return hi <= lo; }
};

// The layers of f along `axis` that hold a value other than zero (empty if none).
LayerRange nonzero_layers(const GridField& f, int axis);
// The layers of f along `axis` a rank owns under `span` (RankSpans::span[r]), within the field.
LayerRange owned_layers(const GridField& f, int axis, std::array<int, 2> span);
// The values of layers [r.lo, r.hi) of f, i fastest (the other two axes whole, halos included).
std::vector<double> pack_layers(const GridField& f, int axis, LayerRange r);
// acc (pack_layers's order over the layers `into` of a field shaped as f) += v (the same order
// over the layers `from`, which lie within `into`).
void add_packed(const GridField& f, int axis, LayerRange from, const double* v, LayerRange into, double* acc);
// Writes v (pack_layers's order over `r`) into those layers of f.
void unpack_layers(GridField& f, int axis, LayerRange r, const double* v);

// The fields summed over the ranks of comm onto the owners of their layers along spans.axis; on
// return each rank holds the total in the layers it owns. Collective over comm.
void sum_onto_owners(const std::vector<GridField*>& fields, const RankSpans& spans, MPI_Comm comm);

}  // namespace vb::gas
