#include "quadsag/sim/world.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace quadsag::sim {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

model::RobotDescription LoadRobot() {
  model::RobotDescription desc;
  std::string error;
  EXPECT_TRUE(
      model::LoadRobotDescription(QUADSAG_SOURCE_DIR "/configs/robot/robot.yaml", &desc, &error))
      << error;
  return desc;
}

SceneSpec EmptyScene(double height) {
  SceneSpec s;
  s.name = "test";
  s.X_WB = Isometry3d(Eigen::Translation3d(0, 0, height));
  return s;
}

// Joint PD at the home posture plus the static share of the weight on each foot.
leg_command_t HoldLegs(const World& world, const robot_state_t& state, double kp, double kd,
                       bool gravity_feed_forward) {
  leg_command_t cmd{};
  cmd.utime = state.utime;
  const model::LegJointVector home = world.model().home_leg_q();
  const double weight = world.model().total_mass() * 9.81 / 4.0;
  for (int leg = 0; leg < 4; ++leg) {
    const auto& lm = world.model().leg(static_cast<model::LegId>(leg));
    const Vector3d q(state.leg_q[3 * leg], state.leg_q[3 * leg + 1], state.leg_q[3 * leg + 2]);
    const Vector3d tau = -lm.FootJacobian(q).transpose() * Vector3d(0, 0, weight);
    for (int j = 0; j < 3; ++j) {
      const int i = 3 * leg + j;
      cmd.q_des[i] = home[i];
      cmd.kp[i] = kp;
      cmd.kd[i] = kd;
      cmd.tau_ff[i] = gravity_feed_forward ? tau[j] : 0.0;
    }
  }
  return cmd;
}

arm_command_t HoldArm(const World& world, const robot_state_t& state, const model::ArmVector& q_des,
                      double kp, double kd, double payload_at_tcp = 0.0) {
  arm_command_t cmd{};
  cmd.utime = state.utime;
  model::ArmVector q;
  for (int i = 0; i < 7; ++i) q[i] = state.arm_q[i];
  // Gravity in the arm base frame through the trunk's current attitude.
  const Eigen::Quaterniond q_WB(state.quat_WB[0], state.quat_WB[1], state.quat_WB[2],
                                state.quat_WB[3]);
  const Eigen::Matrix3d R_WA = q_WB.toRotationMatrix() * world.model().arm().X_BA().linear();
  model::ArmModel arm = world.model().arm();
  arm.set_gravity_A(R_WA.transpose() * Vector3d(0, 0, -9.81));
  if (payload_at_tcp > 0) {
    model::MassProperties payload;
    payload.mass = payload_at_tcp;
    payload.com = world.model().arm().FramePose(q, model::ArmFrame::kEndEffector).inverse() *
                  world.model().arm().FramePose(q, model::ArmFrame::kToolCentre).translation();
    arm.SetObjectPayload(payload);
  }
  const model::ArmVector g = arm.GravityTorque(q);
  for (int i = 0; i < 7; ++i) {
    cmd.q_des[i] = q_des[i];
    cmd.kp[i] = kp;
    cmd.kd[i] = kd;
    cmd.tau_ff[i] = g[i];
  }
  cmd.gripper_mode = arm_command_t::GRIPPER_HOLD;
  return cmd;
}

