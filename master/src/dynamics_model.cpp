#include "teleop/master/dynamics_model.hpp"

#include "teleop/core/units.hpp"

namespace teleop::master {

dynamics::PlatformModel MakeDynamicsModel(const PlatformConfig& config) {
  dynamics::PlatformModel model;
  model.hexapod = config.actuators;
  model.platform_mass_kg = config.platform.mass_kg;
  model.I_BBcm_B = config.platform.inertia_B_kgm2.asDiagonal();
  model.p_BoBcm_B = config.platform.p_BoBcm_B;
  model.leg.cylinder_mass_kg = config.leg.cylinder_mass_kg;
  model.leg.piston_mass_kg = config.leg.piston_mass_kg;
  model.leg.cylinder_com_from_base_m = config.leg.cylinder_com_from_base_m;
  model.leg.piston_com_from_platform_m = config.leg.piston_com_from_platform_m;
  model.leg.cylinder_transverse_inertia_kgm2 = config.leg.cylinder_transverse_inertia_kgm2;
  model.leg.piston_transverse_inertia_kgm2 = config.leg.piston_transverse_inertia_kgm2;
  model.g_A = {0.0, 0.0, -kStandardGravity_mps2};
  return model;
}

}  // namespace teleop::master
