#include "quadsag/sim/world.hpp"

#include <ode/ode.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <map>
#include <mutex>
#include <stdexcept>

namespace quadsag::sim {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;
using model::ArmVector;
using model::LegJointVector;
using model::MassProperties;

// Collision categories. Which pairs may touch is decided by these bits (ODE checks them before
// calling the near callback): robot self-collision is limited to the pairs that matter.
enum Category : unsigned long {
  kGround = 1 << 0,
  kObject = 1 << 1,
  kObstacle = 1 << 2,
  kTrunk = 1 << 3,
  kLeg = 1 << 4,
  kFoot = 1 << 5,
  kArm = 1 << 6,      // arm links that can reach the trunk (joint 3 onwards)
  kArmNear = 1 << 7,  // arm links next to the mount: never tested against the trunk
  kFinger = 1 << 8,
};
constexpr unsigned long kEnvironment = kGround | kObject | kObstacle;
unsigned long CollideMask(unsigned long category) {
  switch (category) {
    case kGround:
      return kObject | kTrunk | kLeg | kFoot | kArm | kArmNear | kFinger;
    case kObject:
      return kEnvironment | kTrunk | kLeg | kFoot | kArm | kArmNear | kFinger;
    case kObstacle:
      return kObject | kTrunk | kLeg | kFoot | kArm | kArmNear | kFinger;
    case kTrunk:
      return kEnvironment | kArm | kFinger;
    case kLeg:
      return kEnvironment | kArm;
    case kFoot:
      return kEnvironment;
    case kArm:
      return kEnvironment | kTrunk | kLeg;
    case kArmNear:
      return kEnvironment;
    case kFinger:
      return kEnvironment | kTrunk;
    default:
      return 0;
  }
}

void ToOde(const Matrix3d& R, dMatrix3 out) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out[4 * r + c] = R(r, c);
    out[4 * r + 3] = 0;
  }
}
Matrix3d FromOde(const dReal* R) {
  Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = R[4 * r + c];
  return m;
}
Vector3d V(const dReal* p) {
  return Vector3d(p[0], p[1], p[2]);
}

double WrapAngle(double a) {
  a = std::fmod(a + M_PI, 2 * M_PI);
  if (a < 0) a += 2 * M_PI;
  return a - M_PI;
}

Isometry3d BodyPose(dBodyID b) {
  Isometry3d X = Isometry3d::Identity();
  X.linear() = FromOde(dBodyGetRotation(b));
  X.translation() = V(dBodyGetPosition(b));
  return X;
}
void SetBodyPose(dBodyID b, const Isometry3d& X) {
  dMatrix3 R;
  ToOde(X.linear(), R);
  dBodySetRotation(b, R);
  const Vector3d& p = X.translation();
  dBodySetPosition(b, p.x(), p.y(), p.z());
  dBodySetLinearVel(b, 0, 0, 0);
  dBodySetAngularVel(b, 0, 0, 0);
}

// ODE reports errors through handlers and aborts the process when they return: an assertion
// inside a step (a non-finite force, a degenerate pose) killed the simulator with no reason
// given. Errors and internal errors become an OdeError exception instead, which World::Step
// catches and keeps as failure(); messages (warnings) go to stderr.
class OdeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::string FormatOde(const char* what, int num, const char* msg, va_list ap) {
  char text[512];
  std::vsnprintf(text, sizeof text, msg, ap);
  return std::string(what) + " " + std::to_string(num) + ": " + text;
}
[[noreturn]] void OdeErrorHandler(int num, const char* msg, va_list ap) {
  throw OdeError(FormatOde("ODE error", num, msg, ap));
}
[[noreturn]] void OdeDebugHandler(int num, const char* msg, va_list ap) {
  throw OdeError(FormatOde("ODE internal error", num, msg, ap));
}
void OdeMessageHandler(int num, const char* msg, va_list ap) {
  std::fprintf(stderr, "sim: %s\n", FormatOde("ODE message", num, msg, ap).c_str());
}

void OdeInitOnce() {
  static std::once_flag once;
  std::call_once(once, [] {
    dInitODE2(0);
    dSetErrorHandler(&OdeErrorHandler);
    dSetDebugHandler(&OdeDebugHandler);
    dSetMessageHandler(&OdeMessageHandler);
  });
}

// Inputs that reach ODE: finite and within the contract bounds (sim/DRIVER_CONTRACT.md).
constexpr double kMaxCoordinate = 1000.0;  // m
constexpr double kMaxSpeed = 100.0;        // m/s, rad/s
constexpr double kMaxForce = 10000.0;      // N
bool Bounded(const Vector3d& v, double max) {
  return v.allFinite() && v.cwiseAbs().maxCoeff() <= max;
}
std::string Text(const Vector3d& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%g, %g, %g)", v.x(), v.y(), v.z());
  return buf;
}
bool CheckPose(const Isometry3d& X, const std::string& what, std::string* error) {
  const Eigen::Matrix3d R = X.linear();
  const bool rotation =
      R.allFinite() &&
      (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-3;
  if (!Bounded(X.translation(), kMaxCoordinate)) {
    if (error)
      *error = what + ": position " + Text(X.translation()) + " is not finite or beyond " +
               std::to_string(static_cast<int>(kMaxCoordinate)) + " m";
    return false;
  }
  if (!rotation) {
    if (error) *error = what + ": orientation is not a finite rotation";
    return false;
  }
  return true;
}

}  // namespace

bool WorldOptions::IsValid(std::string* error) const {
  if (max_contacts_per_pair < 1) {
    *error = "max_contacts_per_pair must be at least 1";
    return false;
  }
  if (fallen_height < 0) {
    *error = "fallen_height must not be negative";
    return false;
  }
  return true;
}

// One rigid body of the robot. The ODE body's origin is the link's centre of mass (ODE needs
// that); X_LB is the body frame in the link frame (pure translation by the CoM).
struct RobotBody {
  std::string name;
  dBodyID body = nullptr;
  Isometry3d X_LB = Isometry3d::Identity();
  Isometry3d LinkPose() const { return BodyPose(body) * X_LB.inverse(); }
};

struct Actuator {
  dJointID joint = nullptr;
  double q_offset = 0;  // angle at which the hinge was built (its ODE zero)
  double q = 0, qd = 0;
  double tau = 0;  // last low-level torque
  bool continuous = false;
  double effort = 0;
  double ode_angle_prev = 0;  // for unwrapping continuous joints
  double unwrapped = 0;
};

