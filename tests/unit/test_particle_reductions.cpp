// The particle selections and bed measures of probe/scalar_series and probe/particle_snapshot
// (components/probe/particle_reductions.hpp) against values worked out by hand for a set of four
// particles.
#include <gtest/gtest.h>

#include <cmath>

#include "components/probe/particle_reductions.hpp"

using namespace vb;
using namespace vb::probe;

namespace {

void add(ParticleSet& p, Eigen::Vector3d x, Eigen::Vector3d v, double m, ParticleKind kind, std::uint64_t id) {
  p.position.push_back(x);
  p.velocity.push_back(v);
  p.angular_velocity.push_back(Eigen::Vector3d::Zero());
  p.radius.push_back(0.1);
  p.mass.push_back(m);
  p.kind.push_back(std::uint8_t(kind));
  p.id.push_back(id);
  p.n_owned = p.position.size();
}

// Three free particles of masses 1, 3, 2 and a prescribed one of mass 4.
ParticleSet four() {
  ParticleSet p;
  add(p, {0, 0, 0}, {1, 0, 0}, 1.0, ParticleKind::free, 0);
  add(p, {2, 0, 0}, {3, 0, 0}, 3.0, ParticleKind::free, 1);
  add(p, {0, 4, 1}, {0, 2, 0}, 2.0, ParticleKind::free, 2);
  add(p, {0, 0, 10}, {0, 0, 5}, 4.0, ParticleKind::prescribed, 3);
  return p;
}

std::vector<std::size_t> selected(const ParticleSet& p, const ParticleFilter& f) {
  std::vector<std::size_t> s = {99};  // select_particles clears what was there
  select_particles(p, f, s);
  return s;
}

ParticleFilter free_only() {
  ParticleFilter f;
  f.kind = KindFilter::free;
  return f;
}

}  // namespace

TEST(ParticleReductions, SelectionByKindRegionAndStride) {
  const ParticleSet p = four();
  EXPECT_EQ(selected(p, ParticleFilter{}), (std::vector<std::size_t>{0, 1, 2, 3}));
  EXPECT_EQ(selected(p, free_only()), (std::vector<std::size_t>{0, 1, 2}));
  ParticleFilter f;
  f.kind = KindFilter::prescribed;
  EXPECT_EQ(selected(p, f), (std::vector<std::size_t>{3}));
  // A closed box: particle 1 sits exactly on the face x = 2 and is inside.
  ParticleFilter box;
  box.has_region = true;
  box.lo = {-1, -1, -1};
  box.hi = {2, 5, 2};
  EXPECT_EQ(selected(p, box), (std::vector<std::size_t>{0, 1, 2}));
  box.hi.x() = 1.999;
  EXPECT_EQ(selected(p, box), (std::vector<std::size_t>{0, 2}));
  // The stride goes by id, not by position in the set: ids 0 and 2 of 0..3, wherever they are.
  ParticleSet shuffled = p;
  std::swap(shuffled.id[0], shuffled.id[3]);  // index 3 now holds id 0, index 0 id 3
  ParticleFilter every_other;
  every_other.stride = 2;
  EXPECT_EQ(selected(p, every_other), (std::vector<std::size_t>{0, 2}));
  EXPECT_EQ(selected(shuffled, every_other), (std::vector<std::size_t>{2, 3}));
  // Ghosts (copies of other ranks' particles) are never selected.
  ParticleSet with_ghost = p;
  with_ghost.n_owned = 3;
  with_ghost.n_ghost = 1;
  EXPECT_EQ(selected(with_ghost, ParticleFilter{}), (std::vector<std::size_t>{0, 1, 2}));
}

