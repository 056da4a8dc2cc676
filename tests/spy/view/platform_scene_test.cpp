// The platform for Foxglove's 3D panel: legs from the base joints to the top joints at the
// measured pose, coloured by stroke margin; the top's frame transform.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "teleop/view/platform_scene.hpp"
#include "thesis_platform.hpp"

namespace teleop::view {
namespace {

using nlohmann::json;

kinematics::Hexapod Thesis() { return kinematics::testing::ReferenceActuators(); }

Eigen::Vector3d Vec(const json& p) {
  return Eigen::Vector3d{p["x"].get<double>(), p["y"].get<double>(), p["z"].get<double>()};
}

TEST(PlatformScene, LegsJoinTheBaseJointsToTheTopAtTheMeasuredPose) {
  const auto hexapod = Thesis();
  messages::PlatformState state;
  state.X_AB_encoder = {0.01, -0.02, 0.8, 0.05, -0.03, 0.1};
  kinematics::PoseVector X;
  X << 0.01, -0.02, 0.8, 0.05, -0.03, 0.1;
  const Eigen::Matrix3d R = kinematics::RotationAB(X);
  const json scene = PlatformScene(hexapod, state);
  const auto& legs = scene["entities"][0]["lines"][0];
  ASSERT_EQ(legs["points"].size(), 12U);
  ASSERT_EQ(legs["colors"].size(), 12U);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_LT((Vec(legs["points"][2 * i]) - hexapod.p_AoAi_A[i]).norm(), 1e-12);
    const Eigen::Vector3d top = X.head<3>() + R * hexapod.p_BoBi_B[i];
    EXPECT_LT((Vec(legs["points"][2 * i + 1]) - top).norm(), 1e-12);
  }
  EXPECT_EQ(scene["entities"][0]["frame_id"], kBaseFrame);
}

TEST(PlatformScene, StrokeMarginIsOneAtMidStrokeAndZeroAtTheEnds) {
  const auto hexapod = Thesis();
  EXPECT_NEAR(StrokeMargin(hexapod, 0.823), 1.0, 1e-12);
  EXPECT_NEAR(StrokeMargin(hexapod, 0.698), 0.0, 1e-12);
  EXPECT_NEAR(StrokeMargin(hexapod, 0.948), 0.0, 1e-12);
  EXPECT_NEAR(StrokeMargin(hexapod, 0.7605), 0.5, 1e-12);
  EXPECT_EQ(StrokeMargin(hexapod, 2.0), 0.0);
  EXPECT_EQ(StrokeMargin(hexapod, std::nan("")), 0.0);
}

TEST(PlatformScene, TransformIsTheMeasuredPoseAsAQuaternion) {
  messages::PlatformState state;
  state.header.source_stamp_ns = 1'700'000'000'123'456'789ULL;
  state.X_AB_encoder = {0.0, 0.0, 0.8, 0.0, 0.0, 0.5};
  const json t = PlatformTransform(state);
  EXPECT_EQ(t["parent_frame_id"], kBaseFrame);
  EXPECT_EQ(t["child_frame_id"], kTopFrame);
  EXPECT_EQ(t["timestamp"]["sec"], 1'700'000'000ULL);
  EXPECT_EQ(t["timestamp"]["nsec"], 123'456'789ULL);
  EXPECT_DOUBLE_EQ(t["translation"]["z"].get<double>(), 0.8);
  EXPECT_NEAR(t["rotation"]["z"].get<double>(), std::sin(0.25), 1e-12);
  EXPECT_NEAR(t["rotation"]["w"].get<double>(), std::cos(0.25), 1e-12);
}

}  // namespace
}  // namespace teleop::view