struct ObjectBody {
  ObjectSpec spec;
  dBodyID body = nullptr;  // null for static obstacles
  dGeomID geom = nullptr;
  double start_z = 0;
  int finger_contacts = 0;
  bool finger_contact[2] = {false, false};
  bool carried = false;  // in a scenario motion segment this step: its contacts slide freely
};

struct ExternalForce {
  dBodyID body = nullptr;
  Vector3d f_W = Vector3d::Zero();
  int64_t until_us = 0;
};

struct GeomInfo {
  enum Kind { kGroundGeom, kRobotGeom, kFootGeom, kFingerGeom, kObjectGeom, kObstacleGeom } kind;
  int index = -1;  // foot 0..3, finger 0..1, object index
};

struct World::Impl {
  dWorldID world = nullptr;
  dSpaceID space = nullptr;
  dJointGroupID contacts = nullptr;
  dGeomID ground = nullptr;

  std::vector<RobotBody> bodies;  // 0 trunk, 1..12 legs (leg-major), 13..19 arm links 1..7,
                                  // 20, 21 fingers
  int trunk = 0, arm_first = 13, finger_first = 20;
  std::array<Actuator, 12> legs;
  std::array<Actuator, 7> arm;
  std::array<dJointID, 2> finger_joints{};
  double stroke = 0.085;
  Isometry3d X_BraceletEE = Isometry3d::Identity();
  Isometry3d X_EEC = Isometry3d::Identity();
  Vector3d opening_axis_EE = Vector3d::UnitX();
  double finger_depth = 0.012;
  double finger_z = 0.11;  // finger box centre along EE z

  std::vector<ObjectBody> objects;
  std::map<std::string, dBodyID> named_bodies;
  std::vector<ExternalForce> forces;

  // Visual geoms (every shape, collision or not) and what the renderer gets.
  std::vector<std::pair<dGeomID, VisualShape>> visual_geoms;
  std::vector<VisualShape> visuals;
  std::vector<GeomInfo> geom_info;  // indexed by dGeomGetData

  // Contact bookkeeping for the state and the truth.
  static constexpr int kMaxFeedback = 256;
  std::array<dJointFeedback, kMaxFeedback> feedback{};
  std::array<int, kMaxFeedback> feedback_foot{};
  int feedback_used = 0;
  std::array<bool, 4> foot_contact{};
  std::array<double, 4> foot_force{};
  bool trunk_ground_contact = false;
  std::vector<dContact> contact_buffer;

  // Commands and their sim-time stamps.
  leg_command_t leg_cmd{};
  arm_command_t arm_cmd{};
  int64_t leg_cmd_time = -1, arm_cmd_time = -1;
  Vector3d v_WB_prev = Vector3d::Zero();
  Vector3d imu_accel_B = Vector3d(0, 0, 9.81);
  double gripper_force_applied = 0;

  const WorldOptions* options = nullptr;

  int AddGeomInfo(GeomInfo info) {
    geom_info.push_back(info);
    return static_cast<int>(geom_info.size()) - 1;
  }
  void TagGeom(dGeomID g, unsigned long category, GeomInfo info) {
    dGeomSetCategoryBits(g, category);
    dGeomSetCollideBits(g, CollideMask(category));
    dGeomSetData(g, reinterpret_cast<void*>(static_cast<intptr_t>(AddGeomInfo(info))));
  }
  const GeomInfo& Info(dGeomID g) const {
    return geom_info[static_cast<std::size_t>(reinterpret_cast<intptr_t>(dGeomGetData(g)))];
  }

  static void NearCallback(void* data, dGeomID a, dGeomID b) {
    static_cast<Impl*>(data)->Collide(a, b);
  }
  void Collide(dGeomID a, dGeomID b);
};

namespace {

dGeomID CreateShapeGeom(dSpaceID space, ShapeType type, const Vector3d& size) {
  switch (type) {
    case ShapeType::kSphere:
      return dCreateSphere(space, size.x());
    case ShapeType::kBox:
      return dCreateBox(space, size.x(), size.y(), size.z());
    case ShapeType::kCylinder:
      return dCreateCylinder(space, size.x(), size.y());
    case ShapeType::kCapsule:
      return dCreateCapsule(space, size.x(), size.y());
    case ShapeType::kPlane:
      return dCreatePlane(space, 0, 0, 1, 0);
  }
  return nullptr;
}

ShapeType ShapeFromDescription(const model::ShapeDescription& s, Vector3d* size) {
  if (s.type == "sphere") {
    *size = Vector3d(*s.radius, 0, 0);
    return ShapeType::kSphere;
  }
  if (s.type == "cylinder") {
    *size = Vector3d(*s.radius, *s.length, 0);
    return ShapeType::kCylinder;
  }
  if (s.type == "capsule") {
    *size = Vector3d(*s.radius, *s.length, 0);
    return ShapeType::kCapsule;
  }
  *size = *s.size;
  return ShapeType::kBox;
}

std::array<uint8_t, 3> Rgb(const Eigen::Vector4d& c) {
  return {static_cast<uint8_t>(std::lround(255 * std::clamp(c[0], 0.0, 1.0))),
          static_cast<uint8_t>(std::lround(255 * std::clamp(c[1], 0.0, 1.0))),
          static_cast<uint8_t>(std::lround(255 * std::clamp(c[2], 0.0, 1.0)))};
}

void SetOdeMass(dBodyID body, const MassProperties& m_B) {
  // m_B is expressed in the body frame with the CoM at its origin.
  dMass m;
  const Matrix3d& I = m_B.inertia;
  dMassSetParameters(&m, m_B.mass, 0, 0, 0, I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2));
  dBodySetMass(body, &m);
}

}  // namespace

