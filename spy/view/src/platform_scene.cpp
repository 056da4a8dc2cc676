#include "teleop/view/platform_scene.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace teleop::view {

namespace {

using nlohmann::json;

kinematics::PoseVector ToPose(const messages::PoseMessage& p) {
  kinematics::PoseVector X;
  X << p.x_m, p.y_m, p.z_m, p.roll_rad, p.pitch_rad, p.yaw_rad;
  return X;
}

json Stamp(std::uint64_t ns) {
  return {{"sec", ns / 1'000'000'000ULL}, {"nsec", ns % 1'000'000'000ULL}};
}

json Point(const Eigen::Vector3d& p) { return {{"x", p.x()}, {"y", p.y()}, {"z", p.z()}}; }

json Colour(double r, double g, double b, double a = 1.0) {
  return {{"r", r}, {"g", g}, {"b", b}, {"a", a}};
}

json IdentityPose() {
  return {{"position", {{"x", 0.0}, {"y", 0.0}, {"z", 0.0}}},
          {"orientation", {{"x", 0.0}, {"y", 0.0}, {"z", 0.0}, {"w", 1.0}}}};
}

// A line primitive of foxglove.LinePrimitive: type 0 strip, 1 loop, 2 list.
json Line(int type, json points, json colour, json colours, double thickness_m) {
  return {{"type", type},
          {"pose", IdentityPose()},
          {"thickness", thickness_m},
          {"scale_invariant", false},
          {"points", std::move(points)},
          {"color", std::move(colour)},
          {"colors", std::move(colours)},
          {"indices", json::array()}};
}

// The joints of a plate in the order of their angle about z, so that the outline is convex.
json Outline(std::array<Eigen::Vector3d, kLegCount> points) {
  std::sort(points.begin(), points.end(), [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::atan2(a.y(), a.x()) < std::atan2(b.y(), b.x());
  });
  json list = json::array();
  for (const auto& p : points) list.push_back(Point(p));
  return list;
}

}  // namespace

double StrokeMargin(const kinematics::Hexapod& hexapod, double length_m) noexcept {
  const double stroke = hexapod.max_length_m - hexapod.min_length_m;
  if (!std::isfinite(length_m) || !(stroke > 0.0)) return 0.0;
  const double use = (length_m - hexapod.min_length_m) / stroke;
  return std::clamp(2.0 * std::min(use, 1.0 - use), 0.0, 1.0);
}

json PlatformTransform(const messages::PlatformState& state) {
  const kinematics::PoseVector X_AB = ToPose(state.X_AB_encoder);
  const Eigen::Quaterniond q{kinematics::RotationAB(X_AB)};
  return {{"timestamp", Stamp(state.header.source_stamp_ns)},
          {"parent_frame_id", kBaseFrame},
          {"child_frame_id", kTopFrame},
          {"translation", Point(X_AB.head<3>())},
          {"rotation", {{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}}}};
}

json PlatformScene(const kinematics::Hexapod& hexapod, const messages::PlatformState& state) {
  const kinematics::PoseVector X_AB = ToPose(state.X_AB_encoder);
  const Eigen::Matrix3d R_AB = kinematics::RotationAB(X_AB);
  const Eigen::Vector3d p_AoBo_A = X_AB.head<3>();
  std::array<Eigen::Vector3d, kLegCount> p_AoBi_A;
  json legs = json::array();
  json colours = json::array();
  for (std::size_t i = 0; i < kLegCount; ++i) {
    p_AoBi_A[i] = p_AoBo_A + R_AB * hexapod.p_BoBi_B[i];
    legs.push_back(Point(hexapod.p_AoAi_A[i]));
    legs.push_back(Point(p_AoBi_A[i]));
    const double margin = StrokeMargin(hexapod, state.leg_length_encoder_m[i]);
    const json colour = Colour(1.0 - margin, 0.3 + 0.6 * margin, 0.2);
    colours.push_back(colour);
    colours.push_back(colour);
  }
  json lines = json::array();
  lines.push_back(Line(2, std::move(legs), Colour(0.5, 0.5, 0.5), std::move(colours), 0.02));
  lines.push_back(Line(1, Outline(hexapod.p_AoAi_A), Colour(0.45, 0.55, 0.65), json::array(), 0.015));
  lines.push_back(Line(1, Outline(p_AoBi_A), Colour(0.8, 0.85, 0.9), json::array(), 0.015));
  const json entity = {{"timestamp", Stamp(state.header.source_stamp_ns)},
                       {"frame_id", kBaseFrame},
                       {"id", "platform"},
                       {"lifetime", {{"sec", 0}, {"nsec", 0}}},
                       {"frame_locked", false},
                       {"metadata", json::array()},
                       {"arrows", json::array()},
                       {"cubes", json::array()},
                       {"spheres", json::array()},
                       {"cylinders", json::array()},
                       {"lines", std::move(lines)},
                       {"triangles", json::array()},
                       {"texts", json::array()},
                       {"models", json::array()}};
  return {{"deletions", json::array()}, {"entities", json::array({entity})}};
}

}  // namespace teleop::view
