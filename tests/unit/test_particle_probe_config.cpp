// Configuration of the particle probes: probe/scalar_series's two forms of quantity ({data: ...}
// and {particles: ..., reduce: ...}) and probe/particle_snapshot's options. A valid pipeline with
// every form builds; each mistake is one error naming file:line:col, the key path and what to do.
#include <gtest/gtest.h>

#include "framework/config/pipeline_file.hpp"
#include "framework/scheduler/simulation.hpp"

namespace vb {
namespace {

// A 20-bead DEM writing "particles" (and "particles.contacts"); the probes follow from line kFirstLine.
const std::string kScene = R"(run: {end_time: 0.001}
components:
  gravity: {type: gravity/constant}
  box: {type: walls/box, x: [0, 0.004], y: [0, 0.004], floor: 0.0, top: 0.01, material: glass}
  bed:
    type: particles/group
    material: glass
    generate: {lo: [0, 0, 0.0005], hi: [0.004, 0.004, 0.004], diameter: {mean: 5.0e-4}, count: 20, seed: 1}
  dem:
    type: particles/dem
    dt: 1.0e-5
    groups: [bed]
    walls: [box]
    domain: {lo: [0, 0, -0.001], hi: [0.004, 0.004, 0.01]}
    materials: {glass: {youngs_modulus: 1.0e6, poisson_ratio: 0.22, restitution_normal: 0.3, restitution_tangential: 0.3, friction: 0.35}}
)";
constexpr int kFirstLine = 16;  // the line after kScene

std::string build_error(const std::string& probes) {
  try {
    Simulation sim(resolve_pipeline_text(kScene + probes, "bad.yaml"));
    sim.setup(nullptr);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "<no error>";
}

// One quantity `q` of a scalar series, on line kFirstLine + 4.
std::string quantity_error(const std::string& q) {
  return build_error("  s:\n    type: probe/scalar_series\n    every: 0.001\n    quantities:\n      q: " + q + "\n");
}
std::string at(int line_offset, int col) {
  return "bad.yaml:" + std::to_string(kFirstLine + line_offset) + ":" + std::to_string(col) + ": ";
}

TEST(ParticleProbeConfig, EveryFormOfQuantityAndSnapshotBuilds) {
  EXPECT_EQ(build_error(R"(  s:
    type: probe/scalar_series
    every: 0.001
    quantities:
      ke: {data: particles.kinetic_energy, units: J}
      n: {particles: particles, reduce: count}
      com_z: {particles: particles, reduce: centre_of_mass, component: z, kind: free, region: {lo: [0, 0, 0], hi: [0.004, 0.004, 0.002]}}
      u_x: {particles: particles, reduce: mean_velocity, component: x}
      rms: {particles: particles, reduce: rms_velocity}
      t_z: {particles: particles, reduce: granular_temperature, component: z, units: "m^2/s^2"}
      e: {particles: particles, reduce: kinetic_energy, kind: prescribed}
      top: {particles: particles, reduce: height_percentile, percentile: 95}
  snap:
    type: probe/particle_snapshot
    every: 0.0005
    angular_velocity: true
    contacts: particles.contacts
    lammps_dump: true
    region: {lo: [0, 0, 0], hi: [0.004, 0.004, 0.003]}
    kind: free
    stride: 4
)"),
            "<no error>");
}

TEST(ParticleProbeConfig, AQuantityIsEitherRecordedDataOrAReduction) {
  EXPECT_NE(quantity_error("{data: particles.kinetic_energy, particles: particles, units: J}")
                .find(at(4, 7) + "components.s.quantities.q: give either 'data' (the name of a scalar to record) or "
                                 "'particles' with 'reduce' (a reduction of that particle set), not both"),
            std::string::npos);
  EXPECT_NE(quantity_error("{units: J}").find(at(4, 7) + "components.s.quantities.q: give either"), std::string::npos);
  EXPECT_NE(quantity_error("{data: particles.kinetic_energy, units: J, kind: free}")
                .find("components.s.quantities.q.kind: belongs to a particle reduction ('particles: ...'), not to a "
                      "recorded scalar ('data: ...')"),
            std::string::npos);
  EXPECT_NE(quantity_error("{data: particles.kinetic_energy}")
                .find(at(4, 7) + "components.s.quantities.q.units: required with 'data': the SI units of the recorded scalar"),
            std::string::npos);
}

TEST(ParticleProbeConfig, AReductionSaysWhatItNeeds) {
  EXPECT_NE(quantity_error("{particles: particles}")
                .find("components.s.quantities.q.reduce: required with 'particles': one of \"count\", \"centre_of_mass\""),
            std::string::npos);
  EXPECT_NE(quantity_error("{particles: particles, reduce: centre_of_mass}")
                .find("components.s.quantities.q.component: 'reduce: centre_of_mass' needs a component: x, y or z"),
            std::string::npos);
  EXPECT_NE(quantity_error("{particles: particles, reduce: count, component: z}")
                .find(at(4, 48) + "components.s.quantities.q.component: 'reduce: count' takes no component"),
            std::string::npos);
  EXPECT_NE(quantity_error("{particles: particles, reduce: height_percentile}")
                .find("components.s.quantities.q.percentile: 'reduce: height_percentile' needs 'percentile'"),
            std::string::npos);
  EXPECT_NE(quantity_error("{particles: particles, reduce: kinetic_energy, percentile: 50}")
                .find("components.s.quantities.q.percentile: only 'reduce: height_percentile' takes a percentile"),
            std::string::npos);
  EXPECT_NE(quantity_error("{particles: particles, reduce: kinetic_energy, units: kJ}")
                .find("components.s.quantities.q.units: 'reduce: kinetic_energy' is in \"J\"; leave 'units' out or give that"),
            std::string::npos);
  EXPECT_NE(quantity_error("{particles: particles, reduce: count, region: {lo: [0, 0, 0.003], hi: [0.004, 0.004, 0.001]}}")
                .find("components.s.quantities.q.region.hi: every component must exceed 'lo'"),
            std::string::npos);
  // Enumerations and ranges come from the schema, with the allowed values.
  const std::string e = quantity_error("{particles: particles, reduce: median, percentile: 120}");
  EXPECT_NE(e.find(at(4, 33) + "components.s.quantities.q.reduce: expected one of \"count\""), std::string::npos) << e;
  EXPECT_NE(e.find("components.s.quantities.q.percentile: expected number >= 0 <= 100"), std::string::npos) << e;
  // A particle set nobody writes is the usual unwired-input error.
  EXPECT_NE(quantity_error("{particles: beads, reduce: count}").find("beads"), std::string::npos);
}

TEST(ParticleProbeConfig, SnapshotOptionsAreChecked) {
  const std::string e = build_error(R"(  snap:
    type: probe/particle_snapshot
    every: 0.001
    stride: 0
    kind: loose
)");
  EXPECT_NE(e.find(at(3, 5) + "components.snap.stride: expected integer >= 1"), std::string::npos) << e;
  EXPECT_NE(e.find(at(4, 5) + "components.snap.kind: expected one of \"all\", \"free\", \"prescribed\""), std::string::npos) << e;
  EXPECT_NE(build_error("  snap: {type: probe/particle_snapshot, every: 0.001, region: {lo: [0, 0, 0], hi: [0.004, 0, 0.003]}}\n")
                .find("components.snap.region.hi: every component must exceed 'lo'"),
            std::string::npos);
  // Contacts come from the DEM's particle_counts; a scalar of the same family is the wrong type.
  EXPECT_NE(build_error("  snap: {type: probe/particle_snapshot, every: 0.001, contacts: particles.kinetic_energy}\n")
                .find("particles.kinetic_energy"),
            std::string::npos);
}

}  // namespace
}  // namespace vb
