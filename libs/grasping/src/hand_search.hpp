#pragma once
// One hand orientation at one sample point, slid along its approach: collision with the cloud,
// the obstacles and the ground plane; points between the fingers; antipodal contacts; reach.
#include <Eigen/Core>
#include <vector>

#include "cloud_processing.hpp"
#include "quadsag/grasping/params.hpp"
#include "shape_fit.hpp"

namespace quadsag::grasping::internal {

struct SearchContext {
  const HandGeometry* hand = nullptr;
  const GraspParams* params = nullptr;
  Eigen::Vector3d p_W_camera = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_W_robot = Eigen::Vector3d::Zero();
};

struct Contact {
  Eigen::Vector3d point_W;
  Eigen::Vector3d normal_W;
  int side;  // -1: the surface the -y finger touches, +1: the +y finger
};

struct HandCandidate {
  Eigen::Matrix3d R_WG = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_W_tcp = Eigen::Vector3d::Zero();
  double width = 0;
  double antipodal = 0;
  double score = 0;
  int points_between = 0;
  bool left_observed = false, right_observed = false;  // contacts seen (not assumed)
};

enum class Reject { kNone, kReach, kTooWide, kCollision, kFewPoints, kAntipodal };

// Whether an approach direction is one the arm can take from the robot's side (not from below,
// not back towards the robot).
bool ApproachReachable(const Eigen::Vector3d& approach_W, const Eigen::Vector3d& p_W_object,
                       const Eigen::Vector3d& p_W_robot, const CheckParams& checks);

class HandSearch {
 public:
  // Evaluates the hand with rotation R_WG whose tool centre point starts at `origin`, is
  // re-centred along y on the object and slid along x by each of the uniform `slides`.
  // On kNone fills *out with the best slide. *width_estimate is the object's extent along y in
  // the finger slab (0 if nothing was there). `contacts` (optional) receives the contacts.
  Reject Evaluate(const ProcessedCloud& cloud, const SearchContext& ctx,
                  const Eigen::Vector3d& origin, const Eigen::Matrix3d& R_WG, double slide_min,
                  double slide_step, int num_slides, HandCandidate* out, double* width_estimate,
                  std::vector<Contact>* contacts = nullptr);

  // One hand pose placed on a fitted shape, checked along its whole final path: from `sweep`
  // back along the approach (the pre-grasp) to the pose, no finger or palm may touch a cloud
  // or obstacle point, the ground or the support below the shape, or come closer than
  // `shape_clearance` to the shape itself. *points_between counts the cloud points between the
  // pads at the pose (the hand is really on the object).
  Reject CheckPose(const ProcessedCloud& cloud, const SearchContext& ctx,
                   const Eigen::Vector3d& p_W_tcp, const Eigen::Matrix3d& R_WG, double sweep,
                   const FittedShape& shape, double shape_clearance, int* points_between);

 private:
  // Contacts and antipodal quality at one slide (local_obj_ already in the re-centred G).
  bool Antipodal(const ProcessedCloud& cloud, const SearchContext& ctx, const Eigen::Matrix3d& R_WG,
                 const Eigen::Vector3d& p_W_tcp, double slide, HandCandidate* out,
                 std::vector<Contact>* contacts);

  Eigen::Matrix3Xf local_obj_, local_obs_;
  std::vector<int> collide_diff_, between_diff_;
  std::vector<int> between_points_;
};

}  // namespace quadsag::grasping::internal