void World::Impl::Collide(dGeomID a, dGeomID b) {
  dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
  if (ba != nullptr && bb != nullptr && dAreConnectedExcluding(ba, bb, dJointTypeContact)) return;
  if (ba == nullptr && bb == nullptr) return;
  const GeomInfo& ia = Info(a);
  const GeomInfo& ib = Info(b);
  const int n =
      dCollide(a, b, options->max_contacts_per_pair, &contact_buffer[0].geom, sizeof(dContact));
  if (n <= 0) return;

  // Friction: the product rule would make a 1.0 finger on a 0.9 bottle 0.9; use the minimum of
  // the two surfaces' coefficients, with each robot surface having its own.
  auto friction_of = [&](const GeomInfo& i) {
    switch (i.kind) {
      case GeomInfo::kGroundGeom:
        return options->ground_friction;
      case GeomInfo::kFootGeom:
        return options->foot_friction;
      case GeomInfo::kFingerGeom:
        return options->finger_friction;
      case GeomInfo::kObjectGeom:
      case GeomInfo::kObstacleGeom:
        return objects[i.index].spec.friction;
      case GeomInfo::kRobotGeom:
        return options->robot_friction;
    }
    return 0.5;
  };
  // A carried object slides on what it touches (see the scenario motion in Step()).
  const bool carried = (ia.kind == GeomInfo::kObjectGeom && objects[ia.index].carried) ||
                       (ib.kind == GeomInfo::kObjectGeom && objects[ib.index].carried);
  const double mu = carried ? 0.0 : std::min(friction_of(ia), friction_of(ib));
  // Rolling resistance between a loose object and what it rests on (not the robot: the fingers
  // hold by friction alone).
  auto is_support = [](const GeomInfo& i) {
    return i.kind == GeomInfo::kGroundGeom || i.kind == GeomInfo::kObstacleGeom ||
           i.kind == GeomInfo::kObjectGeom;
  };
  const bool loose_object = (ia.kind == GeomInfo::kObjectGeom && ba != nullptr) ||
                            (ib.kind == GeomInfo::kObjectGeom && bb != nullptr);
  const double rolling = !carried && loose_object && is_support(ia) && is_support(ib)
                             ? options->object_rolling_resistance
                             : 0.0;
  const double h = options->step;
  const double erp = h * options->contact_kp / (h * options->contact_kp + options->contact_kd);
  const double cfm = 1.0 / (h * options->contact_kp + options->contact_kd);

  const int foot = ia.kind == GeomInfo::kFootGeom   ? ia.index
                   : ib.kind == GeomInfo::kFootGeom ? ib.index
                                                    : -1;
  const GeomInfo* finger = ia.kind == GeomInfo::kFingerGeom   ? &ia
                           : ib.kind == GeomInfo::kFingerGeom ? &ib
                                                              : nullptr;
  const GeomInfo* object = ia.kind == GeomInfo::kObjectGeom   ? &ia
                           : ib.kind == GeomInfo::kObjectGeom ? &ib
                                                              : nullptr;
  if (finger != nullptr && object != nullptr)
    objects[object->index].finger_contact[finger->index] = true;
  if ((ia.kind == GeomInfo::kGroundGeom || ib.kind == GeomInfo::kGroundGeom) &&
      (ba == bodies[trunk].body || bb == bodies[trunk].body))
    trunk_ground_contact = true;
  if (foot >= 0) foot_contact[foot] = true;

  for (int i = 0; i < n; ++i) {
    dContact& c = contact_buffer[i];
    // Approx1: friction proportional to the normal force, so a gripper holds by friction.
    c.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
    c.surface.mu = mu;
    c.surface.soft_erp = erp;
    c.surface.soft_cfm = cfm;
    if (rolling > 0) {
      c.surface.mode |= dContactRolling;
      c.surface.rho = c.surface.rho2 = c.surface.rhoN = rolling;
    }
    dJointID j = dJointCreateContact(world, contacts, &c);
    dJointAttach(j, ba, bb);
    if (foot >= 0 && feedback_used < kMaxFeedback) {
      feedback_foot[feedback_used] = foot;
      dJointSetFeedback(j, &feedback[feedback_used++]);
    }
  }
}

