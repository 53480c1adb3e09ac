#pragma once
// Kinematics and dynamics of the 7-DoF arm (Kinova Gen3 + gripper payload) built from the
// robot description. Every per-tick function works on fixed-size Eigen types and does not
// allocate; the model is immutable after construction except for gravity and the payload.
//
// Frames: A = arm base (base_link), B = trunk (X_BA from trunk.yaml), W = world (X_WB given).
// Gravity is given in A, so a pitched or rolled base is handled by rotating g_W into A.
#include <array>
#include <string>

#include "quadsag/model/description.hpp"
#include "quadsag/model/types.hpp"

namespace quadsag::model {

// Frames the model knows. kJointN is joint N's frame after its rotation, i.e. the frame of
// joint N's child link (1-based names as in the vendor files).
enum class ArmFrame : int {
  kJoint1 = 0,
  kJoint2,
  kJoint3,
  kJoint4,
  kJoint5,
  kJoint6,
  kJoint7,
  kWrist,        // = joint 6 frame (the point the decoupled controller's joints 1, 2, 4 move)
  kBracelet,     // = joint 7 frame (the bracelet link, the flange's link)
  kEndEffector,  // vendor end_effector frame (flange interface, z out of the flange)
  kToolCentre,   // gripper tool centre point: EE + tool_centre_offset, EE orientation
  kCamera,       // colour camera optical frame (z forward, x right, y down)
  kCount
};
inline constexpr int kArmFrameCount = static_cast<int>(ArmFrame::kCount);
const char* ArmFrameName(ArmFrame frame);

// All body and frame poses at one configuration, relative to A.
struct ArmKinematics {
  ArmVector q = ArmVector::Zero();
  // X_AL[0] is the base link (identity), X_AL[i] the child link of joint i (1..7).
  std::array<Eigen::Isometry3d, kArmDof + 1> X_AL;
  std::array<Eigen::Isometry3d, kArmFrameCount> X_AF;
  const Eigen::Isometry3d& pose(ArmFrame f) const { return X_AF[static_cast<int>(f)]; }
};

// Joint subsets for the decoupled controllers and for IK (bit i = joint i + 1).
using JointMask = unsigned;
inline constexpr JointMask kAllJoints = 0x7f;
inline constexpr JointMask kWristPlacementJoints = 0b0001011;    // joints 1, 2, 4
inline constexpr JointMask kWristOrientationJoints = 0b1110000;  // joints 5, 6, 7

struct IkTarget {
  enum class Kind { kPose, kPosition };
  ArmFrame frame = ArmFrame::kToolCentre;
  Kind kind = Kind::kPose;
  Eigen::Isometry3d X_AF =
      Eigen::Isometry3d::Identity();  // desired pose (position only: .translation())
  JointMask joints = kAllJoints;      // joints the solver may move; the others keep the seed value
};

struct IkOptions {
  int max_iterations = 300;
  double damping = 0.05;                // DLS lambda (m, rad mixed)
  double position_tolerance = 1e-4;     // m
  double orientation_tolerance = 1e-3;  // rad
  double max_step = 0.25;               // rad per iteration for any joint
  int stall_iterations = 40;            // no 1 % improvement for this long: unreachable
  bool IsValid(std::string* error) const;
};

enum class IkStatus {
  kConverged,
  kUnreachable,    // stalled above tolerance: the target is out of reach with these joints/limits
  kMaxIterations,  // still improving when the budget ran out
  kInvalidInput,   // NaN in the target/seed, empty joint mask or invalid options
};
const char* IkStatusName(IkStatus status);

struct IkResult {
  IkStatus status = IkStatus::kInvalidInput;
  bool converged = false;
  double position_error = 0;     // m, |p_desired - p|
  double orientation_error = 0;  // rad (0 for position targets)
  int iterations = 0;
  ArmVector q = ArmVector::Zero();  // best configuration found, always inside the limits
};

class ArmModel {
 public:
  // `desc` must come from LoadRobotDescription (validated).
  explicit ArmModel(const RobotDescription& desc);

  // ---- kinematics (all relative to A)
  void ForwardKinematics(const ArmVector& q, ArmKinematics* kin) const;
  Eigen::Isometry3d FramePose(const ArmVector& q, ArmFrame frame) const;  // X_AF
  // Poses relative to the trunk and the world.
  Eigen::Isometry3d X_BF(const ArmKinematics& kin, ArmFrame frame) const {
    return X_BA_ * kin.pose(frame);
  }
  Eigen::Isometry3d X_WF(const ArmKinematics& kin, ArmFrame frame,
                         const Eigen::Isometry3d& X_WB) const {
    return X_WB * X_BF(kin, frame);
  }

