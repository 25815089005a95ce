// Pearson CC (paper eq. 12) and the paper's CC protocol (components/analysis).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "components/analysis/correlation.hpp"

using namespace vb::analysis;

namespace {

// 50 × 40 cells of 2 mm (x 0–100 mm, z 0–80 mm); the region z = 20–60 mm holds 20 rows, 1000 cells.
constexpr int kNx = 50, kNz = 40;
const Region kRoi{0.020, 0.060};
constexpr double kRoiCells = 1000.0;

Field2D noise_field(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.4, 1.0);
  Field2D f = Field2D::filled(kNx, kNz, 0.0, 0.0, 0.002, 0.002);
  for (auto& v : f.values) v = u(rng);
  return f;
}

CcProtocol protocol() {
  CcProtocol p;  // the paper's lag, window and segments
  p.roi = kRoi;
  return p;
}

}  // namespace

TEST(AnalysisCorrelation, IdenticalFieldsGiveExactlyOne) {
  std::mt19937_64 rng(1);
  for (int n = 0; n < 20; ++n) {
    const Field2D a = noise_field(rng);
    EXPECT_EQ(correlation_coefficient(a, a, kRoi), 1.0);
  }
}

TEST(AnalysisCorrelation, FieldAndItsNegativeGiveExactlyMinusOne) {
  std::mt19937_64 rng(2);
  for (int n = 0; n < 20; ++n) {
    const Field2D a = noise_field(rng);
    Field2D b = a;
    for (auto& v : b.values) v = -v;
    EXPECT_EQ(correlation_coefficient(a, b, kRoi), -1.0);
  }
}

TEST(AnalysisCorrelation, AffineMapOfAFieldCorrelatesFully) {
  std::mt19937_64 rng(3);
  const Field2D a = noise_field(rng);
  Field2D b = a;
  for (auto& v : b.values) v = 0.5 * v + 0.2;
  EXPECT_NEAR(correlation_coefficient(a, b, kRoi), 1.0, 1e-14);
}

TEST(AnalysisCorrelation, IndependentNoiseIsUncorrelatedWithinFourSigma) {
  // For independent fields of N cells CC has mean 0 and standard deviation 1/sqrt(N − 1), and is
  // close to normal: |CC| < 4/sqrt(N) fails with probability 6e-5 per pair. The seed is fixed,
  // so the test is deterministic; the bound says the value is what chance alone would give.
  std::mt19937_64 rng(4);
  const double bound = 4.0 / std::sqrt(kRoiCells);
  double sum = 0.0;
  const int pairs = 50;
  for (int n = 0; n < pairs; ++n) {
    const double cc = correlation_coefficient(noise_field(rng), noise_field(rng), kRoi);
    EXPECT_LT(std::abs(cc), bound);
    sum += cc;
  }
  EXPECT_LT(std::abs(sum / pairs), 4.0 / std::sqrt(kRoiCells * pairs));
}

TEST(AnalysisCorrelation, OnlyTheRegionOfInterestCounts) {
  std::mt19937_64 rng(5);
  const Field2D a = noise_field(rng);
  Field2D b = noise_field(rng);
  const CellBox box = cells_in(a, kRoi);
  for (int k = box.k_begin; k < box.k_end; ++k)
    for (int i = 0; i < kNx; ++i) b(k, i) = a(k, i);
  EXPECT_EQ(correlation_coefficient(a, b, kRoi), 1.0);
  EXPECT_LT(correlation_coefficient(a, b, Region{}), 0.8);
}

TEST(AnalysisCorrelation, UniformFieldIsUndefinedAndMismatchedGridsThrow) {
  std::mt19937_64 rng(6);
  const Field2D a = noise_field(rng);
  const Field2D flat = Field2D::filled(kNx, kNz, 0.0, 0.0, 0.002, 0.002, 0.6);
  EXPECT_TRUE(std::isnan(correlation_coefficient(a, flat, kRoi)));
  Field2D rounded = flat;  // uniform up to rounding: no pattern either
  for (std::size_t n = 0; n < rounded.values.size(); n += 3) rounded.values[n] = std::nextafter(0.6, 1.0);
  EXPECT_TRUE(std::isnan(correlation_coefficient(a, rounded, kRoi)));
  const Field2D other = Field2D::filled(kNx, kNz, 0.001, 0.0, 0.002, 0.002);
  EXPECT_THROW(correlation_coefficient(a, other, kRoi), std::invalid_argument);
  EXPECT_THROW(correlation_coefficient(a, a, Region{1.0, 2.0}), std::invalid_argument);
  const std::vector<double> x{1, 2, 3}, y{1, 2};
  EXPECT_THROW(pearson(x, y), std::invalid_argument);
}

