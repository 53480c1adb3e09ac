#pragma once
// The supervisor's grasp filter from the arm model: a candidate is kept when the arm reaches its
// pre-grasp, grasp and lift from the stance the grasp units will take (arm_control/grasp_reach).
#include <memory>
#include <string>

#include "quadsag/arm_control/config.hpp"
#include "quadsag/arm_control/grasp_reach.hpp"
#include "quadsag/model/arm_model.hpp"
#include "supervisor_node.hpp"

namespace quadsag::supervisor {

GraspFilter MakeGraspReachFilter(std::shared_ptr<const model::ArmModel> arm,
                                 const arm_control::ArmControlConfig& config,
                                 const arm_control::GraspReachOptions& options);

// Loads the robot description and the arm controller's config and builds the filter; false with
// *error naming the file on failure.
bool LoadGraspReachFilter(const std::string& robot_file, const std::string& arm_config_file,
                          double lift_height, GraspFilter* filter, std::string* error);

}  // namespace quadsag::supervisor