  // Geometric Jacobian of `frame`'s origin velocity and angular velocity, in A.
  void Jacobian(const ArmKinematics& kin, ArmFrame frame, ArmJacobian* J_A) const;
  // The same Jacobian expressed in another frame G, given R_GA (e.g. R_BA or R_WA). It maps
  // joint velocities to the frame's motion relative to A (base motion not included).
  static ArmJacobian Expressed(const Eigen::Matrix3d& R_GA, const ArmJacobian& J_A);
  // Sub-chains used by the decoupled controllers (in A): joints 1, 2, 4 to the wrist position
  // (3x3, columns in joint order 1, 2, 4) and joints 5, 6, 7 to `frame` (6x3).
  Eigen::Matrix3d WristPositionJacobian(const ArmKinematics& kin) const;
  Eigen::Matrix<double, 6, 3> WristJointsJacobian(const ArmKinematics& kin,
                                                  ArmFrame frame = ArmFrame::kEndEffector) const;

  // ---- dynamics (gravity_A() applies; torques in N*m)
  // Recursive Newton-Euler: tau = M(q) qdd + c(q, qd) + g(q).
  ArmVector InverseDynamics(const ArmVector& q, const ArmVector& qd, const ArmVector& qdd) const;
  ArmVector GravityTorque(const ArmVector& q) const;  // g(q)
  // h(q, qd) = c(q, qd) + g(q): the RNEA with qdd = 0.
  ArmVector BiasTorque(const ArmVector& q, const ArmVector& qd) const;
  ArmVector CoriolisTorque(const ArmVector& q, const ArmVector& qd) const;  // c(q, qd), no gravity
  // Composite rigid body algorithm.
  ArmMatrix MassMatrix(const ArmVector& q) const;
  ArmVector ForwardDynamics(const ArmVector& q, const ArmVector& qd, const ArmVector& tau) const;
  double KineticEnergy(const ArmVector& q, const ArmVector& qd) const;
  // -sum m_i g . p_ACom_i (zero at A's origin).
  double PotentialEnergy(const ArmVector& q) const;

  // ---- inverse kinematics: damped least squares, joint limits enforced by clamping and by
  // freezing joints that sit on a limit and would be pushed past it.
  IkResult SolveIk(const IkTarget& target, const ArmVector& q_seed,
                   const IkOptions& options = IkOptions{}) const;

  // ---- parameters
  void set_gravity_A(const Eigen::Vector3d& g_A) { gravity_A_ = g_A; }
  const Eigen::Vector3d& gravity_A() const { return gravity_A_; }
  // Extra payload rigidly held by the gripper (e.g. a grasped object), mass properties in EE.
  // Mass zero removes it. The gripper itself is always included.
  void SetObjectPayload(const MassProperties& payload_in_EE);
  const Eigen::Isometry3d& X_BA() const { return X_BA_; }
  const ArmVector& lower_limits() const { return lower_; }  // -inf for continuous joints
  const ArmVector& upper_limits() const { return upper_; }  // +inf for continuous joints
  const ArmVector& velocity_limits() const { return velocity_limit_; }
  const ArmVector& effort_limits() const { return effort_limit_; }
  const ArmVector& home_q() const { return home_q_; }
  // Mass properties of link i (0 = base link, fixed) in its own frame, payloads included.
  const MassProperties& link_mass(int i) const { return links_[i]; }
  double total_mass() const;  // all links incl. the base link, gripper and payload
  ArmVector ClampToLimits(const ArmVector& q) const;

 private:
  void RecomputeTipMass();
  ArmVector Rnea(const ArmVector& q, const ArmVector& qd, const ArmVector& qdd,
                 const Eigen::Vector3d& gravity_A) const;
  void JointRotations(const ArmVector& q, std::array<Eigen::Matrix3d, kArmDof>* R) const;

  // Joint i: frame in its parent link, axis in the joint frame.
  std::array<Eigen::Isometry3d, kArmDof> X_PJ_;
  std::array<Eigen::Vector3d, kArmDof> axis_;
  // Frame kF is rigidly attached to link frame_link_[F] at X_LF.
  std::array<int, kArmFrameCount> frame_link_{};
  std::array<Eigen::Isometry3d, kArmFrameCount> X_LF_;
  std::array<MassProperties, kArmDof + 1> links_;  // in link frames, tip incl. payloads
  MassProperties tip_link_alone_, gripper_in_tip_, object_in_tip_;
  Eigen::Isometry3d X_tip_EE_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_BA_ = Eigen::Isometry3d::Identity();
  Eigen::Vector3d gravity_A_{0, 0, -9.81};
  ArmVector lower_, upper_, velocity_limit_, effort_limit_, home_q_;
};

}  // namespace quadsag::model