World::World(const model::RobotDescription& robot, const WorldOptions& options)
    : impl_(std::make_unique<Impl>()), options_(options), model_(robot) {
  OdeInitOnce();
  Impl& w = *impl_;
  w.options = &options_;
  w.world = dWorldCreate();
  w.space = dHashSpaceCreate(nullptr);
  w.contacts = dJointGroupCreate(0);
  dWorldSetGravity(w.world, 0, 0, -9.81);
  dWorldSetERP(w.world, options_.erp);
  dWorldSetCFM(w.world, options_.cfm);
  dWorldSetQuickStepNumIterations(w.world, options_.solver_iterations);
  dWorldSetQuickStepW(w.world, options_.sor);
  dWorldSetContactSurfaceLayer(w.world, options_.contact_surface_layer);
  dWorldSetContactMaxCorrectingVel(w.world, options_.contact_max_correcting_vel);
  w.contact_buffer.resize(options_.max_contacts_per_pair);

  w.ground = dCreatePlane(w.space, 0, 0, 1, 0);
  w.TagGeom(w.ground, kGround, {GeomInfo::kGroundGeom, -1});

  // Build everything at q = 0 with the trunk at the origin: ODE measures hinge angles from the
  // pose at which the joint is attached, and every limited joint's range fits in (-pi, pi)
  // around zero. SetRobotConfiguration() then moves the bodies to the start posture.
  const Isometry3d X_WB0 = Isometry3d::Identity();
  int visual_id = 1;
  auto add_shapes = [&](RobotBody& rb, const Isometry3d& X_WL,
                        const std::vector<model::ShapeDescription>& shapes,
                        const Isometry3d& X_LShapeFrame, unsigned long category, GeomInfo info) {
    for (const auto& s : shapes) {
      Vector3d size;
      const ShapeType type = ShapeFromDescription(s, &size);
      dGeomID g = CreateShapeGeom(w.space, type, size);
      dGeomSetBody(g, rb.body);
      const Isometry3d X_WS = X_WL * X_LShapeFrame * s.pose.ToIsometry();
      dMatrix3 R;
      ToOde(X_WS.linear(), R);
      dGeomSetOffsetWorldPosition(g, X_WS.translation().x(), X_WS.translation().y(),
                                  X_WS.translation().z());
      dGeomSetOffsetWorldRotation(g, R);
      if (s.collision) {
        // On a lower leg only the sphere is the foot; its other shapes are plain leg.
        const bool foot = info.kind == GeomInfo::kFootGeom && type == ShapeType::kSphere;
        GeomInfo gi = info;
        if (!foot && info.kind == GeomInfo::kFootGeom) gi = {GeomInfo::kRobotGeom, -1};
        w.TagGeom(g, foot ? kFoot : category, gi);
      } else {
        dGeomSetCategoryBits(g, 0);
        dGeomSetCollideBits(g, 0);
        dGeomSetData(g, reinterpret_cast<void*>(
                            static_cast<intptr_t>(w.AddGeomInfo({GeomInfo::kRobotGeom, -1}))));
      }
      VisualShape v;
      v.shape = type;
      v.size = size;
      v.color = Rgb(s.color);
      v.id = visual_id;
      v.robot = true;
      w.visual_geoms.emplace_back(g, v);
    }
    ++visual_id;
  };
  auto make_body = [&](const std::string& name, const Isometry3d& X_WL, const MassProperties& m_L) {
    RobotBody rb;
    rb.name = name;
    rb.body = dBodyCreate(w.world);
    rb.X_LB = Isometry3d::Identity();
    rb.X_LB.translation() = m_L.com;
    SetBodyPose(rb.body, X_WL * rb.X_LB);
    MassProperties m_B = m_L;
    m_B.com.setZero();
    SetOdeMass(rb.body, m_B);
    w.named_bodies[name] = rb.body;
    return rb;
  };

  // Trunk, with the arm's base link welded to it (one body: no fixed joint to go soft).
  const Isometry3d X_BA = robot.trunk.arm_mount.ToIsometry();
  const MassProperties trunk_mass =
      MassProperties::From(robot.trunk.link.inertial)
          .Combined(MassProperties::From(robot.arm.links[0].inertial).Transformed(X_BA));
  w.bodies.push_back(make_body("trunk", X_WB0, trunk_mass));
  add_shapes(w.bodies[0], X_WB0, robot.trunk.link.shapes, Isometry3d::Identity(), kTrunk,
             {GeomInfo::kRobotGeom, -1});
  add_shapes(w.bodies[0], X_WB0 * X_BA, robot.arm.links[0].shapes, Isometry3d::Identity(), kTrunk,
             {GeomInfo::kRobotGeom, -1});

  // Legs.
  const Vector3d zero3 = Vector3d::Zero();
  for (int leg = 0; leg < 4; ++leg) {
    const auto& ld = robot.legs.legs[leg];
    const model::LegModel& lm = model_.leg(static_cast<model::LegId>(leg));
    const auto X_BL = lm.LinkPoses(zero3);
    const model::LinkDescription* links[3] = {&ld.hip, &ld.upper, &ld.lower};
    const Vector3d axes[3] = {ld.haa_axis, ld.hfe_axis, ld.kfe_axis};
    const model::JointLimitDescription* limits[3] = {&ld.haa_limit, &ld.hfe_limit, &ld.kfe_limit};
    for (int j = 0; j < 3; ++j) {
      const Isometry3d X_WL = X_WB0 * X_BL[j];
      RobotBody rb =
          make_body(ld.name + "_" + links[j]->name, X_WL, MassProperties::From(links[j]->inertial));
      w.bodies.push_back(rb);
      add_shapes(w.bodies.back(), X_WL, links[j]->shapes, Isometry3d::Identity(), kLeg,
                 {j == 2 ? GeomInfo::kFootGeom : GeomInfo::kRobotGeom, j == 2 ? leg : -1});
      dBodyID parent = j == 0 ? w.bodies[0].body : w.bodies[w.bodies.size() - 2].body;
      dJointID hinge = dJointCreateHinge(w.world, nullptr);
      dJointAttach(hinge, rb.body, parent);
      const Vector3d anchor = X_WL.translation();
      const Vector3d axis = X_WL.linear() * axes[j];
      dJointSetHingeAnchor(hinge, anchor.x(), anchor.y(), anchor.z());
      dJointSetHingeAxis(hinge, axis.x(), axis.y(), axis.z());
      dJointSetHingeParam(hinge, dParamLoStop, limits[j]->lower);
      dJointSetHingeParam(hinge, dParamHiStop, limits[j]->upper);
      Actuator& act = w.legs[3 * leg + j];
      act.joint = hinge;
      act.effort = robot.legs.effort_limit;
    }
  }

  // Arm links 1..7 (link 0 is welded to the trunk), gripper palm and camera on the bracelet.
  model::ArmKinematics kin;
  model_.arm().ForwardKinematics(ArmVector::Zero(), &kin);
  const Isometry3d X_WA = X_WB0 * X_BA;
  w.X_BraceletEE = robot.arm.end_effector.origin.ToIsometry();
  w.X_EEC = robot.camera.optical_frame.ToIsometry();
  const auto& g = robot.gripper;
  for (int i = 1; i <= 7; ++i) {
    const Isometry3d X_WL = X_WA * kin.X_AL[i];
    MassProperties m_L = MassProperties::From(robot.arm.links[i].inertial);
    if (i == 7) {  // the gripper without its fingers rides on the bracelet
      MassProperties palm = MassProperties::From(g.inertial);
      palm.mass -= 2 * g.finger_mass;
      m_L = m_L.Combined(palm.Transformed(w.X_BraceletEE));
    }
    RobotBody rb = make_body(robot.arm.links[i].name, X_WL, m_L);
    w.bodies.push_back(rb);
    add_shapes(w.bodies.back(), X_WL, robot.arm.links[i].shapes, Isometry3d::Identity(),
               i <= 2 ? kArmNear : kArm, {GeomInfo::kRobotGeom, -1});
    if (i == 7) {
      add_shapes(w.bodies.back(), X_WL, g.palm.shapes, w.X_BraceletEE, kArm,
                 {GeomInfo::kRobotGeom, -1});
      add_shapes(w.bodies.back(), X_WL, robot.camera.shapes, w.X_BraceletEE, kArm,
                 {GeomInfo::kRobotGeom, -1});
    }
    dBodyID parent = i == 1 ? w.bodies[0].body : w.bodies[w.bodies.size() - 2].body;
    const auto& jd = robot.arm.joints[i - 1];
    dJointID hinge = dJointCreateHinge(w.world, nullptr);
    dJointAttach(hinge, rb.body, parent);
    const Vector3d anchor = X_WL.translation();
    const Vector3d axis = X_WL.linear() * jd.axis;
    dJointSetHingeAnchor(hinge, anchor.x(), anchor.y(), anchor.z());
    dJointSetHingeAxis(hinge, axis.x(), axis.y(), axis.z());
    Actuator& act = w.arm[i - 1];
    act.joint = hinge;
    act.effort = jd.effort_limit;
    act.continuous = !jd.limit.has_value();
    if (jd.limit) {
      dJointSetHingeParam(hinge, dParamLoStop, jd.limit->lower);
      dJointSetHingeParam(hinge, dParamHiStop, jd.limit->upper);
    }
  }

  // Fingers: boxes on prismatic joints along the opening axis, built fully open.
  w.stroke = g.stroke;
  w.opening_axis_EE = g.opening_axis.normalized();
  w.finger_depth = g.finger.depth;
  w.finger_z = g.finger.base_z + 0.5 * g.finger.length;
  const Isometry3d X_WEE = X_WA * kin.X_AL[7] * w.X_BraceletEE;
  for (int f = 0; f < 2; ++f) {
    const double sign = f == 0 ? 1.0 : -1.0;
    Isometry3d X_EEF = Isometry3d::Identity();
    X_EEF.translation() = sign * (0.5 * g.stroke + 0.5 * g.finger.depth) * w.opening_axis_EE +
                          w.finger_z * Vector3d::UnitZ();
    const Isometry3d X_WF = X_WEE * X_EEF;
    MassProperties m;
    m.mass = g.finger_mass;
    const double a = g.finger.depth, b = g.finger.width, c = g.finger.length;
    m.inertia =
        (Eigen::Vector3d(b * b + c * c, a * a + c * c, a * a + b * b) * m.mass / 12.0).asDiagonal();
    RobotBody rb = make_body(std::string(f == 0 ? "finger_left" : "finger_right"), X_WF, m);
    w.bodies.push_back(rb);
    dGeomID geom = dCreateBox(w.space, a, b, c);
    dGeomSetBody(geom, rb.body);
    w.TagGeom(geom, kFinger, {GeomInfo::kFingerGeom, f});
    VisualShape v;
    v.shape = ShapeType::kBox;
    v.size = Vector3d(a, b, c);
    v.color = Rgb(g.finger_color);
    v.id = visual_id++;
    v.robot = true;
    w.visual_geoms.emplace_back(geom, v);
    dJointID slider = dJointCreateSlider(w.world, nullptr);
    dJointAttach(slider, rb.body, w.bodies[w.finger_first - 1].body);
    const Vector3d axis = X_WEE.linear() * (sign * w.opening_axis_EE);
    dJointSetSliderAxis(slider, axis.x(), axis.y(), axis.z());
    dJointSetSliderParam(slider, dParamLoStop, -0.5 * g.stroke);
    dJointSetSliderParam(slider, dParamHiStop, 0.0);
    w.finger_joints[f] = slider;
  }
  w.arm_first = 13;
  w.finger_first = 20;

  SetRobotConfiguration(Isometry3d(Eigen::Translation3d(0, 0, robot.trunk.nominal_height)),
                        model_.home_leg_q(), model_.arm().home_q(), g.stroke);
}

