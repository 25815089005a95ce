#pragma once
// The particles' reaction summed over ranks onto the ranks that own its nodes (issue 13).
//
// Each rank deposits the reaction (K, S on the three face lattices) of the particles it owns, so a
// node near the edge of a rank's particles holds a part of its sum on two or more ranks. Where the
// gas is split over ranks (gas::RankBoxes), the gas reads the reaction only at the nodes it owns:
// the parts go to the owners and are added there (a reverse halo exchange: with the gas cut as
// the DEM cuts its box, a rank sends the nodes its particles reach beyond its box to the
// neighbours that own them), instead of an allreduce of every field onto every rank. Each rank
// sends only the box of nodes where its part is not zero, cut to each owner's box, and each owner
// adds the parts in rank order, so the sums do not depend on when the messages arrive. Nodes a
// rank does not own keep its own part. The solid volume of the void fraction goes the same way
// onto the ranks whose gas windows read it.
#include <mpi.h>

#include <array>
#include <vector>

#include "components/gas/gas_solver.hpp"
#include "framework/data/grid_field.hpp"

namespace vb::gas {

// Nodes [lo[d], hi[d]) along each axis d, in the node index of a GridField (its halo included:
// -halo .. cells + halo - 1).
struct NodeBox {
  std::array<int, 3> lo{0, 0, 0}, hi{0, 0, 0};
  bool empty() const { return hi[0] <= lo[0] || hi[1] <= lo[1] || hi[2] <= lo[2]; }
  std::size_t size() const;
};
NodeBox overlap(const NodeBox& a, const NodeBox& b);  // empty (all zero) if they do not meet

// The smallest box holding every node of f with a value other than zero (empty if none).
NodeBox nonzero_box(const GridField& f);
// The nodes of f a rank owns under `box` (RankBoxes::box[r]), within the field.
NodeBox owned_box(const GridField& f, const std::array<std::array<int, 2>, 3>& box);
// The values of f in box b, i fastest.
std::vector<double> pack_box(const GridField& f, const NodeBox& b);
// acc (pack_box's order over the box `into` of a field shaped as f) += v (the same order over
// the box `from`, which lies within `into`).
void add_packed(const GridField& f, const NodeBox& from, const double* v, const NodeBox& into, double* acc);
// Writes v (pack_box's order over b) into those nodes of f.
void unpack_box(GridField& f, const NodeBox& b, const double* v);

// The fields summed over the ranks of comm onto the nodes of each rank's box in `boxes` (the
// nodes it owns, or the window it reads: the boxes may overlap); on return each rank holds the
// total in its box. Collective over comm.
void sum_onto_boxes(const std::vector<GridField*>& fields, const RankBoxes& boxes, MPI_Comm comm);

}  // namespace vb::gas
