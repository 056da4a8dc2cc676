#include "teleop/master/kinematics_commands.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>

#include "teleop/master/json_lines.hpp"
#include "teleop/core/units.hpp"
#include "teleop/kinematics/forward_kinematics.hpp"
#include "teleop/kinematics/inverse_kinematics.hpp"
#include "teleop/kinematics/workspace.hpp"

namespace teleop::master {
namespace {

constexpr std::array<const char*, 6> kAxisNames{"x", "y", "z", "roll", "pitch", "yaw"};

bool IsRotation(int axis) { return axis >= 3; }

nlohmann::json WorkspaceJson(const PlatformConfig& config,
                             const std::array<kinematics::AxisExcursion, 12>& excursions) {
  nlohmann::json axes = nlohmann::json::array();
  for (const kinematics::AxisExcursion& excursion : excursions) {
    const auto axis = static_cast<std::size_t>(excursion.axis);
    const double target = config.envelope.axes[axis].displacement;
    nlohmann::json limit;
    if (excursion.limit.leg >= 0) {
      limit = {{"hexapod", std::string{excursion.limit.hexapod_name}},
               {"leg", excursion.limit.leg + 1},
               {"length", excursion.limit.at_max_length ? "max" : "min"}};
    } else if (excursion.limit.singular) {
      limit = {{"singular", true}};
    } else {
      limit = {{"search_bound", true}};
    }
    axes.push_back({{"axis", kAxisNames[axis]},
                    {"direction", excursion.direction > 0 ? "+" : "-"},
                    {"unit", IsRotation(excursion.axis) ? "rad" : "m"},
                    {"excursion", excursion.excursion},
                    {"table2", target},
                    {"meets_table2", excursion.excursion >= target},
                    {"limited_by", limit}});
  }
  return {{"home", ToJsonArray(config.home)}, {"axes", axes}};
}

void PrintWorkspaceTable(const PlatformConfig& config,
                         const std::array<kinematics::AxisExcursion, 12>& excursions,
                         std::ostream& out) {
  out << "Single-axis excursions from home (z0 = " << config.home[2]
      << " m), within the leg limits of both hexapods\n";
  out << "axis   dir   reached     Table 2    meets   limited by\n";
  for (const kinematics::AxisExcursion& excursion : excursions) {
    const auto axis = static_cast<std::size_t>(excursion.axis);
    const bool rotation = IsRotation(excursion.axis);
    // Millimetres and degrees for people; the JSON form stays SI.
    const double scale = rotation ? RadToDeg(1.0) : 1000.0;
    const char* unit = rotation ? "deg" : "mm";
    const double target = config.envelope.axes[axis].displacement;
    std::string limited_by;
    if (excursion.limit.leg >= 0) {
      limited_by = std::string{excursion.limit.hexapod_name} + " leg " +
                   std::to_string(excursion.limit.leg + 1) +
                   (excursion.limit.at_max_length ? " at max length" : " at min length");
    } else {
      limited_by = excursion.limit.singular ? "a singular pose"
                                          : "nothing up to the search bound";
    }
    char row[160];
    std::snprintf(row, sizeof row, "%-6s %-3s %8.2f %-3s %6.1f %-3s  %-5s   %s\n",
                  kAxisNames[axis], excursion.direction > 0 ? "+" : "-",
                  excursion.excursion * scale, unit, target * scale, unit,
                  excursion.excursion >= target ? "yes" : "NO", limited_by.c_str());
    out << row;
  }
}

}  // namespace

LinesTally RunInverseKinematicsCommand(const PlatformConfig& config, std::istream& in,
                                       std::ostream& out) {
  const kinematics::Hexapod& hexapod = config.actuators;
  return ProcessJsonLines(
      in, out,
      [&hexapod](const nlohmann::json& input) {
        CheckMembers(input, {"pose"});
        const kinematics::PoseVector pose = ReadVector<6>(input, "pose");
        kinematics::LegSolution legs;
        kinematics::SolveInverseKinematics(hexapod, pose, legs);
        nlohmann::json answer{{"legs", ToJsonArray(legs.lengths_m)},
                              {"reachable", legs.reachable}};
        if (!legs.reachable) {
          nlohmann::json limits = nlohmann::json::array();
          for (int i = 0; i < kLegCount; ++i) {
            if (legs.within_limits[static_cast<std::size_t>(i)]) continue;
            const bool too_short = legs.lengths_m[i] < hexapod.min_length_m;
            limits.push_back({{"leg", i + 1},
                              {"length", legs.lengths_m[i]},
                              {"bound", too_short ? "min" : "max"},
                              {"limit", too_short ? hexapod.min_length_m : hexapod.max_length_m}});
          }
          answer["limits"] = limits;
        }
        return answer;
      },
      [](const nlohmann::json& answer) { return !answer.at("reachable").get<bool>(); });
}

LinesTally RunForwardKinematicsCommand(const PlatformConfig& config, std::istream& in,
                                       std::ostream& out) {
  return ProcessJsonLines(in, out, [&config](const nlohmann::json& input) {
    CheckMembers(input, {"legs", "guess", "sensor"});
    // Lengths are checked by the solver itself (it reports NaN or negative lengths as invalid
    // input), but JSON cannot carry NaN, so a non-number here is a malformed line.
    const kinematics::LegLengths lengths = ReadVector<6>(input, "legs");
    const kinematics::PoseVector guess = ReadOptionalVector<6>(input, "guess").value_or(config.home);
    bool sensor = false;
    if (const auto member = input.find("sensor"); member != input.end()) {
      if (!member->is_boolean()) {
        throw LineError("\"sensor\" must be true or false");
      }
      sensor = member->get<bool>();
    }
    const kinematics::Hexapod& hexapod = sensor ? config.potentiometers : config.actuators;
    const kinematics::FkResult result = kinematics::SolveForwardKinematics(hexapod, lengths, guess);
    nlohmann::json output{{"pose", ToJsonArray(result.pose)},
                          {"iterations", result.iterations},
                          {"converged", result.converged()}};
    // Invalid lengths have no residual (the solver says +infinity): "reason" tells why.
    if (std::isfinite(result.residual_m2)) output["residual"] = result.residual_m2;
    if (!result.converged()) {
      output["reason"] = std::string{kinematics::ToString(result.status)};
    }
    return output;
  }, [](const nlohmann::json& answer) { return !answer.at("converged").get<bool>(); });
}

void RunWorkspaceCommand(const PlatformConfig& config, bool table, std::ostream& out) {
  const std::array<kinematics::NamedHexapod, 2> hexapods{
      kinematics::NamedHexapod{"actuators", &config.actuators},
      kinematics::NamedHexapod{"potentiometers", &config.potentiometers}};
  const auto excursions = kinematics::AnalyzeWorkspace(hexapods, config.home);
  if (table) {
    PrintWorkspaceTable(config, excursions, out);
  } else {
    WriteJsonLine(out, WorkspaceJson(config, excursions));
  }
}

}  // namespace teleop::master