// The free particles: M = 6, sum m x = (6, 8, 2), sum m v = (10, 4, 0), sum m |v|^2 = 36.
TEST(ParticleReductions, HandComputedMeasuresOfTheFreeParticles) {
  const ParticleSet p = four();
  const auto s = selected(p, free_only());
  EXPECT_DOUBLE_EQ(total_mass(p, s), 6.0);
  const Eigen::Vector3d c = centre_of_mass(p, s);
  EXPECT_DOUBLE_EQ(c.x(), 1.0);
  EXPECT_DOUBLE_EQ(c.y(), 4.0 / 3.0);
  EXPECT_DOUBLE_EQ(c.z(), 1.0 / 3.0);
  const Eigen::Vector3d u = mean_velocity(p, s);
  EXPECT_DOUBLE_EQ(u.x(), 5.0 / 3.0);
  EXPECT_DOUBLE_EQ(u.y(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(u.z(), 0.0);
  EXPECT_DOUBLE_EQ(kinetic_energy(p, s), 18.0);
  EXPECT_DOUBLE_EQ(rms_velocity(p, s, -1), std::sqrt(6.0));
  EXPECT_DOUBLE_EQ(rms_velocity(p, s, 0), std::sqrt(28.0 / 6.0));
  EXPECT_DOUBLE_EQ(rms_velocity(p, s, 2), 0.0);
  // sum m (v_x - 5/3)^2 = 4/9 + 3 (16/9) + 2 (25/9) = 102/9; sum m (v_y - 2/3)^2 = 48/9.
  EXPECT_DOUBLE_EQ(granular_temperature(p, s, 0), 102.0 / 9.0 / 6.0);
  EXPECT_DOUBLE_EQ(granular_temperature(p, s, 1), 48.0 / 9.0 / 6.0);
  EXPECT_DOUBLE_EQ(granular_temperature(p, s, 2), 0.0);
  EXPECT_DOUBLE_EQ(granular_temperature(p, s, -1), 25.0 / 27.0);
  // The split of the kinetic energy into the mean motion and the fluctuations: 29/3 + 25/3.
  EXPECT_DOUBLE_EQ(0.5 * 6.0 * u.squaredNorm() + 1.5 * 6.0 * granular_temperature(p, s, -1), kinetic_energy(p, s));
}

TEST(ParticleReductions, HeightPercentilesInterpolateBetweenOrderStatistics) {
  const ParticleSet p = four();  // z = 0, 0, 1, 10
  const auto s = selected(p, ParticleFilter{});
  EXPECT_DOUBLE_EQ(height_percentile(p, s, 0), 0.0);
  EXPECT_DOUBLE_EQ(height_percentile(p, s, 50), 0.5);    // rank 1.5: between 0 and 1
  EXPECT_DOUBLE_EQ(height_percentile(p, s, 75), 3.25);   // rank 2.25: 1 + 0.25 x 9
  EXPECT_DOUBLE_EQ(height_percentile(p, s, 90), 7.3);    // rank 2.7: 1 + 0.7 x 9
  EXPECT_DOUBLE_EQ(height_percentile(p, s, 100), 10.0);
  EXPECT_DOUBLE_EQ(height_percentile(p, {2}, 37), 1.0);  // one particle: its height
}

TEST(ParticleReductions, AnEmptySelectionHasZeroCountAndEnergyAndNoAverage) {
  const ParticleSet p = four();
  const std::vector<std::size_t> none;
  EXPECT_EQ(total_mass(p, none), 0.0);
  EXPECT_EQ(kinetic_energy(p, none), 0.0);
  EXPECT_TRUE(centre_of_mass(p, none).array().isNaN().all());
  EXPECT_TRUE(mean_velocity(p, none).array().isNaN().all());
  EXPECT_TRUE(std::isnan(rms_velocity(p, none, -1)));
  EXPECT_TRUE(std::isnan(granular_temperature(p, none, 1)));
  EXPECT_TRUE(std::isnan(height_percentile(p, none, 50)));
  ReductionSpec count;
  count.filter.has_region = true;
  count.filter.lo = {100, 100, 100};
  count.filter.hi = {101, 101, 101};
  std::vector<std::size_t> scratch;
  EXPECT_EQ(reduce_particles(p, count, scratch), 0.0);
}

// A bed moving as a whole at 1000 m/s with fluctuations of 1 mm/s: the temperature 1e-6 m^2/s^2
// survives (a one-pass <v^2> - <v>^2 would lose four of its digits to round-off).
TEST(ParticleReductions, GranularTemperatureIsNotSwampedByTheMeanMotion) {
  ParticleSet p;
  add(p, {0, 0, 0}, {1000.001, 0, 0}, 1.0, ParticleKind::free, 0);
  add(p, {0, 0, 0}, {999.999, 0, 0}, 1.0, ParticleKind::free, 1);
  const auto s = selected(p, ParticleFilter{});
  EXPECT_NEAR(granular_temperature(p, s, 0), 1e-6, 1e-14);
  EXPECT_NEAR(granular_temperature(p, s, -1), 1e-6 / 3, 1e-14);
}

TEST(ParticleReductions, ReduceDispatchesWithFilterComponentAndUnits) {
  const ParticleSet p = four();
  std::vector<std::size_t> scratch;
  auto value = [&](Reduce r, int axis, KindFilter kind, double percent = 50) {
    ReductionSpec s;
    s.reduce = r;
    s.axis = axis;
    s.percent = percent;
    s.filter.kind = kind;
    return reduce_particles(p, s, scratch);
  };
  EXPECT_EQ(value(Reduce::count, -1, KindFilter::free), 3.0);
  EXPECT_EQ(value(Reduce::count, -1, KindFilter::all), 4.0);
  EXPECT_DOUBLE_EQ(value(Reduce::centre_of_mass, 1, KindFilter::free), 4.0 / 3.0);
  EXPECT_DOUBLE_EQ(value(Reduce::centre_of_mass, 2, KindFilter::all), (2.0 + 40.0) / 10.0);
  EXPECT_DOUBLE_EQ(value(Reduce::mean_velocity, 0, KindFilter::free), 5.0 / 3.0);
  EXPECT_DOUBLE_EQ(value(Reduce::rms_velocity, -1, KindFilter::prescribed), 5.0);
  EXPECT_DOUBLE_EQ(value(Reduce::granular_temperature, -1, KindFilter::free), 25.0 / 27.0);
  EXPECT_DOUBLE_EQ(value(Reduce::kinetic_energy, -1, KindFilter::all), 18.0 + 0.5 * 4.0 * 25.0);
  EXPECT_DOUBLE_EQ(value(Reduce::height_percentile, -1, KindFilter::free, 100), 1.0);
  EXPECT_STREQ(units_of(Reduce::count), "1");
  EXPECT_STREQ(units_of(Reduce::centre_of_mass), "m");
  EXPECT_STREQ(units_of(Reduce::granular_temperature), "m^2/s^2");
  EXPECT_STREQ(units_of(Reduce::kinetic_energy), "J");
  EXPECT_EQ(component_use(Reduce::centre_of_mass), ComponentUse::required);
  EXPECT_EQ(component_use(Reduce::rms_velocity), ComponentUse::optional);
  EXPECT_EQ(component_use(Reduce::kinetic_energy), ComponentUse::none);
}
