#include "grasp_reach_filter.hpp"

#include "quadsag/model/description.hpp"

namespace quadsag::supervisor {

GraspFilter MakeGraspReachFilter(std::shared_ptr<const model::ArmModel> arm,
                                 const arm_control::ArmControlConfig& config,
                                 const arm_control::GraspReachOptions& options) {
  return [arm, config, options](const grasp_t& g, const robot_state_t& s, std::string* why) {
    Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
    X_WB.linear() = Eigen::Quaterniond(s.quat_WB[0], s.quat_WB[1], s.quat_WB[2], s.quat_WB[3])
                        .normalized()
                        .toRotationMatrix();
    X_WB.translation() = Eigen::Vector3d(s.p_WB[0], s.p_WB[1], s.p_WB[2]);
    if (!X_WB.matrix().allFinite()) {
      *why = "robot pose is not finite";
      return false;
    }
    const model::ArmVector q_now = Eigen::Map<const model::ArmVector>(s.arm_q);
    const arm_control::GraspReachResult r =
        arm_control::CheckGraspReach(g, X_WB, *arm, config, options, &q_now);
    if (!r.reachable) *why = r.why;
    return r.reachable;
  };
}

bool LoadGraspReachFilter(const std::string& robot_file, const std::string& arm_config_file,
                          double lift_height, GraspFilter* filter, std::string* error) {
  model::RobotDescription desc;
  if (!model::LoadRobotDescription(robot_file, &desc, error)) return false;
  arm_control::ArmControlConfig config;
  if (!arm_control::LoadArmControlConfig(arm_config_file, &config, error)) return false;
  arm_control::GraspReachOptions options;
  options.lift_height = lift_height;
  *filter = MakeGraspReachFilter(std::make_shared<const model::ArmModel>(desc), config, options);
  return true;
}

}  // namespace quadsag::supervisor
