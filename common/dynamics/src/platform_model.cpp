#include "teleop/dynamics/platform_model.hpp"

namespace teleop::dynamics {
namespace {

// Inertia of a point mass m at offset p about the origin: m (|p|^2 1 - p p^T).
Eigen::Matrix3d ParallelAxisTerm(double mass_kg, const Eigen::Vector3d& p) noexcept {
  return mass_kg * (p.squaredNorm() * Eigen::Matrix3d::Identity() - p * p.transpose());
}

}  // namespace

void AddRigidPayload(PlatformModel& model, double mass_kg, const Eigen::Vector3d& p_BoPcm_B,
                     const Eigen::Matrix3d& I_PPcm_B) noexcept {
  const double total_kg = model.platform_mass_kg + mass_kg;
  if (!(mass_kg > 0.0) || !(total_kg > 0.0)) {
    return;
  }
  const Eigen::Vector3d p_BoCm_B =
      (model.platform_mass_kg * model.p_BoBcm_B + mass_kg * p_BoPcm_B) / total_kg;
  model.I_BBcm_B =
      model.I_BBcm_B + ParallelAxisTerm(model.platform_mass_kg, model.p_BoBcm_B - p_BoCm_B) +
      I_PPcm_B + ParallelAxisTerm(mass_kg, p_BoPcm_B - p_BoCm_B);
  model.p_BoBcm_B = p_BoCm_B;
  model.platform_mass_kg = total_kg;
}

}  // namespace teleop::dynamics
