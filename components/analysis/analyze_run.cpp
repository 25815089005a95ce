#include "components/analysis/analyze_run.hpp"

#include <cmath>
#include <filesystem>
#include <ostream>

#include "components/analysis/image.hpp"
#include "components/analysis/summary.hpp"
#include "framework/core/errors.hpp"
#include "framework/io/h5.hpp"

namespace vb::analysis {
namespace fs = std::filesystem;
namespace {

struct Frames {
  std::vector<Field2D> fields;
  std::vector<double> times;
};

Frames read_frames(const std::string& file, std::string& probe) {
  auto f = io::H5File::open_read(file);
  if (probe.empty()) {
    for (const auto& g : io::list_members(f.id()))
      if (io::link_exists(f.id(), g + "/void_fraction")) {
        probe = g;
        break;
      }
    if (probe.empty()) throw ConfigError(file + ": no probe/void_fraction_map frames in this run");
  }
  if (!io::link_exists(f.id(), probe + "/void_fraction"))
    throw ConfigError(file + ": group '" + probe + "' holds no void_fraction frames");
  const auto g = io::open_group(f.id(), probe);
  const int nx = int(io::read_double_attribute(g.id(), "nx")), nz = int(io::read_double_attribute(g.id(), "nz"));
  const double x0 = io::read_double_attribute(g.id(), "x0"), z0 = io::read_double_attribute(g.id(), "z0");
  const double dx = io::read_double_attribute(g.id(), "dx"), dz = io::read_double_attribute(g.id(), "dz");
  io::Dims shape;
  const auto values = io::read_double_dataset(f.id(), probe + "/void_fraction", &shape);
  Frames out;
  out.times = io::read_double_dataset(f.id(), probe + "/time");
  const std::size_t per = std::size_t(nx) * std::size_t(nz);
  if (per == 0 || values.size() % per != 0)
    throw ConfigError(file + ": " + probe + "/void_fraction does not hold frames of nx * nz = " +
                      std::to_string(per) + " cells");
  // A run still writing may be appending a frame: use the frames whose values and time are
  // both there (the time is written last, and reads NaN until it is).
  std::size_t rows = std::min(out.times.size(), values.size() / per);
  for (std::size_t r = 0; r < rows; ++r)
    if (std::isnan(out.times[r])) rows = r;
  out.times.resize(rows);
  for (std::size_t r = 0; r < rows; ++r) {
    Field2D fr = Field2D::filled(nx, nz, x0, z0, dx, dz);
    std::copy(values.begin() + std::ptrdiff_t(r * per), values.begin() + std::ptrdiff_t((r + 1) * per), fr.values.begin());
    out.fields.push_back(std::move(fr));
  }
  return out;
}

}  // namespace

int analyze_run(const AnalyzeOptions& o, std::ostream& log) {
  const fs::path probes = fs::path(o.run_dir) / "probes.h5";
  if (!fs::exists(probes)) {
    log << "error: " << probes.string() << " not found (is " << o.run_dir << " a results directory?)\n";
    return 2;
  }
  std::string probe = o.probe;
  Frames frames;  // the run may still be writing probes.h5: a read that meets an append is made again
  io::retry_hdf5_read([&] { frames = read_frames(probes.string(), probe); });
  if (frames.fields.empty()) {
    log << "error: " << probes.string() << ": " << probe << " has no frames yet\n";
    return 2;
  }
  // Both regions must hold cells of the frames: say so, with the frames' extent, not deep in a kernel.
  const Field2D& f0 = frames.fields.front();
  for (const auto& [name, r] : {std::pair<const char*, const Region*>{"the CC region (--z-min/--z-max)", &o.cc.roi},
                                {"the bubble band (--bubble-z-min/--bubble-z-max)", &o.bubbles.roi}})
    if (cells_in(f0, *r).empty()) {
      log << "error: " << name << " z = [" << r->z_min << ", " << r->z_max << "] m holds no cell of the frames of "
          << probes.string() << ", which span z = [" << f0.z0 << ", " << f0.z0 + f0.nz * f0.dz << "] m\n";
      return 2;
    }
  const CcResult cc = correlation_protocol(frames.fields, frames.times, o.cc);
  const BubbleSequenceResult bubbles =
      analyse_bubble_sequence(frames.fields, frames.times, o.cc.t_start, o.cc.t_end, o.bubbles);

  const fs::path out = fs::path(o.run_dir) / "analysis";
  fs::create_directories(out);
  Summary s;
  s.add("run", o.run_dir);
  s.add("frames", static_cast<long long>(frames.fields.size()));
  add_correlation(s, cc, o.cc, "cc");
  add_bubbles(s, bubbles, o.bubbles, "bubbles");
  s.write(out / "summary.txt");

  {
    auto h5 = io::H5File::create((out / "analysis.h5").string(), true);
    std::vector<double> t1, t2, c;
    for (const auto& p : cc.pairs) {
      t1.push_back(p.t_first);
      t2.push_back(p.t_second);
      c.push_back(p.cc);
    }
    io::create_group(h5.id(), "cc");
    io::write_double_dataset(h5.id(), "cc/t_first", t1);
    io::write_double_dataset(h5.id(), "cc/t_second", t2);
    io::write_double_dataset(h5.id(), "cc/value", c);
    std::vector<double> seg;
    for (const auto& sg : cc.segments) seg.push_back(sg.mean);
    io::write_double_dataset(h5.id(), "cc/segment_means", seg);
    io::write_double_attribute(h5.id(), "cc_mean", cc.summary.mean);
    io::write_double_attribute(h5.id(), "cc_std", cc.summary.std_sample);
    io::write_double_attribute(h5.id(), "bubble_diameter_mean", bubbles.diameter.mean);
    io::write_double_attribute(h5.id(), "bubble_spacing_mean", bubbles.spacing.mean);
    // What `vibrobed sweep` gathers into its table: error bars and the counts behind them.
    io::write_double_attribute(h5.id(), "cc_pairs", double(cc.pairs.size()));
    io::write_double_attribute(h5.id(), "bubble_diameter_std", bubbles.diameter.std_sample);
    io::write_double_attribute(h5.id(), "bubble_count", double(bubbles.diameter.count));
    io::write_double_attribute(h5.id(), "bubble_spacing_std", bubbles.spacing.std_sample);
    io::write_double_attribute(h5.id(), "bubble_spacing_count", double(bubbles.spacing.count));
  }

  // A strip over one lag (two periods), like the paper's Figs. 3-7.
  std::vector<Field2D> strip;
  std::vector<double> strip_times;
  const double t_from = std::max(o.cc.t_start, frames.times.front());
  for (int k = 0; k < o.strip_frames; ++k) {
    const double want = t_from + o.cc.lag * k / std::max(1, o.strip_frames);
    std::size_t best = 0;
    for (std::size_t i = 0; i < frames.times.size(); ++i)
      if (std::abs(frames.times[i] - want) < std::abs(frames.times[best] - want)) best = i;
    strip.push_back(frames.fields[best]);
    strip_times.push_back(frames.times[best]);
  }
  write_png(out / "strip.png", frame_figure(strip, strip_times));

  log << s.text();
  log << "wrote " << (out / "summary.txt").string() << ", analysis.h5, strip.png\n";
  return 0;
}

}  // namespace vb::analysis