namespace {
// Frames every 0.02 s for 0–8 s (as the case writes them), built from the tick so the times
// carry the rounding of n × 0.02 that real output files have.
struct Sequence {
  std::vector<Field2D> frames;
  std::vector<double> times;
};

Sequence periodic_sequence() {
  // 20 frames per 0.4 s: frame n is pattern n mod 20, so frames 0.4 s apart are identical.
  std::mt19937_64 rng(7);
  std::vector<Field2D> patterns;
  for (int p = 0; p < 20; ++p) patterns.push_back(noise_field(rng));
  Sequence s;
  for (int n = 0; n <= 400; ++n) {
    s.frames.push_back(patterns[n % 20]);
    s.times.push_back(n * 0.02);
  }
  return s;
}

Sequence noise_sequence() {
  std::mt19937_64 rng(8);
  Sequence s;
  for (int n = 0; n <= 400; ++n) {
    s.frames.push_back(noise_field(rng));
    s.times.push_back(n * 0.02);
  }
  return s;
}
}  // namespace

TEST(AnalysisCcProtocol, PeriodicSequenceGivesOneWithZeroSpread) {
  const Sequence s = periodic_sequence();
  const CcResult r = correlation_protocol(s.frames, s.times, protocol());
  // Frames at t = 2.00 … 8.00 are in the window; earlier frames t = 2.00 … 7.60 have partners.
  EXPECT_EQ(r.frames_in_window, 301u);
  EXPECT_EQ(r.pairs.size(), 281u);
  EXPECT_EQ(r.skipped_no_partner, 0u);
  EXPECT_EQ(r.skipped_degenerate, 0u);
  EXPECT_NEAR(r.match_tolerance_used, 0.01, 1e-12);
  ASSERT_EQ(r.segments.size(), 3u);
  EXPECT_EQ(r.segments[0].pairs, 100u);  // t = 2.00 … 3.98
  EXPECT_EQ(r.segments[1].pairs, 100u);  // t = 4.00 … 5.98
  EXPECT_EQ(r.segments[2].pairs, 81u);   // t = 6.00 … 7.60
  for (const auto& seg : r.segments) EXPECT_EQ(seg.mean, 1.0);
  for (const auto& p : r.pairs) EXPECT_EQ(p.second - p.first, 20u);
  EXPECT_EQ(r.summary.count, 3u);
  EXPECT_EQ(r.summary.mean, 1.0);
  EXPECT_EQ(r.summary.std_sample, 0.0);
  EXPECT_EQ(r.summary.std_population, 0.0);
}

TEST(AnalysisCcProtocol, NoiseSequenceGivesZeroWithinStatisticalBound) {
  // Each CC has sd 1/sqrt(N); pairs of independent frames are uncorrelated with one another
  // (even when they share a frame), so a segment mean over m pairs has sd 1/sqrt(N m).
  const Sequence s = noise_sequence();
  const CcResult r = correlation_protocol(s.frames, s.times, protocol());
  ASSERT_EQ(r.summary.count, 3u);
  for (const auto& seg : r.segments)
    EXPECT_LT(std::abs(seg.mean), 4.0 / std::sqrt(kRoiCells * double(seg.pairs)));
  EXPECT_LT(std::abs(r.summary.mean), 4.0 / std::sqrt(kRoiCells * double(r.pairs.size())));
  EXPECT_LT(r.summary.std_sample, 4.0 / std::sqrt(kRoiCells * 81.0));
  EXPECT_GT(r.summary.std_sample, 0.0);
  // sample / population = sqrt(n / (n − 1)) for n = 3 segments
  EXPECT_NEAR(r.summary.std_sample / r.summary.std_population, std::sqrt(1.5), 1e-12);
}

TEST(AnalysisCcProtocol, MissingFrameSkipsAndCountsThePairThatNeededIt) {
  Sequence s = periodic_sequence();
  // Drop t = 3.00 s (n = 150): t = 2.60 loses its partner, and t = 3.00 is no earlier frame.
  s.frames.erase(s.frames.begin() + 150);
  s.times.erase(s.times.begin() + 150);
  const CcResult r = correlation_protocol(s.frames, s.times, protocol());
  EXPECT_EQ(r.skipped_no_partner, 1u);
  EXPECT_EQ(r.pairs.size(), 279u);
  EXPECT_EQ(r.segments[0].pairs, 98u);
  EXPECT_EQ(r.summary.mean, 1.0);
}

