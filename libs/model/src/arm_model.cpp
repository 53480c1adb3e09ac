#include "quadsag/model/arm_model.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

namespace quadsag::model {
namespace {

const LinkDescription& LinkNamed(const ArmDescription& arm, const std::string& name) {
  for (const auto& l : arm.links)
    if (l.name == name) return l;
  // The loader checks that every link exists; reaching this is a programming error.
  throw std::invalid_argument("ArmModel: no link named '" + name +
                              "' (description not validated?)");
}

Eigen::Matrix3d AxisRotation(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

// Orientation error as a rotation vector in A: rotating R by it (on the left) gives R_desired.
Eigen::Vector3d RotationError(const Eigen::Matrix3d& R_desired, const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R_desired * R.transpose());
  return aa.angle() * aa.axis();
}

bool AllFinite(const Eigen::Isometry3d& X) {
  return X.matrix().allFinite();
}

}  // namespace

const char* ArmFrameName(ArmFrame frame) {
  static const char* kNames[kArmFrameCount] = {"joint_1",  "joint_2",      "joint_3",     "joint_4",
                                               "joint_5",  "joint_6",      "joint_7",     "wrist",
                                               "bracelet", "end_effector", "tool_centre", "camera"};
  const int i = static_cast<int>(frame);
  return i >= 0 && i < kArmFrameCount ? kNames[i] : "unknown";
}

const char* IkStatusName(IkStatus status) {
  switch (status) {
    case IkStatus::kConverged:
      return "converged";
    case IkStatus::kUnreachable:
      return "unreachable";
    case IkStatus::kMaxIterations:
      return "max iterations";
    case IkStatus::kInvalidInput:
      return "invalid input";
  }
  return "unknown";
}

bool IkOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (max_iterations < 1) return fail("max_iterations must be at least 1");
  if (!(damping >= 0)) return fail("damping must be non-negative");
  if (!(position_tolerance > 0)) return fail("position_tolerance must be positive");
  if (!(orientation_tolerance > 0)) return fail("orientation_tolerance must be positive");
  if (!(max_step > 0)) return fail("max_step must be positive");
  if (stall_iterations < 1) return fail("stall_iterations must be at least 1");
  return true;
}

ArmModel::ArmModel(const RobotDescription& desc) {
  const ArmDescription& arm = desc.arm;
  const double inf = std::numeric_limits<double>::infinity();
  links_[0] = MassProperties::From(LinkNamed(arm, arm.base_link).inertial);
  for (int i = 0; i < kArmDof; ++i) {
    const ArmJointDescription& j = arm.joints[i];
    X_PJ_[i] = j.origin.ToIsometry();
    axis_[i] = j.axis.normalized();
    links_[i + 1] = MassProperties::From(LinkNamed(arm, j.child).inertial);
    lower_(i) = j.limit ? j.limit->lower : -inf;
    upper_(i) = j.limit ? j.limit->upper : inf;
    velocity_limit_(i) = j.velocity_limit;
    effort_limit_(i) = j.effort_limit;
  }
  home_q_ = arm.home_q;
  X_BA_ = desc.trunk.arm_mount.ToIsometry();

  // Frames.
  for (int i = 0; i < kArmDof; ++i) {
    frame_link_[i] = i + 1;
    X_LF_[i] = Eigen::Isometry3d::Identity();
  }
  X_tip_EE_ = arm.end_effector.origin.ToIsometry();
  auto set_frame = [this](ArmFrame f, int link, const Eigen::Isometry3d& X) {
    frame_link_[static_cast<int>(f)] = link;
    X_LF_[static_cast<int>(f)] = X;
  };
  set_frame(ArmFrame::kWrist, 6, Eigen::Isometry3d::Identity());
  set_frame(ArmFrame::kBracelet, kArmDof, Eigen::Isometry3d::Identity());
  set_frame(ArmFrame::kEndEffector, kArmDof, X_tip_EE_);
  set_frame(ArmFrame::kToolCentre, kArmDof,
            X_tip_EE_ * Eigen::Translation3d(desc.gripper.tool_centre_offset));
  set_frame(ArmFrame::kCamera, kArmDof, X_tip_EE_ * desc.camera.optical_frame.ToIsometry());

  tip_link_alone_ = links_[kArmDof];
  gripper_in_tip_ = MassProperties::From(desc.gripper.inertial).Transformed(X_tip_EE_);
  RecomputeTipMass();
}

