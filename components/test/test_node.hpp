#pragma once
#include <vector>

#include "framework/core/component.hpp"

namespace vb::testing {

class TestNode final : public Component {
 public:
  struct Record {
    double t_begin, t_end;
    std::int64_t step;
    std::vector<double> inputs;
  };
  TestNode(const std::string& name, const ConfigView& cfg);
  Role role() const override { return role_; }
  double period() const override { return period_; }
  void setup(SetupContext& ctx) override;
  void advance(const StepInfo& step) override;
  void save_state(StateArchive& a) const override;
  void load_state(const StateArchive& a) override;
  const std::vector<Record>& log() const { return log_; }

 private:
  Role role_;
  double period_;
  double offset_;
  double fail_at_ = -1.0;  // a RunError in the step that reaches this time (< 0: never)
  std::vector<Input<double>> in_;
  std::vector<Output<double>> out_;
  std::vector<Record> log_;
};

}  // namespace vb::testing