TEST(AnalysisCcProtocol, JitteredTimesPairWithTheNearestFrame) {
  Sequence s = periodic_sequence();
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> jitter(-0.004, 0.004);  // < a quarter interval
  // The last frame (8.00 s) stays put so that no partner jitters out of the window.
  for (std::size_t n = 0; n + 1 < s.times.size(); ++n) s.times[n] += jitter(rng);
  const CcResult r = correlation_protocol(s.frames, s.times, protocol());
  EXPECT_EQ(r.skipped_no_partner, 0u);
  for (const auto& p : r.pairs) EXPECT_EQ(p.second - p.first, 20u);
  EXPECT_EQ(r.summary.mean, 1.0);
}

TEST(AnalysisCcProtocol, SamplingThatMissesTheLagUsesFramesWithinHalfAnInterval) {
  // Frames every 0.03 s: 0.4 s is 13.33 intervals, so no pair is exactly 0.4 s apart.
  std::mt19937_64 rng(10);
  std::vector<Field2D> frames;
  std::vector<double> times;
  for (int n = 0; n * 0.03 <= 8.0 + 1e-9; ++n) {
    frames.push_back(noise_field(rng));
    times.push_back(n * 0.03);
  }
  const CcResult r = correlation_protocol(frames, times, protocol());
  EXPECT_NEAR(r.match_tolerance_used, 0.015, 1e-12);
  EXPECT_EQ(r.skipped_no_partner, 0u);
  EXPECT_GT(r.pairs.size(), 150u);
  for (const auto& p : r.pairs) EXPECT_LE(std::abs(p.t_second - p.t_first - 0.4), 0.015 + 1e-9);
  // An explicit tolerance tighter than the mismatch skips those pairs instead.
  CcProtocol tight = protocol();
  tight.match_tolerance = 0.005;
  const CcResult rt = correlation_protocol(frames, times, tight);
  EXPECT_GT(rt.skipped_no_partner, 0u);
  EXPECT_EQ(rt.skipped_no_partner + rt.pairs.size(), r.pairs.size());
}

TEST(AnalysisCcProtocol, LagWindowAndSegmentsAreConfigurable) {
  // Pattern repeats every 0.4 s, so a lag of one period (0.2 s) is uncorrelated noise and a lag
  // of 0.8 s repeats exactly.
  const Sequence s = periodic_sequence();
  CcProtocol p = protocol();
  p.lag = 0.8;
  p.t_start = 1.0;
  p.t_end = 5.0;
  p.segments = 4;
  const CcResult r = correlation_protocol(s.frames, s.times, p);
  EXPECT_EQ(r.segments.size(), 4u);
  EXPECT_EQ(r.pairs.size(), 161u);  // t = 1.00 … 4.20
  EXPECT_EQ(r.summary.count, 4u);
  EXPECT_EQ(r.summary.mean, 1.0);
  p.lag = 0.2;
  const CcResult half = correlation_protocol(s.frames, s.times, p);
  // Only 10 distinct pattern pairs (p, p + 10 mod 20) occur, so the mean is over 10 values.
  EXPECT_GT(half.pairs.size(), 150u);
  EXPECT_LT(std::abs(half.summary.mean), 4.0 / std::sqrt(kRoiCells * 10.0));
}

TEST(AnalysisCcProtocol, DegenerateFramesAreCountedAndBadInputThrows) {
  Sequence s = periodic_sequence();
  for (auto& v : s.frames[200].values) v = 0.5;  // t = 4.00: uniform, CC undefined
  const CcResult r = correlation_protocol(s.frames, s.times, protocol());
  EXPECT_EQ(r.skipped_degenerate, 2u);  // (3.60, 4.00) and (4.00, 4.40)
  EXPECT_EQ(r.pairs.size(), 279u);

  std::vector<double> times = s.times;
  std::swap(times[10], times[11]);
  EXPECT_THROW(correlation_protocol(s.frames, times, protocol()), std::invalid_argument);
  times.pop_back();
  EXPECT_THROW(correlation_protocol(s.frames, times, protocol()), std::invalid_argument);
  CcProtocol bad = protocol();
  bad.segments = 0;
  EXPECT_THROW(correlation_protocol(s.frames, s.times, bad), std::invalid_argument);
}