void ArmModel::SetObjectPayload(const MassProperties& payload_in_EE) {
  object_in_tip_ = payload_in_EE.mass > 0 ? payload_in_EE.Transformed(X_tip_EE_) : MassProperties{};
  RecomputeTipMass();
}

void ArmModel::RecomputeTipMass() {
  MassProperties tip = tip_link_alone_.Combined(gripper_in_tip_);
  if (object_in_tip_.mass > 0) tip = tip.Combined(object_in_tip_);
  links_[kArmDof] = tip;
}

double ArmModel::total_mass() const {
  double m = 0;
  for (const auto& l : links_) m += l.mass;
  return m;
}

ArmVector ArmModel::ClampToLimits(const ArmVector& q) const {
  return q.cwiseMax(lower_).cwiseMin(upper_);
}

void ArmModel::JointRotations(const ArmVector& q, std::array<Eigen::Matrix3d, kArmDof>* R) const {
  for (int i = 0; i < kArmDof; ++i) (*R)[i] = X_PJ_[i].linear() * AxisRotation(axis_[i], q(i));
}

void ArmModel::ForwardKinematics(const ArmVector& q, ArmKinematics* kin) const {
  kin->q = q;
  kin->X_AL[0].setIdentity();
  for (int i = 0; i < kArmDof; ++i) {
    Eigen::Isometry3d X_PC = X_PJ_[i];
    X_PC.linear() = X_PJ_[i].linear() * AxisRotation(axis_[i], q(i));
    kin->X_AL[i + 1] = kin->X_AL[i] * X_PC;
  }
  for (int f = 0; f < kArmFrameCount; ++f) kin->X_AF[f] = kin->X_AL[frame_link_[f]] * X_LF_[f];
}

Eigen::Isometry3d ArmModel::FramePose(const ArmVector& q, ArmFrame frame) const {
  ArmKinematics kin;
  ForwardKinematics(q, &kin);
  return kin.pose(frame);
}

void ArmModel::Jacobian(const ArmKinematics& kin, ArmFrame frame, ArmJacobian* J_A) const {
  const int f = static_cast<int>(frame);
  const int link = frame_link_[f];
  const Eigen::Vector3d p_AF = kin.X_AF[f].translation();
  J_A->setZero();
  // Joint i moves link i + 1 and everything outboard of it.
  for (int i = 0; i < link; ++i) {
    const Eigen::Isometry3d& X_AJ = kin.X_AL[i + 1];
    const Eigen::Vector3d z = X_AJ.linear() * axis_[i];
    J_A->block<3, 1>(0, i) = z.cross(p_AF - X_AJ.translation());
    J_A->block<3, 1>(3, i) = z;
  }
}

ArmJacobian ArmModel::Expressed(const Eigen::Matrix3d& R_GA, const ArmJacobian& J_A) {
  ArmJacobian J_G;
  J_G.topRows<3>() = R_GA * J_A.topRows<3>();
  J_G.bottomRows<3>() = R_GA * J_A.bottomRows<3>();
  return J_G;
}

Eigen::Matrix3d ArmModel::WristPositionJacobian(const ArmKinematics& kin) const {
  ArmJacobian J;
  Jacobian(kin, ArmFrame::kWrist, &J);
  Eigen::Matrix3d Jw;
  Jw << J.block<3, 1>(0, 0), J.block<3, 1>(0, 1), J.block<3, 1>(0, 3);
  return Jw;
}

Eigen::Matrix<double, 6, 3> ArmModel::WristJointsJacobian(const ArmKinematics& kin,
                                                          ArmFrame frame) const {
  ArmJacobian J;
  Jacobian(kin, frame, &J);
  return J.rightCols<3>();
}

