#pragma once
// Verlet neighbour lists built from cell lists, with the contacts' tangential history stored
// beside each entry (no hash map in the contact loop).
//
// Pairs: a half list, one row per free particle i holding the j > i (index order) whose surfaces
// are closer than `skin`; prescribed particles come after all free ones, so free-prescribed
// pairs sit in the free particle's row and prescribed-prescribed pairs never appear. Rows are
// sorted by j. Walls: one entry per (free particle, wall) closer than `skin`, sorted by particle.
//
// History survives rebuilds and spatial sorts: at a rebuild every stored non-zero history is
// carried over by particle identity (through the sort's permutation; by global id when loading a
// checkpoint), oriented from the lower index of the new order (xi_ji = -xi_ij).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "components/particles/dem/cell_grid.hpp"
#include "components/particles/dem/kernels/vec3.hpp"
#include "components/particles/dem/particle_store.hpp"
#include "components/particles/dem/wall.hpp"

namespace vb::dem {

// The runs of the cell bins a rebuild scans for one particle's row: the rows of cells around it,
// less the cells that hold no j > i (neighbour_list.cpp).
struct CandidateRuns {
  std::uint32_t begin[9], end[9];
  int n = 0;
};
// The rebuild's candidate scan of one particle's runs (its contract: pair_batch.hpp).
using CandidateScan = std::uint32_t (*)(const PosRad& pi, std::uint32_t i, double skin, const std::uint32_t* items,
                                        const PosRad* binned, const CandidateRuns& runs, std::uint32_t* out,
                                        std::size_t& half, std::uint32_t& touching);

struct PairHistory {
  std::uint32_t i, j;  // store indices, i < j
  Vec3 xi;  // tangential displacement of i relative to j
};
struct WallHistory {
  std::uint32_t particle;
  std::uint16_t wall;
  Vec3 xi;
};

// Wall-clock seconds of the rebuilds' phases, summed over rebuilds (where the neighbour time goes).
struct RebuildTimings {
  double histories = 0.0;  // collecting the old lists' contact histories (and renumbering them)
  double binning = 0.0;    // particles into the cell grid
  double pairs = 0.0;      // the pair rows: candidates within the skin
  double walls = 0.0;      // the wall entries
  double carry = 0.0;      // putting the histories into the new lists, reference positions, partition
};

class NeighbourList {
 public:
  // Rebuilds from the current positions. `renumber` (may be empty = identity) maps each old
  // store index to its new one after a sort. `include_prescribed` false leaves prescribed
  // particles out of the search altogether.
  void rebuild(const ParticleStore& store, const CellGrid& grid, double skin, bool include_prescribed,
               const std::vector<Wall>& walls, const std::vector<WallState>& wall_states,
               const std::vector<std::uint32_t>& renumber);

  // Empties the lists (nothing carries into the next rebuild) but keeps their memory: over ranks
  // the store is renumbered at every rebuild, and the histories come back by id (restore()).
  void forget();

  // The non-zero histories, for checkpoints and transfers.
  std::vector<PairHistory> pair_histories() const;
  std::vector<WallHistory> wall_histories() const;
  // Puts histories into the current lists; entries without a matching pair are dropped (they
  // cannot be in contact: the lists hold every pair within the skin).
  void restore(std::vector<PairHistory> pairs, std::vector<WallHistory> walls);

  // Splits the rows into `threads` blocks of about equal work, and the wall entries into blocks
  // that never split one particle's entries. The work of a row is estimated from its candidates
  // and its contacts at the build (row_work), so the split depends on the lists alone.
  void partition(int threads);

  // Pair rows, CSR over free particles.
  std::vector<std::uint32_t> row_start;
  std::vector<std::uint32_t> nbr;
  std::vector<Vec3> history;
  // Per pair entry, its row's particle i (so the pair loop can test entries across rows).
  std::vector<std::uint32_t> pair_row;
  // Per pair entry, 1 where its history may be non-zero: it touched at the last evaluation or was
  // carried or restored non-zero (0 means the history is zero of either sign). The pair loop
  // reads these bytes, not the 24-byte histories, to find the contacts that have just ended.
  std::vector<std::uint8_t> history_set;
  // Recomputes history_set from history (after a rebuild, restore(), or a direct edit of history).
  void mark_histories();
  // Wall entries.
  std::vector<std::uint32_t> wall_particle;
  std::vector<std::uint16_t> wall_index;
  std::vector<Vec3> wall_history;
  // Positions of the free particles at the build; the prescribed and wall displacements at the
  // build are kept by the solver.
  std::vector<Eigen::Vector3d> built_at;
  // Per wall, the smallest gap (Wall::gap) of a free particle left out of its candidates (>= skin;
  // infinite if none): the wall part of the rebuild test.
  std::vector<double> wall_clearance;

  // Per row: 1 + its candidates + 6 x its contacts at the build (a contact costs about six times
  // a rejected candidate in the pair loop).
  std::vector<std::uint32_t> row_work;
  // Thread blocks: rows [row_block[t], row_block[t+1]); scatters to free j >= row_block[t+1]
  // land in a private buffer of spill_extent[t] entries starting at row_block[t+1].
  int threads = 1;
  std::vector<std::uint32_t> row_block, spill_extent, wall_block;
  std::size_t n_free = 0;
  // Candidates of the last build whose surfaces were closer than half the skin (with nbr.size(),
  // the two points the skin's choice draws its line through, kernels/skin_choice.hpp).
  std::size_t candidates_half_skin = 0;
  // The candidates in the rows of the particles this store owns (all rows on one rank; over ranks
  // the ghosts' rows are left out, so that the sums over ranks count every pair once) and, of
  // those, the ones closer than half the skin.
  std::size_t own_candidates = 0, own_candidates_half_skin = 0;
  RebuildTimings timings;
  // The SIMD candidate scan of the pair rows (pair_batch.hpp), or nullptr for the scalar one;
  // both build the same lists.
  CandidateScan scan = nullptr;

 private:
  // Kept between rebuilds so that a rebuild allocates nothing in the common case: the previous
  // lists (to carry the histories from), the cell bins, and each thread's part of the rows.
  struct Lists {
    std::vector<std::uint32_t> row_start, nbr, wall_particle;
    std::vector<std::uint16_t> wall_index;
    std::vector<Vec3> history, wall_history;
  };
  struct Part {
    std::vector<std::uint32_t> nbr, len, wall_particle;
    std::vector<std::uint16_t> wall_index;
    std::vector<double> clearance;
    std::size_t pair_offset = 0, wall_offset = 0;
    std::size_t half_skin = 0, own = 0, own_half_skin = 0;
  };
  Lists old_;
  CellBins bins_;
  std::vector<Part> parts_;
};

// The histories of one rebuilt row from the same particle's previous row: history[k] is the old
// entry of neighbour nbr[k], or zero if the old row did not hold it (both rows sorted by
// neighbour index). A linear merge: no lookup structure.
// history_set (may be null) gets 1 where a non-zero history was carried.
void carry_row_histories(const std::uint32_t* old_nbr, const Vec3* old_history, std::size_t old_n,
                         const std::uint32_t* nbr, Vec3* history, std::size_t n, std::uint8_t* history_set = nullptr);

}  // namespace vb::dem
