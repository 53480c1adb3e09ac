// The thesis' bottle scene seen by the simulator's wrist camera: the colour detector must put
// the box centre within 3 px of the projected truth and the bottle within 3 cm in the world, at
// 1 m and 2 m. Frames come from the simulator process logic (SimNode) on memq; the arm holds a
// posture, solved by IK, that points the camera at the bottle.
#include <gtest/gtest.h>

#include <cmath>

#include "quadsag/bus/channels.hpp"
#include "quadsag/bus/publisher.hpp"
#include "quadsag/bus/subscriber.hpp"
#include "quadsag/perception/pipeline.hpp"
#include "quadsag/camera_codec/codec.hpp"
#include "quadsag/render/camera.hpp"
#include "quadsag/simnode/sim_node.hpp"

namespace quadsag {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

struct Result {
  double center_error_px = 1e9;
  double world_error_m = 1e9;
  bool detected = false;
};

Result SeeBottleAt(double ground_distance) {
  Result out;
  std::string error;
  model::RobotDescription desc;
  EXPECT_TRUE(model::LoadRobotDescription(QUADSAG_SOURCE_DIR "/configs/robot/robot.yaml", &desc,
                                          &error))
      << error;
  const model::RobotModel robot(desc);
  const model::ArmModel& arm = robot.arm();
  const Isometry3d X_WB(Eigen::Translation3d(0, 0, desc.trunk.nominal_height));
  const Isometry3d X_WA = X_WB * arm.X_BA();

  // The bottle straight ahead of the camera's home position.
  const Isometry3d X_WC_home = X_WA * arm.FramePose(arm.home_q(), model::ArmFrame::kCamera);
  const Vector3d p_WBottle(X_WC_home.translation().x() + ground_distance, 0.0, 0.11);
  const auto X_WC_look =
      render::LookAt(X_WC_home.translation(), p_WBottle, Vector3d::UnitZ(), &error);
  EXPECT_TRUE(X_WC_look.has_value()) << error;
  model::IkTarget target;
  target.frame = model::ArmFrame::kCamera;
  target.X_AF = X_WA.inverse() * *X_WC_look;
  const model::IkResult ik = arm.SolveIk(target, arm.home_q(), model::IkOptions{});
  EXPECT_TRUE(ik.converged) << model::IkStatusName(ik.status);

  auto bus = bus::Bus::Open("memq://", &error);
  simnode::SimNodeOptions options;
  EXPECT_TRUE(simnode::LoadSimNodeOptions(QUADSAG_SOURCE_DIR "/configs/sim/sim.yaml", &options,
                                          &error));
  options.participants.clear();
  auto node = simnode::SimNode::Create(*bus, desc, options, &error);
  EXPECT_NE(node, nullptr) << error;
  scenario::Scenario scenario;
  EXPECT_TRUE(scenario::LoadScenario(QUADSAG_SOURCE_DIR "/configs/scenarios/bottle_ground.yaml",
                                     &scenario, &error))
      << error;
  const int bottle = scenario.FindObject("bottle1");
  scenario.objects[bottle].pose.xyz = p_WBottle;
  std::array<double, 7> q{};
  for (int i = 0; i < 7; ++i) q[i] = ik.q[i];
  scenario.robot.arm_q = q;
  EXPECT_TRUE(node->LoadScenario(scenario, &error)) << error;

  // Hold the posture: joint PD plus gravity compensation, legs on joint PD.
  bus::Publisher<leg_command_t> legs(*bus, bus::channels::kLegCommand);
  bus::Publisher<arm_command_t> arm_pub(*bus, bus::channels::kArmCommand);
  model::ArmModel arm_model = arm;
  bus::Subscriber<robot_state_t> state(
      *bus, bus::channels::kRobotState, 10, [&](const robot_state_t& s) {
        leg_command_t lc{};
        lc.utime = s.utime;
        for (int i = 0; i < 12; ++i)
          lc.q_des[i] = robot.home_leg_q()[i], lc.kp[i] = 400, lc.kd[i] = 26;
        legs.Publish(lc);
        model::ArmVector qa;
        for (int i = 0; i < 7; ++i) qa[i] = s.arm_q[i];
        const Eigen::Quaterniond q_WB(s.quat_WB[0], s.quat_WB[1], s.quat_WB[2], s.quat_WB[3]);
        arm_model.set_gravity_A((q_WB.toRotationMatrix() * arm.X_BA().linear()).transpose() *
                                Vector3d(0, 0, -9.81));
        const model::ArmVector g = arm_model.GravityTorque(qa);
        arm_command_t ac{};
        ac.utime = s.utime;
        for (int i = 0; i < 7; ++i)
          ac.q_des[i] = ik.q[i], ac.kp[i] = 100, ac.kd[i] = 8, ac.tau_ff[i] = g[i];
        arm_pub.Publish(ac);
      });
  bus::Subscriber<camera_frame_t> frames(*bus, bus::channels::kCamera, 50);
  node->Run(0.6);
  bus->HandleAvailable();
  EXPECT_TRUE(frames.has_message());
  // The frame as the detector process sees it: decoded when the simulator compresses it.
  camera_codec::FrameDecoder decoder;
  const camera_frame_t* raw = decoder.Raw(frames.latest(), &error);
  EXPECT_NE(raw, nullptr) << error;
  if (raw == nullptr) return out;
  const camera_frame_t& f = *raw;

  perception::DetectorConfig config;
  EXPECT_TRUE(perception::LoadDetectorConfig(QUADSAG_SOURCE_DIR "/configs/perception/detector.yaml",
                                             &config, &error))
      << error;
  auto pipeline = perception::DetectionPipeline::Create(config, &error);
  EXPECT_NE(pipeline, nullptr) << error;
  pipeline->SetTargetClass("bottle");
  perception::FrameInput in;
  in.color = {f.color.data(), f.color_intrinsics.width, f.color_intrinsics.height,
              f.color_encoding == camera_frame_t::COLOR_BGR8 ? perception::ColorEncoding::kBgr8
                                                             : perception::ColorEncoding::kRgb8};
  in.color_intrinsics = {f.color_intrinsics.width, f.color_intrinsics.height,
                         f.color_intrinsics.fx, f.color_intrinsics.fy, f.color_intrinsics.cx,
                         f.color_intrinsics.cy};
  in.depth = {f.depth.data(), f.depth_intrinsics.width,
              f.depth_intrinsics.height};
  in.depth_intrinsics = in.color_intrinsics;
  in.depth_min = f.depth_min;
  in.depth_max = f.depth_max;
  in.p_WC = Vector3d(f.p_WC[0], f.p_WC[1], f.p_WC[2]);
  in.quat_WC = Eigen::Quaterniond(f.quat_WC[0], f.quat_WC[1], f.quat_WC[2], f.quat_WC[3]);
  perception::FrameResult r;
  EXPECT_TRUE(pipeline->Process(in, &r, &error)) << error;
  if (!r.track.seen) return out;
  out.detected = true;

  // Truth: the bottle's silhouette box, from densely sampled surface points projected with the
  // frame's own camera pose (a convex body's surface projects onto its silhouette).
  sim_truth_t truth;
  node->world().GetTruth(&truth);
  const auto& o = truth.objects[bottle];
  const Isometry3d X_WO =
      Eigen::Translation3d(o.p_W[0], o.p_W[1], o.p_W[2]) *
      Eigen::Quaterniond(o.quat_W[0], o.quat_W[1], o.quat_W[2], o.quat_W[3]);
  Isometry3d X_WC = Isometry3d::Identity();
  X_WC.linear() = in.quat_WC.toRotationMatrix();
  X_WC.translation() = in.p_WC;
  double u0 = 1e9, u1 = -1e9, v0 = 1e9, v1 = -1e9;
  const double radius = 0.035, length = 0.22;
  for (int i = 0; i <= 40; ++i) {
    for (int k = 0; k < 72; ++k) {
      const double a = 2 * M_PI * k / 72.0;
      for (double rr : {radius, 0.5 * radius, 0.0}) {
        const Vector3d p_O(rr * std::cos(a), rr * std::sin(a), -0.5 * length + length * i / 40.0);
        if (rr < radius && i != 0 && i != 40) continue;  // caps only for inner rings
        const Vector3d p_C = X_WC.inverse() * (X_WO * p_O);
        const double u = in.color_intrinsics.fx * p_C.x() / p_C.z() + in.color_intrinsics.cx;
        const double v = in.color_intrinsics.fy * p_C.y() / p_C.z() + in.color_intrinsics.cy;
        u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
      }
    }
  }
  const auto& d = r.detections[r.track.index];
  // Pixel (u, v) is centred at (u, v): a silhouette spanning [u0, u1] covers pixels
  // round(u0)..round(u1), whose box edges the detector reports.
  const double du = 0.5 * (d.x_min + d.x_max) - 0.5 * (u0 + u1);
  const double dv = 0.5 * (d.y_min + d.y_max) - 0.5 * (v0 + v1);
  out.center_error_px = std::hypot(du, dv);
  if (r.target_3d_valid) out.world_error_m = (r.p_W_target - X_WO.translation()).norm();
  std::printf("bottle at %.1f m: box centre error %.2f px (%.2f, %.2f), world error %.3f m\n",
              ground_distance, out.center_error_px, du, dv, out.world_error_m);
  return out;
}

TEST(DetectorOnSimulatorFrames, BottleAtOneMetre) {
  const Result r = SeeBottleAt(1.0);
  ASSERT_TRUE(r.detected);
  EXPECT_LT(r.center_error_px, 3.0);
  EXPECT_LT(r.world_error_m, 0.03);
}

TEST(DetectorOnSimulatorFrames, BottleAtTwoMetres) {
  const Result r = SeeBottleAt(2.0);
  ASSERT_TRUE(r.detected);
  EXPECT_LT(r.center_error_px, 3.0);
  EXPECT_LT(r.world_error_m, 0.03);
}

}  // namespace
}  // namespace quadsag