World::~World() {
  if (!impl_) return;
  dJointGroupDestroy(impl_->contacts);
  dSpaceDestroy(impl_->space);
  dWorldDestroy(impl_->world);
}

void World::SetRobotConfiguration(const Isometry3d& X_WB, const LegJointVector& q_legs,
                                  const ArmVector& q_arm, double gripper_opening) {
  Impl& w = *impl_;
  SetBodyPose(w.bodies[0].body, X_WB * w.bodies[0].X_LB);
  for (int leg = 0; leg < 4; ++leg) {
    const auto X_BL =
        model_.leg(static_cast<model::LegId>(leg)).LinkPoses(q_legs.segment<3>(3 * leg));
    for (int j = 0; j < 3; ++j) {
      RobotBody& rb = w.bodies[1 + 3 * leg + j];
      SetBodyPose(rb.body, X_WB * X_BL[j] * rb.X_LB);
    }
  }
  model::ArmKinematics kin;
  model_.arm().ForwardKinematics(q_arm, &kin);
  const Isometry3d X_WA = X_WB * model_.arm().X_BA();
  for (int i = 1; i <= 7; ++i) {
    RobotBody& rb = w.bodies[w.arm_first + i - 1];
    SetBodyPose(rb.body, X_WA * kin.X_AL[i] * rb.X_LB);
  }
  const double opening = std::clamp(gripper_opening, 0.0, w.stroke);
  const Isometry3d X_WEE = X_WA * kin.X_AL[7] * w.X_BraceletEE;
  for (int f = 0; f < 2; ++f) {
    const double sign = f == 0 ? 1.0 : -1.0;
    Isometry3d X_EEF = Isometry3d::Identity();
    X_EEF.translation() = sign * (0.5 * opening + 0.5 * w.finger_depth) * w.opening_axis_EE +
                          w.finger_z * Vector3d::UnitZ();
    SetBodyPose(w.bodies[w.finger_first + f].body, X_WEE * X_EEF);
  }
  // Joint read-outs restart from the new configuration.
  for (int i = 0; i < 12; ++i) {
    w.legs[i].q = q_legs[i];
    w.legs[i].qd = 0;
  }
  for (int i = 0; i < 7; ++i) {
    Actuator& a = w.arm[i];
    a.ode_angle_prev = dJointGetHingeAngle(a.joint);
    a.unwrapped = q_arm[i];
    a.q = q_arm[i];
    a.qd = 0;
  }
  w.v_WB_prev.setZero();
}

