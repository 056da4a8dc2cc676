#include "teleop/dynamics/inverse_dynamics.hpp"

#include <cstddef>

#include <Eigen/Geometry>

namespace teleop::dynamics {

// The thesis (section 3.3) writes each leg's equations in a limb frame i (Euler angles
// phi_i, theta_i of eq. (8)-(11)). Here the same equations are written with vectors in A:
// nothing is lost (every limb-frame equation is one of these, rotated by iR_A) and the
// limb-frame parameterisation, singular for a vertical leg, is avoided.
DynamicsStatus SolveInverseDynamics(const PlatformModel& model, const PoseVector& X_AB,
                                    const Vector6d& V_AB_A, const Vector6d& A_AB_A,
                                    const Vector6d& F_Bo_A, InverseDynamicsWorkspace& workspace,
                                    InverseDynamicsResult& out) noexcept {
  const LegModel& leg = model.leg;
  const Eigen::Vector3d& g_A = model.g_A;
  const Eigen::Vector3d v_ABo_A = V_AB_A.head<3>();
  const Eigen::Vector3d w_AB_A = V_AB_A.tail<3>();
  const Eigen::Vector3d a_ABo_A = A_AB_A.head<3>();
  const Eigen::Vector3d alpha_AB_A = A_AB_A.tail<3>();

  // Position analysis, eq. (5)-(7).
  kinematics::LegSolution& legs = workspace.legs;
  kinematics::SolveInverseKinematics(model.hexapod, X_AB, legs);

  // The right-hand side of the platform's Newton-Euler equations, eq. (33)-(41), collects the
  // force and the moment about Bo that the six legs must receive from the platform:
  //   sum_i f_i = m_p (g - a_cm) + f_ext
  //   sum_i r_i x f_i = p_BoBcm_A x m_p (g - a_cm) + m_ext - dH_cm/dt
  // where f_i is the force the platform exerts on leg i at B_i (the leg pushes back with -f_i)
  // and r_i = p_BoBi_A. Each leg's own equations (below) give the part of f_i across the leg;
  // the six axial parts phi_i are what the 6x6 system solves for.
  Eigen::Vector3d force_A = F_Bo_A.head<3>();
  Eigen::Vector3d moment_Bo_A = F_Bo_A.tail<3>();

  for (int i = 0; i < kLegCount; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Eigen::Vector3d& r = legs.p_BoBi_A[k];
    const Eigen::Vector3d& s = legs.s_i_A[k];
    const double d = legs.lengths_m[i];

    // Velocity analysis, eq. (14)-(18).
    const Eigen::Vector3d v_Bi = v_ABo_A + w_AB_A.cross(r);
    const double d_dot = s.dot(v_Bi);
    const Eigen::Vector3d w_leg = s.cross(v_Bi) / d;
    const Eigen::Vector3d s_dot = w_leg.cross(s);

    // Acceleration analysis, eq. (21)-(26). alpha_leg is perpendicular to s (no spin), so
    // s x (d s)'' = 2 d_dot w_leg + d alpha_leg gives eq. (24).
    const Eigen::Vector3d a_Bi = a_ABo_A + alpha_AB_A.cross(r) + w_AB_A.cross(w_AB_A.cross(r));
    const double w_leg_sq = w_leg.squaredNorm();
    const double d_ddot = s.dot(a_Bi) + d * w_leg_sq;
    const Eigen::Vector3d alpha_leg = (s.cross(a_Bi) - 2.0 * d_dot * w_leg) / d;
    const Eigen::Vector3d s_ddot = alpha_leg.cross(s) - w_leg_sq * s;
    const double piston_arm = d - leg.piston_com_from_platform_m;
    const Eigen::Vector3d a_cyl = leg.cylinder_com_from_base_m * s_ddot;
    const Eigen::Vector3d a_pis = d_ddot * s + 2.0 * d_dot * s_dot + piston_arm * s_ddot;

    // Euler's equation of the whole leg about A_i, eq. (27)-(32): the base joint carries no
    // moment, so the moment of f_i (at d s from A_i) and of gravity equals the rate of the
    // angular momentum about A_i. Its two components across the leg give f_i across the leg.
    const double m1e1 = leg.cylinder_mass_kg * leg.cylinder_com_from_base_m;
    const double m2e2 = leg.piston_mass_kg * piston_arm;
    const Eigen::Vector3d h_dot_Ai =
        m1e1 * s.cross(a_cyl) + m2e2 * s.cross(a_pis) +
        (leg.cylinder_transverse_inertia_kgm2 + leg.piston_transverse_inertia_kgm2) * alpha_leg;
    const Eigen::Vector3d s_cross_f = (h_dot_Ai - (m1e1 + m2e2) * s.cross(g_A)) / d;
    const Eigen::Vector3d f_across = s_cross_f.cross(s);

    force_A -= f_across;
    moment_Bo_A -= r.cross(f_across);

    workspace.J_transpose.block<3, 1>(0, i) = s;
    workspace.J_transpose.block<3, 1>(3, i) = r.cross(s);
    out.leg_lengths_m[i] = d;
    out.leg_rates_mps[i] = d_dot;
    out.leg_accelerations_mps2[i] = d_ddot;
    // Kept for eq. (42) and the base reaction once phi_i is known.
    out.f_BiLeg_A[k] = f_across;
    out.f_AiLeg_A[k] = leg.cylinder_mass_kg * (a_cyl - g_A) + leg.piston_mass_kg * (a_pis - g_A);
    out.actuator_force_n[i] = leg.piston_mass_kg * s.dot(a_pis - g_A);
  }

  // The platform, eq. (33)-(40), with its centre of mass away from Bo in general.
  const Eigen::Matrix3d R_AB = kinematics::RotationAB(X_AB);
  const Eigen::Vector3d p_BoBcm_A = R_AB * model.p_BoBcm_B;
  const Eigen::Vector3d a_Bcm_A =
      a_ABo_A + alpha_AB_A.cross(p_BoBcm_A) + w_AB_A.cross(w_AB_A.cross(p_BoBcm_A));
  const Eigen::Matrix3d I_BBcm_A = R_AB * model.I_BBcm_B * R_AB.transpose();
  const Eigen::Vector3d H_dot_Bcm_A =
      I_BBcm_A * alpha_AB_A + w_AB_A.cross(I_BBcm_A * w_AB_A);
  const Eigen::Vector3d platform_force_A = model.platform_mass_kg * (g_A - a_Bcm_A);
  force_A += platform_force_A;
  moment_Bo_A += p_BoBcm_A.cross(platform_force_A) - H_dot_Bcm_A;

  // Eq. (41): J^T phi = the wrench the axial forces must carry.
  Vector6d rhs;
  rhs << force_A, moment_Bo_A;
  workspace.lu.compute(workspace.J_transpose);
  // The smallest pivot of the LU factors against the largest: near zero when J^T is (nearly)
  // singular. Cheaper than Eigen's rcond() estimate (which costs several more solves) and
  // enough to tell a platform the legs cannot hold from one they can.
  const auto pivots = workspace.lu.matrixLU().diagonal().cwiseAbs();
  if (!(pivots.minCoeff() > kSingularPivotRatio * pivots.maxCoeff())) {
    return DynamicsStatus::kSingular;
  }
  const Vector6d phi = workspace.lu.solve(rhs);

  for (int i = 0; i < kLegCount; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Eigen::Vector3d f_Bi = out.f_BiLeg_A[k] + phi[i] * legs.s_i_A[k];
    out.f_BiLeg_A[k] = f_Bi;
    // Newton's equation of the whole leg: the base supplies what the leg's momentum rate,
    // gravity and the platform's force leave over.
    out.f_AiLeg_A[k] -= f_Bi;
    // Eq. (42): the piston along the leg, pushed by the actuator (+tau s), by the platform
    // (phi) and by gravity.
    out.actuator_force_n[i] -= phi[i];
  }
  return DynamicsStatus::kOk;
}

DynamicsStatus SolveInverseDynamics(const PlatformModel& model, const PoseVector& X_AB,
                                    const Vector6d& V_AB_A, const Vector6d& A_AB_A,
                                    InverseDynamicsWorkspace& workspace,
                                    InverseDynamicsResult& out) noexcept {
  return SolveInverseDynamics(model, X_AB, V_AB_A, A_AB_A, Vector6d::Zero(), workspace, out);
}

}  // namespace teleop::dynamics
