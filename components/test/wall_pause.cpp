// test/wall_pause: sleeps a fixed wall-clock time at every sampling interval, so a run of a
// few simulated steps lasts long enough, on a quiet machine or a loaded one, for a test to
// read its outputs while it writes them (tests/cli/live_reading.sh). It touches no data.
#include <chrono>
#include <thread>

#include "framework/core/component.hpp"

namespace vb::testing {
namespace {

class WallPause final : public Component {
 public:
  WallPause(const std::string&, const ConfigView& cfg) : every_(cfg.number("every")), seconds_(cfg.number("seconds")) {}
  // An observer, so it runs after the probes of its tick have written and flushed their rows.
  Role role() const override { return Role::observer; }
  double period() const override { return every_; }
  void setup(SetupContext&) override {}
  void advance(const StepInfo&) override { std::this_thread::sleep_for(std::chrono::duration<double>(seconds_)); }

 private:
  double every_, seconds_;
};

}  // namespace
VIBROBED_REGISTER_COMPONENT(WallPause, "test/wall_pause",
                            "test-only: sleeps a wall-clock time every interval (reading a run while it writes)");
}  // namespace vb::testing