bool World::Load(const SceneSpec& scene, std::string* error) {
  Impl& w = *impl_;
  // Nothing absurd reaches ODE: a scenario pose of 1e300 aborted the simulator in a step.
  if (!CheckPose(scene.X_WB, "scenario '" + scene.name + "': robot start pose", error))
    return false;
  for (const ObjectSpec& o : scene.objects) {
    const std::string what = "scenario '" + scene.name + "': object '" + o.name + "'";
    if (!CheckPose(o.X_WO, what, error)) return false;
    if (!o.size.allFinite() || o.size.maxCoeff() > kMaxCoordinate || !std::isfinite(o.mass) ||
        o.mass < 0 || o.mass > 1e6 || !std::isfinite(o.friction) || o.friction < 0) {
      if (error) *error = what + ": size, mass or friction is not finite or out of range";
      return false;
    }
    for (const auto& m : o.motion)
      if (!Bounded(m.v_W, kMaxSpeed) || !std::isfinite(m.t) || !std::isfinite(m.duration)) {
        if (error) *error = what + ": motion is not finite or faster than 100 m/s";
        return false;
      }
  }
  failure_.clear();
  // Remove the previous objects.
  for (auto& o : w.objects) {
    dGeomDestroy(o.geom);
    if (o.body) {
      w.named_bodies.erase(o.spec.name);
      dBodyDestroy(o.body);
    }
  }
  w.objects.clear();
  w.visual_geoms.erase(std::remove_if(w.visual_geoms.begin(), w.visual_geoms.end(),
                                      [](const auto& v) { return !v.second.robot; }),
                       w.visual_geoms.end());
  w.forces.clear();
  dJointGroupEmpty(w.contacts);

  // QuickStep reorders constraints with ODE's global random generator: reseed it so the same
  // scene and commands give the same trajectory, run after run.
  dRandSetSeed(0);
  scene_ = scene;
  w.objects.reserve(scene.objects.size());
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const ObjectSpec& s = scene.objects[i];
    if (w.named_bodies.count(s.name)) {
      if (error) *error = "object '" + s.name + "' has the name of a robot body";
      return false;
    }
    ObjectBody o;
    o.spec = s;
    o.geom = CreateShapeGeom(w.space, s.shape, s.size);
    if (!s.is_static) {
      o.body = dBodyCreate(w.world);
      dMass m;
      switch (s.shape) {
        case ShapeType::kSphere:
          dMassSetSphereTotal(&m, s.mass, s.size.x());
          break;
        case ShapeType::kBox:
          dMassSetBoxTotal(&m, s.mass, s.size.x(), s.size.y(), s.size.z());
          break;
        case ShapeType::kCylinder:
          dMassSetCylinderTotal(&m, s.mass, 3, s.size.x(), s.size.y());
          break;
        case ShapeType::kCapsule:
          dMassSetCapsuleTotal(&m, s.mass, 3, s.size.x(), s.size.y());
          break;
        case ShapeType::kPlane:
          break;
      }
      dBodySetMass(o.body, &m);
      dGeomSetBody(o.geom, o.body);
      SetBodyPose(o.body, s.X_WO);
      w.named_bodies[s.name] = o.body;
    } else {
      dMatrix3 R;
      ToOde(s.X_WO.linear(), R);
      dGeomSetRotation(o.geom, R);
      dGeomSetPosition(o.geom, s.X_WO.translation().x(), s.X_WO.translation().y(),
                       s.X_WO.translation().z());
    }
    w.TagGeom(o.geom, s.is_static ? kObstacle : kObject,
              {s.is_static ? GeomInfo::kObstacleGeom : GeomInfo::kObjectGeom, static_cast<int>(i)});
    o.start_z = s.X_WO.translation().z();
    VisualShape v;
    v.shape = s.shape;
    v.size = s.size;
    v.color = s.color;
    v.id = 1000 + static_cast<int>(i);
    w.visual_geoms.emplace_back(o.geom, v);
    w.objects.push_back(o);
  }
  const ArmVector q_arm = scene.arm_q.value_or(model_.arm().home_q());
  Isometry3d X_WB = scene.X_WB;
  SetRobotConfiguration(X_WB, model_.home_leg_q(), q_arm, w.stroke);
  time_us_ = 0;
  w.leg_cmd_time = w.arm_cmd_time = -1;
  leg_damping_ = arm_damping_ = true;
  w.gripper_force_applied = 0;
  return true;
}

void World::SetLegCommand(const leg_command_t& cmd) {
  if (estop_) {
    ++estop_ignored_commands_;
    return;
  }
  impl_->leg_cmd = cmd;
  impl_->leg_cmd_time = time_us_;
}

void World::SetArmCommand(const arm_command_t& cmd) {
  if (estop_) {
    ++estop_ignored_commands_;
    return;
  }
  impl_->arm_cmd = cmd;
  impl_->arm_cmd_time = time_us_;
}

void World::SetEstop(bool engaged) {
  if (engaged == estop_) return;
  estop_ = engaged;
  // Either way no command from before counts: engaged, damping; released, damping until the
  // controllers command again (as before their first command).
  impl_->leg_cmd_time = impl_->arm_cmd_time = -1;
  if (engaged) leg_damping_ = arm_damping_ = true;
}

namespace {

// The low-level law on one hinge. Damping (and the spring through the velocity target) acts
// implicitly through the joint motor; the feed-forward torque is added explicitly.
void ApplyJointLaw(Actuator& a, double tau_ff, double q_des, double qd_des, double kp, double kd) {
  const double e = q_des - a.q;
  const double ed = qd_des - a.qd;
  tau_ff = std::clamp(tau_ff, -a.effort, a.effort);
  a.tau = std::clamp(tau_ff + kp * e + kd * ed, -a.effort, a.effort);
  if (kd > 1e-9) {
    const double authority = std::max(0.0, a.effort - std::abs(tau_ff));
    dJointSetHingeParam(a.joint, dParamVel, qd_des + kp / kd * e);
    dJointSetHingeParam(a.joint, dParamFMax, authority);
    dJointSetHingeParam(a.joint, dParamCFM, 1.0 / kd);
    dJointAddHingeTorque(a.joint, tau_ff);
  } else {
    dJointSetHingeParam(a.joint, dParamFMax, 0.0);
    dJointAddHingeTorque(a.joint, a.tau);
  }
}

}  // namespace

void World::Step() {
  if (!failure_.empty()) return;  // the physics state is unusable after an ODE error
  try {
    StepPhysics();
  } catch (const OdeError& e) {
    failure_ = std::string(e.what()) + " (at " + std::to_string(time_us_) + " us)";
  }
}

