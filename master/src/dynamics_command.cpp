#include "teleop/master/dynamics_command.hpp"

#include <istream>
#include <ostream>

#include "teleop/master/json_lines.hpp"
#include "teleop/dynamics/inverse_dynamics.hpp"
#include "teleop/master/dynamics_model.hpp"

namespace teleop::master {

LinesTally RunDynamicsCommand(const PlatformConfig& config, std::istream& in, std::ostream& out) {
  const dynamics::PlatformModel model = MakeDynamicsModel(config);
  dynamics::InverseDynamicsWorkspace workspace;
  dynamics::InverseDynamicsResult result;
  return ProcessJsonLines(in, out, [&](const nlohmann::json& input) {
    CheckMembers(input, {"pose", "twist", "accel", "wrench"});
    const kinematics::PoseVector pose = ReadVector<6>(input, "pose");
    const kinematics::Vector6d twist = ReadVector<6>(input, "twist");
    const kinematics::Vector6d accel = ReadVector<6>(input, "accel");
    const kinematics::Vector6d wrench =
        ReadOptionalVector<6>(input, "wrench").value_or(kinematics::Vector6d::Zero());
    if (dynamics::SolveInverseDynamics(model, pose, twist, accel, wrench, workspace, result) !=
        dynamics::DynamicsStatus::kOk) {
      throw LineError("singular pose: the legs cannot hold the platform there");
    }
    return nlohmann::json{{"forces", ToJsonArray(result.actuator_force_n)}};
  });
}

}  // namespace teleop::master
