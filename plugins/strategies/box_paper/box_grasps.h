// box_grasps.h -- the box_paper strategy's class (Table IV), defined in box_grasps.cpp.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "primgrasp/grasp_strategy.h"
#include "primgrasp/types.h"

namespace primgrasp::box {

// Table IV: Side grasps (side_left and side_right, or side) on the fitted faces whose normal is
// within `direction_tolerance_deg` of +-v1 and not of +Z, a Top grasp on the highest face within
// it of +Z.
class BoxGraspStrategy final : public GraspStrategy {
 public:
  BoxGraspStrategy(double direction_tolerance_deg, bool clear_support)
      : clear_support_(clear_support),
        tolerance_deg_(direction_tolerance_deg),
        cos_tolerance_(std::cos(direction_tolerance_deg * M_PI / 180.0)) {}
  std::vector<std::string> labels(const std::string& /*type*/) const override {
    return {"side", "side_left", "side_right", "top"};
  }
  GraspSet generate(const PrimitiveModel& model, const Cluster& cluster,
                    const RobotAdapter& robot) const override;

 private:
  bool clear_support_;
  double tolerance_deg_;
  double cos_tolerance_;
};

}  // namespace primgrasp::box