void World::StepPhysics() {
  Impl& w = *impl_;
  const int64_t timeout_us = std::llround(options_.watchdog_timeout * 1e6);

  // Watchdog per subsystem.
  const bool leg_fresh = w.leg_cmd_time >= 0 && time_us_ - w.leg_cmd_time <= timeout_us;
  const bool arm_fresh = w.arm_cmd_time >= 0 && time_us_ - w.arm_cmd_time <= timeout_us;
  if (!leg_fresh && !leg_damping_ && w.leg_cmd_time >= 0) ++leg_watchdog_trips_;
  if (!arm_fresh && !arm_damping_ && w.arm_cmd_time >= 0) ++arm_watchdog_trips_;
  leg_damping_ = !leg_fresh;
  arm_damping_ = !arm_fresh;

  for (int i = 0; i < 12; ++i) {
    const leg_command_t& c = w.leg_cmd;
    if (leg_damping_)
      ApplyJointLaw(w.legs[i], 0, w.legs[i].q, 0, 0, options_.leg_damping_kd);
    else
      ApplyJointLaw(w.legs[i], c.tau_ff[i], c.q_des[i], c.qd_des[i], c.kp[i], c.kd[i]);
  }
  for (int i = 0; i < 7; ++i) {
    const arm_command_t& c = w.arm_cmd;
    if (arm_damping_)
      ApplyJointLaw(w.arm[i], 0, w.arm[i].q, 0, 0, options_.arm_damping_kd);
    else
      ApplyJointLaw(w.arm[i], c.tau_ff[i], c.q_des[i], c.qd_des[i], c.kp[i], c.kd[i]);
  }

  // Gripper: each finger's slider motor; closing pushes with at most the commanded force.
  {
    const arm_command_t& c = w.arm_cmd;
    int8_t mode = arm_damping_ ? arm_command_t::GRIPPER_HOLD : c.gripper_mode;
    for (int f = 0; f < 2; ++f) {
      const double pos = dJointGetSliderPosition(w.finger_joints[f]);  // -stroke/2 .. 0
      double vel = 0, fmax = options_.gripper_open_force;
      switch (mode) {
        case arm_command_t::GRIPPER_CLOSE:
          vel = -options_.gripper_speed;
          fmax = std::max(0.0, c.gripper_force);
          break;
        case arm_command_t::GRIPPER_OPEN:
        case arm_command_t::GRIPPER_POSITION: {
          const double target = mode == arm_command_t::GRIPPER_OPEN && c.gripper_opening <= 0
                                    ? w.stroke
                                    : std::clamp(c.gripper_opening, 0.0, w.stroke);
          const double target_pos = 0.5 * target - 0.5 * w.stroke;
          vel = std::clamp(20.0 * (target_pos - pos), -options_.gripper_speed,
                           options_.gripper_speed);
          if (mode == arm_command_t::GRIPPER_POSITION && c.gripper_force > 0)
            fmax = c.gripper_force;
          break;
        }
        default:
          vel = 0;
          break;
      }
      dJointSetSliderParam(w.finger_joints[f], dParamVel, vel);
      dJointSetSliderParam(w.finger_joints[f], dParamFMax, fmax);
    }
    w.gripper_force_applied = mode == arm_command_t::GRIPPER_CLOSE ? c.gripper_force : 0.0;
  }

  // Scenario motion and external pushes. A motion segment carries the object as a sliding body,
  // translation only, its contacts without friction: driven at its centre against its base's
  // friction, a bottle or a box would otherwise tip over in the first centimetres and, lying,
  // roll on for ever (ODE contacts have no rolling resistance). After the segment, friction
  // stops it where it is.
  const double t = 1e-6 * static_cast<double>(time_us_);
  for (auto& o : w.objects) {
    if (!o.body) continue;
    o.carried = false;
    for (const auto& m : o.spec.motion) {
      if (t >= m.t && t < m.t + m.duration) {
        o.carried = true;
        const dReal* v = dBodyGetLinearVel(o.body);
        dBodySetLinearVel(o.body, m.v_W.x(), m.v_W.y(), m.v_W.z() != 0 ? m.v_W.z() : v[2]);
        dBodySetAngularVel(o.body, 0, 0, 0);
      }
    }
    o.finger_contact[0] = o.finger_contact[1] = false;
  }
  for (const auto& f : w.forces)
    if (time_us_ < f.until_us) dBodyAddForce(f.body, f.f_W.x(), f.f_W.y(), f.f_W.z());

  // Collisions and the step.
  w.feedback_used = 0;
  w.foot_contact.fill(false);
  w.trunk_ground_contact = false;
  dSpaceCollide(w.space, &w, &Impl::NearCallback);
  dWorldQuickStep(w.world, options_.step);
  dJointGroupEmpty(w.contacts);
  time_us_ += std::llround(options_.step * 1e6);

  // Read-outs: feet, joints, IMU.
  w.foot_force.fill(0.0);
  for (int i = 0; i < w.feedback_used; ++i) {
    const dJointFeedback& fb = w.feedback[i];
    // The foot is body 1 or body 2 of the contact; the ground pushes up on it.
    w.foot_force[w.feedback_foot[i]] += std::max(std::abs(fb.f1[2]), std::abs(fb.f2[2]));
  }
  for (int leg = 0; leg < 4; ++leg) {
    for (int j = 0; j < 3; ++j) {
      Actuator& a = w.legs[3 * leg + j];
      a.q = dJointGetHingeAngle(a.joint);
      a.qd = dJointGetHingeAngleRate(a.joint);
    }
  }
  for (Actuator& a : w.arm) {
    const double ode = dJointGetHingeAngle(a.joint);
    a.unwrapped += WrapAngle(ode - a.ode_angle_prev);
    a.ode_angle_prev = ode;
    a.q = a.unwrapped;
    a.qd = dJointGetHingeAngleRate(a.joint);
  }
  const Isometry3d X_WB_now = X_WB();
  const Vector3d p = X_WB_now.translation();
  dVector3 v;
  dBodyGetPointVel(w.bodies[0].body, p.x(), p.y(), p.z(), v);
  const Vector3d v_WB(v[0], v[1], v[2]);
  w.imu_accel_B =
      X_WB_now.linear().transpose() * ((v_WB - w.v_WB_prev) / options_.step + Vector3d(0, 0, 9.81));
  w.v_WB_prev = v_WB;
  for (auto& o : w.objects) o.finger_contacts = o.finger_contact[0] + o.finger_contact[1];
}

Isometry3d World::X_WB() const {
  return impl_->bodies[0].LinkPose();
}

Isometry3d World::X_WC() const {
  const Impl& w = *impl_;
  return w.bodies[w.arm_first + 6].LinkPose() * w.X_BraceletEE * w.X_EEC;
}

Isometry3d World::X_BC() const {
  return X_WB().inverse() * X_WC();
}

