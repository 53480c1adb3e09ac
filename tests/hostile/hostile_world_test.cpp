// Issue 17: a SIM_CONTROL force or a scenario pose of 1e300 aborted the simulator inside ODE.
// The world refuses such inputs with a clear error, and ODE's error handlers raise an exception
// with ODE's message (World::Step keeps it as failure()) instead of aborting.
#include <gtest/gtest.h>
#include <ode/ode.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "quadsag/sim/world.hpp"

namespace quadsag::sim {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

class HostileWorld : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    ASSERT_TRUE(model::LoadRobotDescription(QUADSAG_SOURCE_DIR "/configs/robot/robot.yaml", &robot_,
                                            &error))
        << error;
    world_ = std::make_unique<World>(robot_, WorldOptions{});
    scene_.name = "hostile";
    scene_.X_WB = Isometry3d(Eigen::Translation3d(0, 0, 0.6));
    ObjectSpec box;
    box.name = "box1";
    box.class_name = "box";
    box.size = Vector3d(0.1, 0.1, 0.1);
    box.mass = 0.3;
    box.X_WO = Isometry3d(Eigen::Translation3d(1.0, 0, 0.05));
    scene_.objects.push_back(box);
    ASSERT_TRUE(world_->Load(scene_, &error)) << error;
  }
  model::RobotDescription robot_;
  std::unique_ptr<World> world_;
  SceneSpec scene_;
};

TEST_F(HostileWorld, AbsurdForcesPosesAndVelocitiesAreRefusedWithAReason) {
  std::string error;
  EXPECT_FALSE(world_->ApplyForce("trunk", Vector3d(0, 1e300, 0), 1.0, &error));
  EXPECT_EQ(error,
            "force (0, 1e+300, 0) N for 1.000000 s on 'trunk': not finite, beyond 10000 N per "
            "axis, or outside 0..3600 s");
  EXPECT_FALSE(world_->ApplyForce("trunk", Vector3d(0, std::nan(""), 0), 1.0, &error));
  EXPECT_TRUE(world_->ApplyForce("trunk", Vector3d(0, 50, 0), 0.01, &error)) << error;
  EXPECT_FALSE(
      world_->SetObjectPose("box1", Isometry3d(Eigen::Translation3d(1e300, 0, 0)), &error));
  EXPECT_EQ(error, "object 'box1': position (1e+300, 0, 0) is not finite or beyond 1000 m");
  Isometry3d bad_rotation = Isometry3d::Identity();
  bad_rotation.linear() *= 1e300;
  EXPECT_FALSE(world_->SetObjectPose("box1", bad_rotation, &error));
  EXPECT_EQ(error, "object 'box1': orientation is not a finite rotation");
  EXPECT_FALSE(world_->SetObjectVelocity("box1", Vector3d(1e300, 0, 0), Vector3d::Zero(), &error));
  // A scenario with such a pose is refused before anything of the old one is removed.
  SceneSpec bad = scene_;
  bad.objects[0].X_WO.translation().z() = 1e300;
  EXPECT_FALSE(world_->Load(bad, &error));
  EXPECT_EQ(error,
            "scenario 'hostile': object 'box1': position (1, 0, 1e+300) is not finite or beyond "
            "1000 m");
  bad = scene_;
  bad.X_WB.translation().x() = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(world_->Load(bad, &error));
  for (int i = 0; i < 20; ++i) world_->Step();
  EXPECT_EQ(world_->failure(), "");
  robot_state_t state{};
  world_->GetRobotState(&state);
  EXPECT_TRUE(std::isfinite(state.p_WB[2]));
}

// ODE's own error paths (dError, dDebug: what its assertions call) abort the process when the
// handler returns. The world installs handlers that turn them into an exception with ODE's
// message, which World::Step catches into failure(); here they are raised directly, as an
// assertion inside a step would.
TEST_F(HostileWorld, OdeErrorsAreExceptionsWithTheirMessageNotAnAbort) {
  try {
    dDebug(3, "assertion \"%s\" failed in %s()", "bNormalizationResult", "_dNormalize4");
    ADD_FAILURE() << "dDebug returned";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(),
                 "ODE internal error 3: assertion \"bNormalizationResult\" failed in "
                 "_dNormalize4()");
  }
  try {
    dError(2, "Bad argument(s) in %s()", "dBodySetPosition");
    ADD_FAILURE() << "dError returned";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "ODE error 2: Bad argument(s) in dBodySetPosition()");
  }
  dMessage(1, "a warning goes to stderr and returns");
  // The world still steps normally afterwards.
  for (int i = 0; i < 10; ++i) world_->Step();
  EXPECT_EQ(world_->failure(), "");
  EXPECT_EQ(world_->time_us(), 10 * std::llround(world_->options().step * 1e6));
}

}  // namespace
}  // namespace quadsag::sim
