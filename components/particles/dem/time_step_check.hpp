#pragma once
// The set-up check of the DEM step against the contact time scales.
#include <string>

#include "components/particles/dem/material.hpp"

namespace vb::dem {

struct TimeStepReport {
  double rayleigh_time = 0.0;    // s, smallest over the materials in use (smallest radius)
  double contact_duration = 0.0; // s, Hertz, smallest over the material pairs in use
  double dt = 0.0;
  std::string message;           // the numbers, for logs and errors
};

// Smallest Rayleigh time and Hertz contact duration (at `speed`) over the particles' materials
// and radii (walls pair with every particle material); warns (spdlog) when dt > 0.2 T_R and
// throws vb::RunError when dt > T_R unless `allow_large_dt`, and always when dt > 0.4 t_c (fewer
// than 2.5 steps per contact at `speed`: tests/hard/README.md, case 1).
TimeStepReport check_time_step(const MaterialTable& materials, const std::vector<int>& particle_materials,
                               const std::vector<int>& wall_materials, double min_radius,
                               double min_mass, double dt, double speed, bool allow_large_dt);

}  // namespace vb::dem
