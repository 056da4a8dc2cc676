#include "teleop/kinematics/inverse_kinematics.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "rotation.hpp"

namespace teleop::kinematics {

void SolveInverseKinematics(const Hexapod& hexapod, const PoseVector& X_AB,
                            LegSolution& out) noexcept {
  const Eigen::Matrix3d R_AB = detail::Rotation(X_AB);
  const Eigen::Vector3d p_AoBo_A = X_AB.head<3>();
  // Each leg in locals, written out once: `out` may alias `hexapod` as far as the compiler
  // knows, so reading back what was just stored would be reloaded from memory.
  bool reachable = true;
  for (int i = 0; i < kLegCount; ++i) {
    const auto leg = static_cast<std::size_t>(i);
    // Thesis eq. (5)-(7): a_i + d_i s_i = p + R b_i.
    const Eigen::Vector3d p_BoBi_A = R_AB * hexapod.p_BoBi_B[leg];
    const Eigen::Vector3d d_AiBi_A = p_AoBo_A + p_BoBi_A - hexapod.p_AoAi_A[leg];
    const double length = d_AiBi_A.norm();
    // Both bounds evaluated (no branch): a leg's verdict costs two compares.
    const bool within_limits =
        (length >= hexapod.min_length_m) & (length <= hexapod.max_length_m);
    out.p_BoBi_A[leg] = p_BoBi_A;
    out.d_AiBi_A[leg] = d_AiBi_A;
    out.lengths_m[i] = length;
    // One division and three products, not three divisions (the compiler may not make that
    // exchange by itself under IEEE rules).
    out.s_i_A[leg] = d_AiBi_A * (1.0 / length);
    out.within_limits[leg] = within_limits;
    reachable = reachable & within_limits;
  }
  out.reachable = reachable;
}

LegLengths LegLengthsAt(const Hexapod& hexapod, const PoseVector& X_AB) noexcept {
  const Eigen::Matrix3d R_AB = detail::Rotation(X_AB);
  const Eigen::Vector3d p_AoBo_A = X_AB.head<3>();
  LegLengths lengths;
  for (int i = 0; i < kLegCount; ++i) {
    const auto leg = static_cast<std::size_t>(i);
    lengths[i] = (p_AoBo_A + R_AB * hexapod.p_BoBi_B[leg] - hexapod.p_AoAi_A[leg]).norm();
  }
  return lengths;
}

void LegJacobian(const LegSolution& legs, Matrix6d& J_out) noexcept {
  // The rate of leg i is the velocity of B_i along s_i: s_i . (v + w x R b_i)
  // = s_i . v + (R b_i x s_i) . w.
  for (int i = 0; i < kLegCount; ++i) {
    const auto leg = static_cast<std::size_t>(i);
    J_out.block<1, 3>(i, 0) = legs.s_i_A[leg].transpose();
    J_out.block<1, 3>(i, 3) = legs.p_BoBi_A[leg].cross(legs.s_i_A[leg]).transpose();
  }
}

double ConditionNumber(const Matrix6d& J) noexcept {
  const Eigen::JacobiSVD<Matrix6d> svd(J);
  const Vector6d& singular_values = svd.singularValues();
  const double smallest = singular_values[kLegCount - 1];
  if (!(smallest > 0.0)) {
    return std::numeric_limits<double>::infinity();
  }
  return singular_values[0] / smallest;
}

bool IsSingular(const Matrix6d& J) noexcept {
  return !(ConditionNumber(J) < kSingularConditionNumber);
}

}  // namespace teleop::kinematics
