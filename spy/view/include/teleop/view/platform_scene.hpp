#pragma once
// The platform for Foxglove's 3D panel: the top's pose as a foxglove.FrameTransform and the
// legs and plates as a foxglove.SceneUpdate, both in the JSON encoding of Foxglove's schemas.
// Pure: geometry and one sample in, JSON out.

#include <nlohmann/json.hpp>

#include "teleop/kinematics/hexapod.hpp"
#include "teleop/messages/platform_state.hpp"

namespace teleop::view {

/// Frames of the 3D panel: the base frame A and the platform frame B.
inline constexpr const char* kBaseFrame = "platform_base";
inline constexpr const char* kTopFrame = "platform_top";

/// foxglove.FrameTransform of B in A at the encoder-measured pose X_AB_encoder.
[[nodiscard]] nlohmann::json PlatformTransform(const messages::PlatformState& state);

/// foxglove.SceneUpdate, in frame A: the six legs from the base joints A_i to the top joints
/// at the measured pose, each coloured by the stroke left at its nearer end (green at
/// mid-stroke, red at an end, from the encoder leg lengths), and the two plates' outlines.
[[nodiscard]] nlohmann::json PlatformScene(const kinematics::Hexapod& hexapod,
                                           const messages::PlatformState& state);

/// How much of the stroke a leg of `length_m` has left at its nearer end, as a fraction of
/// half the stroke: 1 at mid-stroke, 0 at (or beyond) an end.
[[nodiscard]] double StrokeMargin(const kinematics::Hexapod& hexapod, double length_m) noexcept;

}  // namespace teleop::view