void World::GetRobotState(robot_state_t* s) const {
  const Impl& w = *impl_;
  s->utime = time_us_;
  const Isometry3d X = X_WB();
  const Quaterniond q(X.linear());
  for (int i = 0; i < 3; ++i) s->p_WB[i] = X.translation()[i];
  s->quat_WB[0] = q.w(), s->quat_WB[1] = q.x(), s->quat_WB[2] = q.y(), s->quat_WB[3] = q.z();
  const dReal* w_W = dBodyGetAngularVel(w.bodies[0].body);
  const Vector3d w_B = X.linear().transpose() * V(w_W);
  for (int i = 0; i < 3; ++i) {
    s->v_WB_W[i] = w.v_WB_prev[i];
    s->w_WB_B[i] = w_B[i];
    s->imu_gyro_B[i] = w_B[i];
    s->imu_accel_B[i] = w.imu_accel_B[i];
  }
  for (int i = 0; i < 12; ++i) {
    s->leg_q[i] = w.legs[i].q;
    s->leg_qd[i] = w.legs[i].qd;
    s->leg_tau[i] = w.legs[i].tau;
  }
  for (int i = 0; i < 4; ++i) {
    s->foot_contact[i] = w.foot_contact[i];
    s->foot_force[i] = w.foot_force[i];
  }
  for (int i = 0; i < 7; ++i) {
    s->arm_q[i] = w.arm[i].q;
    s->arm_qd[i] = w.arm[i].qd;
    s->arm_tau[i] = w.arm[i].tau;
  }
  const double opening = w.stroke + dJointGetSliderPosition(w.finger_joints[0]) +
                         dJointGetSliderPosition(w.finger_joints[1]);
  s->gripper_opening = std::clamp(opening, 0.0, w.stroke);
  // A closing gripper that has stalled is pressing with its force limit.
  const bool stalled =
      std::abs(dJointGetSliderPositionRate(w.finger_joints[0])) < 1e-3 && s->gripper_opening > 1e-3;
  s->gripper_force = w.gripper_force_applied > 0 && stalled ? w.gripper_force_applied : 0.0;
  s->leg_mode = leg_damping_ ? robot_state_t::MODE_DAMPING : robot_state_t::MODE_COMMANDED;
  s->arm_mode = arm_damping_ ? robot_state_t::MODE_DAMPING : robot_state_t::MODE_COMMANDED;
}

void World::GetTruth(sim_truth_t* t) const {
  const Impl& w = *impl_;
  t->utime = time_us_;
  const Isometry3d X = X_WB();
  const Quaterniond q(X.linear());
  for (int i = 0; i < 3; ++i) {
    t->p_WB[i] = X.translation()[i];
    t->v_WB_W[i] = w.v_WB_prev[i];
  }
  t->quat_WB[0] = q.w(), t->quat_WB[1] = q.x(), t->quat_WB[2] = q.y(), t->quat_WB[3] = q.z();
  t->num_objects = static_cast<int32_t>(w.objects.size());
  t->objects.resize(w.objects.size());
  t->object_lifted = t->object_held = false;
  t->target_lift = 0;
  for (std::size_t i = 0; i < w.objects.size(); ++i) {
    const ObjectBody& o = w.objects[i];
    object_truth_t& ot = t->objects[i];
    ot.name = o.spec.name;
    ot.class_name = o.spec.class_name;
    Isometry3d X_WO = o.spec.X_WO;
    Vector3d v_W = Vector3d::Zero();
    if (o.body) {
      X_WO = BodyPose(o.body);
      v_W = V(dBodyGetLinearVel(o.body));
    }
    const Quaterniond qo(X_WO.linear());
    for (int k = 0; k < 3; ++k) ot.p_W[k] = X_WO.translation()[k], ot.v_W[k] = v_W[k];
    ot.quat_W[0] = qo.w(), ot.quat_W[1] = qo.x(), ot.quat_W[2] = qo.y(), ot.quat_W[3] = qo.z();
    ot.gripper_contacts = o.finger_contacts;
    ot.static_object = o.spec.is_static;
    if (o.spec.name == scene_.target_name) {
      t->target_lift = X_WO.translation().z() - o.start_z;
      t->object_lifted = t->target_lift >= scene_.lift_height;
      t->object_held = t->object_lifted && o.finger_contacts == 2;
    }
  }
  t->target_name = scene_.target_name;
  const Vector3d z_B = X.linear().col(2);
  const double tilt = std::acos(std::clamp(z_B.z(), -1.0, 1.0));
  t->robot_fallen = X.translation().z() < options_.fallen_height || tilt > options_.fallen_tilt ||
                    w.trunk_ground_contact;
  t->scenario = scene_.name;
}

bool World::SetObjectPose(const std::string& name, const Isometry3d& X_WO, std::string* error) {
  if (!CheckPose(X_WO, "object '" + name + "'", error)) return false;
  for (auto& o : impl_->objects) {
    if (o.spec.name != name) continue;
    if (o.body) {
      SetBodyPose(o.body, X_WO);
    } else {
      dMatrix3 R;
      ToOde(X_WO.linear(), R);
      dGeomSetRotation(o.geom, R);
      dGeomSetPosition(o.geom, X_WO.translation().x(), X_WO.translation().y(),
                       X_WO.translation().z());
      o.spec.X_WO = X_WO;
    }
    return true;
  }
  if (error) *error = "no object named '" + name + "'";
  return false;
}

bool World::SetObjectVelocity(const std::string& name, const Vector3d& v_W, const Vector3d& w_W,
                              std::string* error) {
  if (!Bounded(v_W, kMaxSpeed) || !Bounded(w_W, kMaxSpeed)) {
    if (error)
      *error = "object '" + name + "': velocity " + Text(v_W) + ", " + Text(w_W) +
               " is not finite or beyond 100 m/s, rad/s";
    return false;
  }
  for (auto& o : impl_->objects) {
    if (o.spec.name != name) continue;
    if (!o.body) {
      if (error) *error = "object '" + name + "' is static";
      return false;
    }
    dBodySetLinearVel(o.body, v_W.x(), v_W.y(), v_W.z());
    dBodySetAngularVel(o.body, w_W.x(), w_W.y(), w_W.z());
    return true;
  }
  if (error) *error = "no object named '" + name + "'";
  return false;
}

bool World::ApplyForce(const std::string& body, const Vector3d& f_W, double duration,
                       std::string* error) {
  if (!Bounded(f_W, kMaxForce) || !std::isfinite(duration) || duration < 0 || duration > 3600) {
    if (error)
      *error = "force " + Text(f_W) + " N for " + std::to_string(duration) + " s on '" + body +
               "': not finite, beyond 10000 N per axis, or outside 0..3600 s";
    return false;
  }
  auto it = impl_->named_bodies.find(body);
  if (it == impl_->named_bodies.end()) {
    if (error) *error = "no body named '" + body + "'";
    return false;
  }
  impl_->forces.push_back({it->second, f_W, time_us_ + std::llround(duration * 1e6)});
  return true;
}

const std::vector<VisualShape>& World::UpdateVisuals() {
  Impl& w = *impl_;
  w.visuals.resize(w.visual_geoms.size());
  for (std::size_t i = 0; i < w.visual_geoms.size(); ++i) {
    const auto& [geom, shape] = w.visual_geoms[i];
    VisualShape& v = w.visuals[i];
    v = shape;
    v.X_WS.linear() = FromOde(dGeomGetRotation(geom));
    v.X_WS.translation() = V(dGeomGetPosition(geom));
  }
  return w.visuals;
}

}  // namespace quadsag::sim
