#pragma once
// The packed layer the gas benchmarks couple to (bench_gas_step, bench_gas_ranks): n beads of
// d = 0.5 mm at rest, at random (seed 1, the same on every rank) in an 11 mm layer above z = 17 mm
// of the paper's 200 x 10 mm box.
#include <Eigen/Core>
#include <random>
#include <vector>

struct PackedLayer {
  std::vector<Eigen::Vector3d> x, v;
  std::vector<double> r;
};

inline PackedLayer packed_layer(std::size_t n) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  PackedLayer b{std::vector<Eigen::Vector3d>(n), std::vector<Eigen::Vector3d>(n, Eigen::Vector3d::Zero()),
                std::vector<double>(n, 2.5e-4)};
  for (auto& p : b.x) p = Eigen::Vector3d(0.2 * u(rng), 0.01 * u(rng), 17e-3 + 11e-3 * u(rng));
  return b;
}
