// Typed data handles (framework/core/ports.hpp): the declaration is the access. A reader that
// asks for another type than the writer provides is refused before anything runs, naming the
// component and the datum; an output declared twice is a programming error; a handle cannot be
// read before the scheduler binds it.
#include <gtest/gtest.h>

#include "framework/config/pipeline_file.hpp"
#include "framework/scheduler/simulation.hpp"

namespace vb {
namespace {

class VectorReader final : public Component {
 public:
  VectorReader(const std::string&, const ConfigView& cfg) : in_(input<Eigen::Vector3d>(cfg.strings("reads").at(0))) {}
  double period() const override { return 1e-3; }
  void setup(SetupContext&) override {}
  Input<Eigen::Vector3d> in_;
};

class TwiceWriter final : public Component {
 public:
  TwiceWriter() {
    a_ = output<double>("x");
    b_ = output<double>("x");
  }
  void setup(SetupContext&) override {}
  Output<double> a_, b_;
};

class SharedReader final : public Component {
 public:
  SharedReader() {
    a_ = input<double>("x");
    b_ = input<double>("x");
  }
  void setup(SetupContext&) override {}
  Input<double> a_, b_;
};

TEST(Ports, WrongTypeIsRefusedNamingComponentAndDatum) {
  // test/node writes `scalar`s; a component that reads one as a `vector` cannot be wired.
  ResolvedPipeline q = resolve_pipeline_text("run: {end_time: 0.001}\ncomponents:\n  w: {type: test/node, writes: [x]}\n", "ports.yaml");
  validate_pipeline(q);
  auto writer = ComponentRegistry::instance().create("test/node", "w", ConfigView(q.value["components"]["w"], "components.w", q.marks));
  nlohmann::json reader_cfg = {{"reads", {"x"}}};
  VectorReader reader("r", ConfigView(reader_cfg, "components.r", q.marks));
  Diagnostics diag;
  build_schedule({{"w", writer.get(), "components.w", {}}, {"r", &reader, "components.r", {}}}, q.marks, diag);
  ASSERT_FALSE(diag.empty());
  std::string m;
  for (const auto& e : diag.errors()) m += e + "\n";
  EXPECT_NE(m.find("components.r"), std::string::npos) << m;
  EXPECT_NE(m.find("reads 'x' as vector, but 'w' writes it as scalar"), std::string::npos) << m;
}

TEST(Ports, AnOutputDeclaredTwiceIsAProgrammingError) { EXPECT_THROW(TwiceWriter{}, std::logic_error); }

TEST(Ports, TwoReadsOfOneDatumShareAPort) {
  SharedReader r;
  EXPECT_EQ(r.reads().size(), 1u);
}

TEST(Ports, AnUnboundHandleRefusesToBeRead) {
  SharedReader r;
  EXPECT_THROW(*r.a_, std::logic_error);
  Input<double> undeclared;
  EXPECT_FALSE(undeclared.declared());
  EXPECT_THROW(*undeclared, std::logic_error);
}

}  // namespace
}  // namespace vb
