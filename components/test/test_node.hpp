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
  std::vector<DataPort> reads() const override;
  std::vector<DataPort> writes() const override;
  void setup(SetupContext& ctx) override;
  void advance(const StepInfo& step) override;
  void save_state(StateArchive& a) const override;
  void load_state(const StateArchive& a) override;
  const std::vector<Record>& log() const { return log_; }

 private:
  Role role_;
  double period_;
  std::vector<std::string> inputs_, outputs_;
  double offset_;
  std::vector<const double*> in_;
  std::vector<double*> out_;
  std::vector<Record> log_;
};

}  // namespace vb::testing
