// test/grid_pattern: a grid field with a known analytic value, f = sin(x) cos(z) e^{-t},
// so output and diff tests can check exactly what was written.
#include <cmath>

#include "framework/core/component.hpp"

namespace vb::testing {
namespace {

class GridPattern final : public Component {
 public:
  GridPattern(const std::string&, const ConfigView& cfg) : dt_(cfg.number("dt")), field_(output<GridField>(cfg.string("writes"))) {
    const auto c = cfg.numbers("cells");
    grid_.cells = {int(c[0]), int(c[1]), int(c[2])};
    const auto h = cfg.numbers("spacing");
    grid_.spacing = {h[0], h[1], h[2]};
  }
  double period() const override { return dt_; }
  void setup(SetupContext& ctx) override {
    field_->allocate(grid_, 1);
    field_->units = "1";
    fill(0.0);
  }
  void advance(const StepInfo& s) override { fill(s.t_end); }

 private:
  void fill(double t) {
    for (int k = 0; k < grid_.cells[2]; ++k)
      for (int j = 0; j < grid_.cells[1]; ++j)
        for (int i = 0; i < grid_.cells[0]; ++i) {
          const auto c = grid_.cell_centre(i, j, k);
          (*field_)(i, j, k) = std::sin(100.0 * c.x()) * std::cos(100.0 * c.z()) * std::exp(-t);
        }
  }
  double dt_;
  GridSpec grid_;
  Output<GridField> field_;
};

}  // namespace
VIBROBED_REGISTER_COMPONENT(GridPattern, "test/grid_pattern", "test-only: analytic grid field");
}  // namespace vb::testing