// Newton-Euler in link frames. Gravity enters as an upward acceleration of the base.
ArmVector ArmModel::Rnea(const ArmVector& q, const ArmVector& qd, const ArmVector& qdd,
                         const Eigen::Vector3d& gravity_A) const {
  std::array<Eigen::Matrix3d, kArmDof> R;  // R_parent_child
  JointRotations(q, &R);
  std::array<Eigen::Vector3d, kArmDof + 1> w, dw, dv, f, n;
  w[0].setZero();
  dw[0].setZero();
  dv[0] = -gravity_A;
  for (int i = 0; i < kArmDof; ++i) {
    const int b = i + 1;
    const Eigen::Matrix3d Rt = R[i].transpose();
    const Eigen::Vector3d& p = X_PJ_[i].translation();
    const Eigen::Vector3d w_in = Rt * w[i];
    w[b] = w_in + axis_[i] * qd(i);
    dw[b] = Rt * dw[i] + axis_[i] * qdd(i) + w_in.cross(axis_[i] * qd(i));
    dv[b] = Rt * (dv[i] + dw[i].cross(p) + w[i].cross(w[i].cross(p)));
  }
  ArmVector tau;
  Eigen::Vector3d f_out = Eigen::Vector3d::Zero(), n_out = Eigen::Vector3d::Zero();
  for (int b = kArmDof; b >= 1; --b) {
    const MassProperties& L = links_[b];
    const Eigen::Vector3d a_com = dv[b] + dw[b].cross(L.com) + w[b].cross(w[b].cross(L.com));
    const Eigen::Vector3d F = L.mass * a_com;
    const Eigen::Vector3d N = L.inertia * dw[b] + w[b].cross(L.inertia * w[b]);
    Eigen::Vector3d f_child = Eigen::Vector3d::Zero(), n_child = Eigen::Vector3d::Zero();
    if (b < kArmDof) {
      f_child = R[b] * f_out;  // child joint b (0-based) connects link b to link b + 1
      n_child = R[b] * n_out + X_PJ_[b].translation().cross(f_child);
    }
    f_out = F + f_child;
    n_out = N + L.com.cross(F) + n_child;
    tau(b - 1) = axis_[b - 1].dot(n_out);
  }
  return tau;
}

ArmVector ArmModel::InverseDynamics(const ArmVector& q, const ArmVector& qd,
                                    const ArmVector& qdd) const {
  return Rnea(q, qd, qdd, gravity_A_);
}

ArmVector ArmModel::GravityTorque(const ArmVector& q) const {
  return Rnea(q, ArmVector::Zero(), ArmVector::Zero(), gravity_A_);
}

ArmVector ArmModel::BiasTorque(const ArmVector& q, const ArmVector& qd) const {
  return Rnea(q, qd, ArmVector::Zero(), gravity_A_);
}

ArmVector ArmModel::CoriolisTorque(const ArmVector& q, const ArmVector& qd) const {
  return Rnea(q, qd, ArmVector::Zero(), Eigen::Vector3d::Zero());
}

// CRBA in A. Spatial vectors are [angular; linear about A's origin]; a composite body is kept
// as mass, first moment h = sum m c and rotational inertia J about A's origin.
ArmMatrix ArmModel::MassMatrix(const ArmVector& q) const {
  ArmKinematics kin;
  ForwardKinematics(q, &kin);
  std::array<Eigen::Vector3d, kArmDof> z, v;  // motion subspace of each joint, in A
  for (int i = 0; i < kArmDof; ++i) {
    z[i] = kin.X_AL[i + 1].linear() * axis_[i];
    v[i] = kin.X_AL[i + 1].translation().cross(z[i]);
  }
  ArmMatrix M;
  double mass = 0;
  Eigen::Vector3d h = Eigen::Vector3d::Zero();
  Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
  for (int b = kArmDof; b >= 1; --b) {
    const MassProperties& L = links_[b];
    const Eigen::Matrix3d R = kin.X_AL[b].linear();
    const Eigen::Vector3d c = kin.X_AL[b] * L.com;
    mass += L.mass;
    h += L.mass * c;
    J += R * L.inertia * R.transpose() +
         L.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
    // Composite of links b..7 is the inertia seen by joint j = b - 1; rows i <= j.
    const int j = b - 1;
    const Eigen::Vector3d top = J * z[j] + h.cross(v[j]);
    const Eigen::Vector3d bottom = mass * v[j] - h.cross(z[j]);
    for (int i = 0; i <= j; ++i) {
      M(i, j) = z[i].dot(top) + v[i].dot(bottom);
      M(j, i) = M(i, j);
    }
  }
  return M;
}

ArmVector ArmModel::ForwardDynamics(const ArmVector& q, const ArmVector& qd,
                                    const ArmVector& tau) const {
  const Eigen::LLT<ArmMatrix> llt(MassMatrix(q));
  return llt.solve(tau - BiasTorque(q, qd));
}

double ArmModel::KineticEnergy(const ArmVector& q, const ArmVector& qd) const {
  return 0.5 * qd.dot(MassMatrix(q) * qd);
}

