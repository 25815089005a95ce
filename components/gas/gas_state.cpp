// GasSolver's checkpoints (save_state / load_state) and its check of what the coupling hands
// over (check_inputs), apart from the numerics in gas_solver.cpp.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "components/gas/gas_solver.hpp"
#include "components/gas/gas_solver_impl.hpp"
#include "framework/core/errors.hpp"

namespace vb::gas {

void GasSolver::check_inputs(double t) const {
  // What the particles hand over: a NaN or Inf here would spread through the whole field in
  // one step and then read as a step that does not converge. Name the node instead.
  // Split over ranks, a rank reads the void fraction on its window and the exchange at its own
  // nodes only (elsewhere they may be what nothing reads: another rank's part of a sum, a porous
  // zone's exchange from the gas it does not keep).
  auto scan = [&](const GridField& f, const std::string& what, bool faces) {
    const auto& g = f.grid;
    int lo[3] = {0, 0, 0}, hi[3] = {g.cells[0] - 1, g.cells[1] - 1, g.cells[2] - 1};
    (faces ? impl_->owned_nodes : impl_->window).clip(lo, hi);
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int i = lo[0]; i <= hi[0]; ++i)
          if (!std::isfinite(f(i, j, k))) {
            char buf[320];
            std::snprintf(buf, sizeof buf, "gas: non-finite %s %g at %s (%d, %d, %d) at t = %.9g s, handed over by the "
                          "particle coupling (void fraction / interphase exchange)", what.c_str(), f(i, j, k),
                          faces ? "face" : "cell", i, j, k, t);
            throw RunError(buf);
          }
  };
  scan(fields_.void_fraction, "void fraction", false);
  for (int c = 0; c < 3; ++c) {
    const std::string faces = std::string(" (") + "xyz"[c] + " faces)";
    scan(exchange_.coefficient[c], "drag coefficient K" + faces, true);
    scan(exchange_.source[c], "drag source S" + faces, true);
  }
}

// ---- checkpoint ------------------------------------------------------------------------------
// The whole arrays are stored, halos included, so nothing is recomputed on load: a restart then
// repeats the uninterrupted run operation for operation (the restart tests diff bitwise).
namespace {
constexpr std::int64_t kGasStateFormat = 1;

void get_field(const StateArchive& a, const std::string& key, GridField& f) {
  const std::vector<double>& v = a.reals(key);
  if (v.size() != f.values.size())
    throw RunError("gas checkpoint: '" + key + "' holds " + std::to_string(v.size()) + " values, this grid needs " +
                   std::to_string(f.values.size()) + " (was the checkpoint written with another grid?)");
  f.values = v;
}
}  // namespace

template <class Solver>  // GasSolver or const GasSolver: the pointers follow its constness
auto GasSolver::state_fields(Solver& g) {
  auto& m = *g.impl_;
  using Field = decltype(&g.fields_.pressure);
  std::vector<std::pair<std::string, Field>> f = {{"pressure", &g.fields_.pressure},
                                                  {"density", &g.fields_.density},
                                                  {"void_fraction", &g.fields_.void_fraction},
                                                  {"previous_void_fraction", &m.eps_old}};
  for (int c = 0; c < 3; ++c) {
    const std::string ax(1, "xyz"[c]);
    f.insert(f.end(), {{"velocity_" + ax, &g.fields_.velocity[c]},
                       {"pressure_gradient_" + ax, &g.fields_.pressure_gradient[c]},
                       {"mass_flux_" + ax, &m.flux[c]},
                       {"exchange_coefficient_" + ax, &g.exchange_.coefficient[c]},
                       {"exchange_source_" + ax, &g.exchange_.source[c]}});
  }
  return f;
}

void GasSolver::save_state(StateArchive& a, const std::string& pre) const {
  const Impl& m = *impl_;
  a.put_int(pre + "format", kGasStateFormat);
  a.put(pre + "cells", std::vector<std::int64_t>{grid_.n(0), grid_.n(1), grid_.n(2)});
  // Over ranks a rank keeps the mass fluxes current only on its window, and every step
  // recomputes them before it reads them: the file gets them whole, from the whole fields.
  std::array<GridField, 3> flux;
  if (m.ranks.distributed()) {
    flux = m.flux;
    mass_fluxes(grid_, fields_, flux);
  }
  for (const auto& [key, field] : state_fields(*this)) {
    const bool recomputed = m.ranks.distributed() && key.rfind("mass_flux_", 0) == 0;
    a.put(pre + key, recomputed ? flux[std::size_t(key.back() - 'x')].values : field->values);
  }
  // The momentum unknowns in the layout's order (i fastest), whatever order this run's rows are
  // in (x_slabs over ranks number them block by block), so the file does not depend on the split.
  for (int c = 0; c < 3; ++c) {
    std::vector<double> guess(std::size_t(m.x[c].size()));
    for (std::size_t r = 0; r < guess.size(); ++r) {
      const auto& n = m.rows[c][r];
      guess[layout_.unknown_index(c, n[0], n[1], n[2])] = m.x[c][Eigen::Index(r)];
    }
    a.put(pre + "momentum_guess_" + std::string(1, "xyz"[c]), guess);
  }
  a.put_real(pre + "dt_next", m.dt_next);
}

void GasSolver::load_state(const StateArchive& a, const std::string& pre) {
  Impl& m = *impl_;
  if (a.integer(pre + "format") != kGasStateFormat) throw RunError("gas checkpoint: unknown format version");
  const std::vector<std::int64_t>& n = a.ints(pre + "cells");
  if (n.size() != 3 || n[0] != grid_.n(0) || n[1] != grid_.n(1) || n[2] != grid_.n(2))
    throw RunError("gas checkpoint: written on another grid than this pipeline's " + std::to_string(grid_.n(0)) + " x " +
                   std::to_string(grid_.n(1)) + " x " + std::to_string(grid_.n(2)) + " cells");
  for (const auto& [key, field] : state_fields(*this)) get_field(a, pre + key, *field);
  for (int c = 0; c < 3; ++c) {
    const std::string ax(1, "xyz"[c]);
    const std::vector<double>& x = a.reals(pre + "momentum_guess_" + ax);
    if (x.size() != std::size_t(m.x[c].size())) throw RunError("gas checkpoint: momentum unknowns differ along " + ax);
    for (std::size_t r = 0; r < x.size(); ++r) {
      const auto& n = m.rows[c][r];
      m.x[c][Eigen::Index(r)] = x[layout_.unknown_index(c, n[0], n[1], n[2])];
    }
  }
  m.dt_next = a.real(pre + "dt_next");
  m.whole = true;  // the file holds the whole fields
}

}  // namespace vb::gas
