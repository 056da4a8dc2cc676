#pragma once
// Test helpers: the thesis platform from its reference numbers (Table 1, Table 2, Table 3 and
// the layout assumptions of platform-and-vehicle.md), typed in here independently of
// deploy/config/platform.yaml (master_config_tests checks that the file says the same), and
// seeded random poses of the Table 2 envelope. Needs only teleop::kinematics.

#include <array>
#include <numbers>
#include <random>

#include <Eigen/Core>

#include "teleop/kinematics/hexapod.hpp"
#include "teleop/kinematics/home_pose.hpp"

namespace teleop::kinematics::testing {

inline constexpr double kDeg = std::numbers::pi / 180.0;

inline std::array<double, kLegCount> Radians(const std::array<double, kLegCount>& degrees) {
  std::array<double, kLegCount> radians{};
  for (std::size_t i = 0; i < radians.size(); ++i) {
    radians[i] = degrees[i] * kDeg;
  }
  return radians;
}

// The actuated legs of Table 1 and the layout assumptions of platform-and-vehicle.md.
inline Hexapod ReferenceActuators() {
  return MakeCircularHexapod(0.2125, Radians({10, 110, 130, 230, 250, 350}), 0.1625,
                             Radians({50, 70, 170, 190, 290, 310}), 0.698, 0.948);
}

inline Hexapod ReferencePotentiometers() {
  return MakeCircularHexapod(0.19, Radians({70, 170, 190, 290, 310, 50}), 0.15,
                             Radians({110, 130, 230, 250, 350, 10}), 0.65, 0.95);
}

// The reference home height, to the 6 digits the reference page gives.
inline constexpr double kReferenceHomeHeight_m = 0.811586;

// Table 2: +-125 mm per translation, +-25 deg per rotation.
inline constexpr double kTable2Translation_m = 0.125;
inline constexpr double kTable2Rotation_rad = 25.0 * kDeg;

// The motion envelope: Table 2's displacement per axis [x, y, z, roll, pitch, yaw] (m, rad)
// and Table 3's minimum working space for continuous motion.
struct ThesisEnvelope {
  struct Axis {
    double displacement = 0.0;
  };
  std::array<Axis, 6> axes{};
  double continuous_translation_m = 0.0;
  double continuous_rotation_rad = 0.0;
};

// The platform the kinematics tests run on: both hexapods, the home pose with every actuated
// leg at mid-stroke, and the envelope.
struct ThesisPlatform {
  Hexapod actuators;
  Hexapod potentiometers;
  PoseVector home = PoseVector::Zero();
  ThesisEnvelope envelope;
};

inline const ThesisPlatform& Thesis() {
  static const ThesisPlatform platform = [] {
    ThesisPlatform p;
    p.actuators = ReferenceActuators();
    p.potentiometers = ReferencePotentiometers();
    p.home = MidStrokeHome(p.actuators);
    for (int axis = 0; axis < 6; ++axis) {
      p.envelope.axes[static_cast<std::size_t>(axis)].displacement =
          axis < 3 ? kTable2Translation_m : kTable2Rotation_rad;
    }
    p.envelope.continuous_translation_m = 0.00225;
    p.envelope.continuous_rotation_rad = 4.0 * kDeg;
    return p;
  }();
  return platform;
}

// A pose drawn uniformly from the Table 2 envelope about `home`, all axes at once.
inline PoseVector RandomTable2Pose(std::mt19937_64& rng, const PoseVector& home) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  PoseVector X_AB = home;
  for (int axis = 0; axis < 6; ++axis) {
    X_AB[axis] += unit(rng) * (axis < 3 ? kTable2Translation_m : kTable2Rotation_rad);
  }
  return X_AB;
}

// The 12 single-axis extremes of Table 2, then the 64 corners of the combined envelope.
inline std::array<PoseVector, 12 + 64> Table2ExtremePoses(const PoseVector& home) {
  std::array<PoseVector, 12 + 64> poses;
  std::size_t n = 0;
  for (int axis = 0; axis < 6; ++axis) {
    for (const double sign : {1.0, -1.0}) {
      PoseVector X_AB = home;
      X_AB[axis] += sign * (axis < 3 ? kTable2Translation_m : kTable2Rotation_rad);
      poses[n++] = X_AB;
    }
  }
  for (unsigned corner = 0; corner < 64; ++corner) {
    PoseVector X_AB = home;
    for (int axis = 0; axis < 6; ++axis) {
      const double sign = ((corner >> static_cast<unsigned>(axis)) & 1U) != 0U ? 1.0 : -1.0;
      X_AB[axis] += sign * (axis < 3 ? kTable2Translation_m : kTable2Rotation_rad);
    }
    poses[n++] = X_AB;
  }
  return poses;
}

}  // namespace teleop::kinematics::testing