double ArmModel::PotentialEnergy(const ArmVector& q) const {
  ArmKinematics kin;
  ForwardKinematics(q, &kin);
  double u = 0;
  for (int b = 1; b <= kArmDof; ++b)
    u -= links_[b].mass * gravity_A_.dot(kin.X_AL[b] * links_[b].com);
  return u;
}

IkResult ArmModel::SolveIk(const IkTarget& target, const ArmVector& q_seed,
                           const IkOptions& options) const {
  IkResult result;
  result.q = q_seed;
  const int f = static_cast<int>(target.frame);
  if (f < 0 || f >= kArmFrameCount || !AllFinite(target.X_AF) || !q_seed.allFinite() ||
      (target.joints & kAllJoints) == 0 || !options.IsValid(nullptr)) {
    result.status = IkStatus::kInvalidInput;
    return result;
  }
  const bool pose = target.kind == IkTarget::Kind::kPose;
  const Eigen::Vector3d p_desired = target.X_AF.translation();
  const Eigen::Matrix3d R_desired = target.X_AF.linear();

  ArmVector q = ClampToLimits(q_seed);
  ArmKinematics kin;
  ArmJacobian J;
  Vector6d e;
  double best = std::numeric_limits<double>::infinity();
  ArmVector q_best = q;
  double best_pos = 0, best_rot = 0;
  int since_improvement = 0;
  const double lambda2 = options.damping * options.damping;
  auto error_norm = [&](double pos, double rot) {
    return pos / options.position_tolerance + (pose ? rot / options.orientation_tolerance : 0.0);
  };

  for (int it = 0; it <= options.max_iterations; ++it) {
    ForwardKinematics(q, &kin);
    const Eigen::Isometry3d& X = kin.X_AF[f];
    e.head<3>() = p_desired - X.translation();
    e.tail<3>() = pose ? RotationError(R_desired, X.linear()) : Eigen::Vector3d::Zero();
    const double pos_err = e.head<3>().norm(), rot_err = e.tail<3>().norm();
    const double err = error_norm(pos_err, rot_err);
    result.iterations = it;
    if (err < best * 0.99) {
      since_improvement = 0;
    } else {
      ++since_improvement;
    }
    if (err < best) {
      best = err;
      q_best = q;
      best_pos = pos_err;
      best_rot = rot_err;
    }
    if (pos_err <= options.position_tolerance &&
        (!pose || rot_err <= options.orientation_tolerance)) {
      result.status = IkStatus::kConverged;
      break;
    }
    if (since_improvement >= options.stall_iterations) {
      result.status = IkStatus::kUnreachable;
      break;
    }
    if (it == options.max_iterations) {
      result.status = IkStatus::kMaxIterations;
      break;
    }
    Jacobian(kin, target.frame, &J);
    // Joints outside the mask never move; joints on a limit are frozen when the unconstrained
    // step would push them further out (one active-set pass).
    JointMask active = target.joints & kAllJoints;
    ArmVector dq = ArmVector::Zero();
    for (int pass = 0; pass < 2; ++pass) {
      ArmJacobian Jm = J;
      for (int i = 0; i < kArmDof; ++i)
        if (!(active & (1u << i))) Jm.col(i).setZero();
      if (pose) {
        const Eigen::Matrix<double, 6, 6> A =
            Jm * Jm.transpose() + lambda2 * Eigen::Matrix<double, 6, 6>::Identity();
        dq = Jm.transpose() * A.ldlt().solve(e);
      } else {
        const Eigen::Matrix<double, 3, kArmDof> Jp = Jm.topRows<3>();
        const Eigen::Matrix3d A = Jp * Jp.transpose() + lambda2 * Eigen::Matrix3d::Identity();
        dq = Jp.transpose() * A.ldlt().solve(e.head<3>());
      }
      JointMask blocked = 0;
      for (int i = 0; i < kArmDof; ++i) {
        if (!(active & (1u << i))) continue;
        if ((q(i) <= lower_(i) && dq(i) < 0) || (q(i) >= upper_(i) && dq(i) > 0))
          blocked |= 1u << i;
      }
      if (blocked == 0 || blocked == active) break;
      active &= ~blocked;
    }
    const double largest = dq.cwiseAbs().maxCoeff();
    if (largest > options.max_step) dq *= options.max_step / largest;
    q = ClampToLimits(q + dq);
  }
  result.q = q_best;
  result.position_error = best_pos;
  result.orientation_error = pose ? best_rot : 0.0;
  result.converged = result.status == IkStatus::kConverged;
  return result;
}

}  // namespace quadsag::model
