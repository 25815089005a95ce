// walls/box and walls/plate: the planes the particles see. Either may follow the scene's shaker:
// the box's floor along its normal, the box's side walls tangentially (Method 4: the plane stays,
// its surface slides vertically), the plate along its normal (Methods 3 and 4). The gas never
// reads the plate (it is DEM-only, docs/CASE.md "Plate").
#include "framework/core/component.hpp"

namespace vb {
namespace {

class BoxWalls final : public Component {
 public:
  BoxWalls(const std::string& name, const ConfigView& cfg)
      : output_(output<WallSet>(cfg.has("writes") ? cfg.string("writes") : name)), x_(cfg.numbers("x")), y_(cfg.numbers("y")),
        material_(cfg.string("material")), side_motion_(input_named_by<MotionLawPtr>(cfg, "side_motion")),
        floor_motion_(input_named_by<MotionLawPtr>(cfg, "floor_motion")) {
    if (cfg.has("floor")) floor_ = cfg.number("floor"), has_floor_ = true;
    if (cfg.has("top")) top_ = cfg.number("top"), has_top_ = true;
    if (!(x_[1] > x_[0])) cfg.fail("x", "upper bound must exceed lower bound");
    if (!(y_[1] > y_[0])) cfg.fail("y", "upper bound must exceed lower bound");
    if (has_floor_ && has_top_ && !(top_ > floor_)) cfg.fail("top", "must lie above the floor");
    if (floor_motion_.declared() && !has_floor_) cfg.fail("floor_motion", "there is no floor to move (set floor: z)");
  }
  Role role() const override { return Role::source; }
  void setup(SetupContext&) override {
    WallSet& set = *output_;
    set.walls.clear();
    const MotionLawPtr side = side_motion_.value_or(nullptr);
    auto side_wall = [&](const char* name, Eigen::Vector3d point, Eigen::Vector3d normal) {
      WallSpec w;
      w.name = std::string(name);
      w.point = point;
      w.normal = normal;
      w.motion = side;
      w.motion_axis = Eigen::Vector3d::UnitZ();  // tangential: the surface slides vertically
      w.material = material_;
      set.walls.push_back(w);
    };
    side_wall("x_min", {x_[0], 0, 0}, Eigen::Vector3d::UnitX());
    side_wall("x_max", {x_[1], 0, 0}, -Eigen::Vector3d::UnitX());
    side_wall("y_min", {0, y_[0], 0}, Eigen::Vector3d::UnitY());
    side_wall("y_max", {0, y_[1], 0}, -Eigen::Vector3d::UnitY());
    if (has_floor_) {
      WallSpec w;
      w.name = "floor";
      w.point = {0, 0, floor_};
      w.normal = Eigen::Vector3d::UnitZ();
      w.motion = floor_motion_.value_or(nullptr);
      w.material = material_;
      set.walls.push_back(w);
    }
    if (has_top_) {
      WallSpec w;
      w.name = "top";
      w.point = {0, 0, top_};
      w.normal = -Eigen::Vector3d::UnitZ();
      w.motion = side;  // the lid belongs to the container
      w.material = material_;
      set.walls.push_back(w);
    }
  }

 private:
  Output<WallSet> output_;
  std::vector<double> x_, y_;
  std::string material_;
  Input<MotionLawPtr> side_motion_, floor_motion_;
  double floor_ = 0, top_ = 0;
  bool has_floor_ = false, has_top_ = false;
};

class Plate final : public Component {
 public:
  Plate(const std::string& name, const ConfigView& cfg)
      : output_(output<WallSet>(cfg.has("writes") ? cfg.string("writes") : name)), z_(cfg.number("z")),
        material_(cfg.string("material")), motion_(input_named_by<MotionLawPtr>(cfg, "motion")) {}
  Role role() const override { return Role::source; }
  void setup(SetupContext&) override {
    WallSpec w;
    w.name = output_.name();
    w.point = {0, 0, z_};
    w.normal = Eigen::Vector3d::UnitZ();
    w.motion = motion_.value_or(nullptr);
    w.material = material_;
    w.blocks_gas = false;
    output_->walls = {w};
  }

 private:
  Output<WallSet> output_;
  double z_;
  std::string material_;
  Input<MotionLawPtr> motion_;
};

}  // namespace
VIBROBED_REGISTER_COMPONENT(BoxWalls, "walls/box", "side walls (optionally sliding with the shaker), floor and lid");
VIBROBED_REGISTER_COMPONENT(Plate, "walls/plate", "a DEM-only plate (gas passes through), fixed or moving");
}  // namespace vb