TEST(World, StandsTenSecondsOnJointPdAtHome) {
  const auto desc = LoadRobot();
  World world(desc, WorldOptions{});
  ASSERT_TRUE(world.Load(EmptyScene(desc.trunk.nominal_height), nullptr));
  robot_state_t state;
  world.GetRobotState(&state);
  const double start_height = state.p_WB[2];
  double min_h = 1e9, max_h = -1e9;
  for (int k = 0; k < 10000; ++k) {
    world.GetRobotState(&state);
    if (k % 4 == 0) world.SetLegCommand(HoldLegs(world, state, 400, 26, false));
    world.SetArmCommand(HoldArm(world, state, world.model().arm().home_q(), 50, 5));
    world.Step();
    if (k > 500) {
      min_h = std::min(min_h, state.p_WB[2]);
      max_h = std::max(max_h, state.p_WB[2]);
    }
  }
  world.GetRobotState(&state);
  std::printf("trunk height over 10 s: start %.3f, min %.3f, max %.3f m\n", start_height, min_h,
              max_h);
  EXPECT_NEAR(state.p_WB[2], start_height, 0.03);
  EXPECT_GT(min_h, start_height - 0.03);
  EXPECT_LT(max_h, start_height + 0.03);
  for (int f = 0; f < 4; ++f) EXPECT_TRUE(state.foot_contact[f]) << f;
  double total = 0;
  for (int f = 0; f < 4; ++f) total += state.foot_force[f];
  EXPECT_NEAR(total, world.model().total_mass() * 9.81, 0.1 * world.model().total_mass() * 9.81);
  EXPECT_EQ(state.leg_mode, int8_t{robot_state_t::MODE_COMMANDED});
  sim_truth_t truth;
  world.GetTruth(&truth);
  EXPECT_FALSE(truth.robot_fallen);
}
}  // namespace
}  // namespace quadsag::sim

namespace quadsag::sim {
namespace {

model::ArmVector ArmQ(const robot_state_t& s) {
  model::ArmVector q;
  for (int i = 0; i < 7; ++i) q[i] = s.arm_q[i];
  return q;
}

TEST(World, ArmHeldByGravityCompensationAndPdStaysWithinTwoMillimetres) {
  const auto desc = LoadRobot();
  World world(desc, WorldOptions{});
  ASSERT_TRUE(world.Load(EmptyScene(desc.trunk.nominal_height), nullptr));
  robot_state_t state;
  world.GetRobotState(&state);
  const model::ArmVector home = world.model().arm().home_q();
  const Eigen::Isometry3d X_AEE0 =
      world.model().arm().FramePose(home, model::ArmFrame::kEndEffector);
  double worst = 0;
  for (int k = 0; k < 5000; ++k) {
    world.GetRobotState(&state);
    if (k % 4 == 0) world.SetLegCommand(HoldLegs(world, state, 400, 26, true));
    world.SetArmCommand(HoldArm(world, state, home, 60, 6));
    world.Step();
    if (k > 1000) {  // after the trunk has settled on its legs
      const Eigen::Isometry3d X_AEE =
          world.model().arm().FramePose(ArmQ(state), model::ArmFrame::kEndEffector);
      worst = std::max(worst, (X_AEE.translation() - X_AEE0.translation()).norm());
    }
  }
  std::printf("end-effector drift relative to the arm base: %.2f mm\n", 1e3 * worst);
  EXPECT_LT(worst, 0.002) << "end-effector moved " << worst << " m relative to the arm base";
}

TEST(World, WatchdogDampsTheArmAndRecovers) {
  const auto desc = LoadRobot();
  World world(desc, WorldOptions{});
  ASSERT_TRUE(world.Load(EmptyScene(desc.trunk.nominal_height), nullptr));
  robot_state_t state;
  for (int k = 0; k < 200; ++k) {
    world.GetRobotState(&state);
    world.SetArmCommand(HoldArm(world, state, world.model().arm().home_q(), 60, 6));
    world.Step();
  }
  world.GetRobotState(&state);
  EXPECT_EQ(state.arm_mode, int8_t{robot_state_t::MODE_COMMANDED});
  for (int k = 0; k < 50; ++k) world.Step();  // exactly the timeout: still commanded
  world.GetRobotState(&state);
  EXPECT_EQ(state.arm_mode, int8_t{robot_state_t::MODE_COMMANDED});
  world.Step();
  world.Step();
  world.GetRobotState(&state);
  EXPECT_EQ(state.arm_mode, int8_t{robot_state_t::MODE_DAMPING});
  EXPECT_EQ(world.arm_watchdog_trips(), 1);
  world.SetArmCommand(HoldArm(world, state, world.model().arm().home_q(), 60, 6));
  world.Step();
  world.GetRobotState(&state);
  EXPECT_EQ(state.arm_mode, int8_t{robot_state_t::MODE_COMMANDED});
}

// The gripper closes on a 0.5 kg cylinder standing on the ground and the arm lifts it 20 cm:
// friction alone must hold it (the object may slip at most 1 cm relative to the fingers).
TEST(World, GripperLiftsAHalfKiloCylinderWithoutSlipping) {
  const auto desc = LoadRobot();
  World world(desc, WorldOptions{});
  const model::ArmModel& arm = world.model().arm();
  const Eigen::Isometry3d X_WB(Eigen::Translation3d(0, 0, desc.trunk.nominal_height));
  const Eigen::Isometry3d X_WA = X_WB * arm.X_BA();

  // Top-down grasp: tool z pointing down, fingers closing along world y.
  // On a table: from a 0.7 m high mount the arm cannot reach the ground without pitching the
  // base (the thesis pitches it); the gripper is what is tested here.
  const double radius = 0.03, length = 0.15, table_height = 0.30;
  const Vector3d p_WObject(0.95, 0.0, table_height + 0.5 * length);
  Eigen::Isometry3d X_WTcp = Eigen::Isometry3d::Identity();
  X_WTcp.linear() << 0, 1, 0,  //
      1, 0, 0,                 //
      0, 0, -1;
  X_WTcp.translation() = p_WObject + Vector3d(0, 0, 0.5 * length - 0.03);
  model::IkTarget target;
  target.frame = model::ArmFrame::kToolCentre;
  target.X_AF = X_WA.inverse() * X_WTcp;
  model::ArmVector seed = arm.home_q();
  const model::IkResult grasp_ik = arm.SolveIk(target, seed, model::IkOptions{});
  ASSERT_TRUE(grasp_ik.converged) << model::IkStatusName(grasp_ik.status);

  SceneSpec scene = EmptyScene(desc.trunk.nominal_height);
  ObjectSpec cyl;
  cyl.name = "cylinder";
  cyl.class_name = "bottle";
  cyl.shape = ShapeType::kCylinder;
  cyl.size = Vector3d(radius, length, 0);
  cyl.mass = 0.5;
  cyl.friction = 0.9;
  cyl.X_WO = Eigen::Isometry3d(Eigen::Translation3d(p_WObject));
  scene.objects.push_back(cyl);
  ObjectSpec table;
  table.name = "table";
  table.shape = ShapeType::kBox;
  table.size = Vector3d(0.3, 0.3, table_height);
  table.is_static = true;
  table.X_WO = Eigen::Isometry3d(Eigen::Translation3d(p_WObject.x(), 0, 0.5 * table_height));
  scene.objects.push_back(table);
  scene.target_name = "cylinder";
  scene.arm_q = grasp_ik.q;
  ASSERT_TRUE(world.Load(scene, nullptr));

  // Waypoints straight up, solved once up front.
  std::vector<model::ArmVector> path;
  model::ArmVector q = grasp_ik.q;
  for (int i = 0; i <= 100; ++i) {
    // 21 cm commanded: the trunk gives a few millimetres under the extra load.
    target.X_AF = X_WA.inverse() * (Eigen::Translation3d(0, 0, 0.21 * i / 100.0) * X_WTcp);
    const model::IkResult r = arm.SolveIk(target, q, model::IkOptions{});
    ASSERT_TRUE(r.converged) << i;
    q = r.q;
    path.push_back(q);
  }

  robot_state_t state;
  sim_truth_t truth;
  double tcp_z0 = 0, obj_z0 = 0;
  for (int k = 0; k < 4500; ++k) {
    world.GetRobotState(&state);
    if (k % 4 == 0) world.SetLegCommand(HoldLegs(world, state, 400, 26, true));
    // 0-0.5 s settle open, 0.5-1.2 s close, 1.2-3.2 s lift along the path, then hold.
    const int waypoint = std::clamp((k - 1200) / 20, 0, 100);
    // Once closed, the gravity model carries the object as a payload at the tool centre.
    arm_command_t cmd = HoldArm(world, state, path[waypoint], 200, 15, k >= 1200 ? 0.5 : 0.0);
    cmd.gripper_mode = k < 500 ? arm_command_t::GRIPPER_OPEN : arm_command_t::GRIPPER_CLOSE;
    cmd.gripper_opening = 0.085;
    cmd.gripper_force = 60;
    world.SetArmCommand(cmd);
    world.Step();
    if (k == 1199) {
      world.GetTruth(&truth);
      obj_z0 = truth.objects[0].p_W[2];
      tcp_z0 =
          (world.X_WB() * arm.X_BA() * arm.FramePose(ArmQ(state), model::ArmFrame::kToolCentre))
              .translation()
              .z();
    }
  }
  world.GetRobotState(&state);
  world.GetTruth(&truth);
  const double tcp_rise =
      (world.X_WB() * arm.X_BA() * arm.FramePose(ArmQ(state), model::ArmFrame::kToolCentre))
          .translation()
          .z() -
      tcp_z0;
  const double obj_rise = truth.objects[0].p_W[2] - obj_z0;
  std::printf("lift: tool centre %.1f mm, object %.1f mm, slip %.1f mm, opening %.1f mm\n",
              1e3 * tcp_rise, 1e3 * obj_rise, 1e3 * std::abs(tcp_rise - obj_rise),
              1e3 * state.gripper_opening);
  EXPECT_GT(tcp_rise, 0.20);
  EXPECT_GT(obj_rise, 0.20);
  EXPECT_LT(std::abs(tcp_rise - obj_rise), 0.01) << "tcp " << tcp_rise << " object " << obj_rise;
  EXPECT_EQ(truth.objects[0].gripper_contacts, 2);
  EXPECT_TRUE(truth.object_lifted);
  EXPECT_TRUE(truth.object_held);
  EXPECT_NEAR(state.gripper_opening, 2 * radius, 0.005);
}

// A loose object of class `name` (its name too).
ObjectSpec LooseObject(const std::string& name, ShapeType shape, const Vector3d& size, double mass,
                       const Isometry3d& X_WO) {
  ObjectSpec o;
  o.name = name;
  o.class_name = name;
  o.shape = shape;
  o.size = size;
  o.mass = mass;
  o.X_WO = X_WO;
  return o;
}

// A loose object given a kick rolls to a stop (the world's object_rolling_resistance): without
// it a nudged ball or lying bottle rolls on at constant speed for ever, out of any view.
TEST(World, AKickedBallAndALyingBottleRollToAStop) {
  const auto desc = LoadRobot();
  World world(desc, WorldOptions{});
  SceneSpec scene = EmptyScene(desc.trunk.nominal_height);
  ObjectSpec ball = LooseObject("ball", ShapeType::kSphere, Vector3d(0.035, 0, 0), 0.1,
                                Isometry3d(Eigen::Translation3d(3.0, 1.0, 0.035)));
  ball.motion.push_back({0.5, 0.1, Vector3d(0.3, 0, 0)});
  scene.objects.push_back(ball);
  ObjectSpec bottle = LooseObject("bottle", ShapeType::kCylinder, Vector3d(0.03, 0.2, 0), 0.3,
                                  Isometry3d(Eigen::Translation3d(3.0, -1.0, 0.03)) *
                                      Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitX()));  // axis y
  bottle.motion.push_back({0.5, 0.1, Vector3d(0.3, 0, 0)});
  scene.objects.push_back(bottle);
  ASSERT_TRUE(world.Load(scene, nullptr));
  sim_truth_t truth;
  for (int k = 0; k < 4000; ++k) world.Step();
  world.GetTruth(&truth);
  for (int i = 0; i < 2; ++i) {
    const auto& t = truth.objects[static_cast<std::size_t>(i)];
    const double travelled = std::hypot(t.p_W[0] - 3.0, t.p_W[1] - (i == 0 ? 1.0 : -1.0));
    const double speed = Vector3d(t.v_W[0], t.v_W[1], t.v_W[2]).norm();
    std::printf("%s: rolled %.3f m after the kick (0.03 m carried), speed %.4f m/s at 4 s\n",
                t.name.c_str(), travelled, speed);
    EXPECT_LT(speed, 0.005) << t.name;
    EXPECT_LT(travelled, 0.20) << t.name;
    EXPECT_GT(travelled, 0.03) << t.name << ": it did roll";
  }
}

// A scenario motion moves the object as a sliding, carried body (translation only): a tall
// bottle pushed at its centre would otherwise tip over on its base's friction and, lying, roll on
// forever (ODE has no rolling resistance), which is not the "slides, then friction stops it" the
// scenarios describe. Tall thin bottles on grippy ground are the worst case.
struct SlideCase {
  const char* name;
  ShapeType shape;
  Vector3d size;
  double friction, speed, duration;
};

void PrintTo(const SlideCase& c, std::ostream* os) {
  *os << c.name;
}

class WorldSlide : public ::testing::TestWithParam<SlideCase> {};

TEST_P(WorldSlide, AScenarioMotionSlidesTheObjectUprightAndFrictionStopsIt) {
  const SlideCase& c = GetParam();
  const auto desc = LoadRobot();
  World world(desc, WorldOptions{});
  SceneSpec scene = EmptyScene(desc.trunk.nominal_height);
  const double half_height = c.shape == ShapeType::kBox ? 0.5 * c.size.z() : 0.5 * c.size.y();
  const Vector3d p_W0(3.0, 1.0, half_height);
  ObjectSpec o = LooseObject(c.shape == ShapeType::kBox ? "box" : "bottle", c.shape, c.size, 0.3,
                             Isometry3d(Eigen::Translation3d(p_W0)));
  o.friction = c.friction;
  const Vector3d v_W(0.6 * c.speed, -0.8 * c.speed, 0);
  o.motion.push_back({1.0, c.duration, v_W});
  scene.objects.push_back(o);
  ASSERT_TRUE(world.Load(scene, nullptr));

  sim_truth_t truth;
  double max_tilt = 0;
  const int steps = static_cast<int>((1.0 + c.duration + 3.0) / WorldOptions{}.step);
  for (int k = 0; k < steps; ++k) {
    world.Step();
    world.GetTruth(&truth);
    const auto& t = truth.objects[0];
    const Eigen::Quaterniond q(t.quat_W[0], t.quat_W[1], t.quat_W[2], t.quat_W[3]);
    const double tilt = std::acos(std::clamp((q * Vector3d::UnitZ()).z(), -1.0, 1.0));
    max_tilt = std::max(max_tilt, tilt);
  }
  const auto& t = truth.objects[0];
  const Vector3d p_W(t.p_W[0], t.p_W[1], t.p_W[2]);
  const Vector3d moved = p_W - p_W0;
  const double speed = Vector3d(t.v_W[0], t.v_W[1], t.v_W[2]).norm();
  std::printf("%s: moved %.3f m (segment %.3f m), max tilt %.1f deg, final speed %.4f m/s\n",
              c.name, moved.head<2>().norm(), c.speed * c.duration, max_tilt * 180 / M_PI, speed);
  EXPECT_LT(max_tilt, 0.15) << "tipped";
  EXPECT_LT(speed, 0.01) << "still moving 3 s after the segment";
  // Where the segment takes it, plus a short slide while friction stops it.
  EXPECT_NEAR(moved.head<2>().norm(), c.speed * c.duration, 0.03);
  EXPECT_NEAR(p_W.z(), half_height, 0.01);
}

INSTANTIATE_TEST_SUITE_P(Objects, WorldSlide,
                         ::testing::Values(SlideCase{"tall_thin_bottle", ShapeType::kCylinder,
                                                     Vector3d(0.028, 0.26, 0), 1.0, 0.2, 3.0},
                                           SlideCase{"squat_bottle", ShapeType::kCylinder,
                                                     Vector3d(0.04, 0.16, 0), 0.6, 0.05, 6.0},
                                           SlideCase{"tall_box", ShapeType::kBox,
                                                     Vector3d(0.04, 0.05, 0.16), 1.0, 0.2, 2.0}),
                         [](const ::testing::TestParamInfo<SlideCase>& i) {
                           return std::string(i.param.name);
                         });

}  // namespace
}  // namespace quadsag::sim
