#include "teleop/kinematics/workspace.hpp"

#include <cmath>
#include <vector>

#include <Eigen/LU>

#include "teleop/kinematics/inverse_kinematics.hpp"

namespace teleop::kinematics {
namespace {

// The march takes this many steps over the search bound before bisecting, so a feasible
// stretch is only mistaken for the end if an infeasible island is thinner than one step
// (1 mm of translation or 1.5 mrad of rotation with the default bounds).
constexpr int kMarchSteps = 1000;

// What stops an excursion at one pose, if anything.
struct PoseCheck {
  bool feasible = true;
  ExcursionLimit limit;
};

// The sign of det J of each hexapod at home. A singular pose lies between two poses whose
// determinants differ in sign, however narrow the band where the condition number exceeds
// kSingularConditionNumber, so a march cannot step over one unseen.
std::vector<bool> PositiveDeterminants(std::span<const NamedHexapod> hexapods,
                                       const PoseVector& X_AB) {
  std::vector<bool> positive;
  LegSolution legs;
  Matrix6d J;
  for (const NamedHexapod& named : hexapods) {
    SolveInverseKinematics(*named.hexapod, X_AB, legs);
    LegJacobian(legs, J);
    positive.push_back(J.determinant() > 0.0);
  }
  return positive;
}

PoseCheck CheckPose(std::span<const NamedHexapod> hexapods,
                    const std::vector<bool>& positive_at_home, const PoseVector& X_AB) {
  PoseCheck check;
  LegSolution legs;
  Matrix6d J;
  for (std::size_t h = 0; h < hexapods.size(); ++h) {
    const NamedHexapod& named = hexapods[h];
    SolveInverseKinematics(*named.hexapod, X_AB, legs);
    if (!legs.reachable) {
      // Name the leg furthest past its limit: near the boundary that is the binding one.
      double worst_violation_m = 0.0;
      for (int i = 0; i < kLegCount; ++i) {
        const double length = legs.lengths_m[i];
        const double over_m = length - named.hexapod->max_length_m;
        const double under_m = named.hexapod->min_length_m - length;
        const double violation_m = over_m > under_m ? over_m : under_m;
        if (violation_m > worst_violation_m) {
          worst_violation_m = violation_m;
          check.limit = {named.name, i, over_m > under_m, false};
        }
      }
      check.feasible = false;
      return check;
    }
    LegJacobian(legs, J);
    if (IsSingular(J) || (J.determinant() > 0.0) != positive_at_home[h]) {
      check.feasible = false;
      check.limit = {named.name, -1, false, true};
      return check;
    }
  }
  return check;
}

AxisExcursion AnalyzeAxis(std::span<const NamedHexapod> hexapods, const PoseVector& home,
                          int axis, int direction, const WorkspaceOptions& options) {
  AxisExcursion result;
  result.axis = axis;
  result.direction = direction;
  const double bound = axis < 3 ? options.max_translation_m : options.max_rotation_rad;
  auto pose_at = [&](double excursion) {
    PoseVector X_AB = home;
    X_AB[axis] += direction * excursion;
    return X_AB;
  };

  const std::vector<bool> positive_at_home = PositiveDeterminants(hexapods, home);
  auto check = [&](double excursion) {
    return CheckPose(hexapods, positive_at_home, pose_at(excursion));
  };
  const PoseCheck at_home = check(0.0);
  if (!at_home.feasible) {
    // Home itself is outside: there is no excursion, and the limit is the one at home.
    result.limit = at_home.limit;
    return result;
  }
  const double step = bound / kMarchSteps;
  double feasible = 0.0;
  double infeasible = -1.0;
  for (int k = 1; k <= kMarchSteps; ++k) {
    const double excursion = k == kMarchSteps ? bound : k * step;
    if (!check(excursion).feasible) {
      infeasible = excursion;
      break;
    }
    feasible = excursion;
  }
  if (infeasible < 0.0) {
    result.excursion = bound;
    return result;
  }
  while (infeasible - feasible > options.resolution) {
    const double middle = 0.5 * (feasible + infeasible);
    if (middle <= feasible || middle >= infeasible) {
      break;  // The bracket is as narrow as doubles allow.
    }
    if (check(middle).feasible) {
      feasible = middle;
    } else {
      infeasible = middle;
    }
  }
  result.excursion = feasible;
  result.limit = check(infeasible).limit;
  return result;
}

}  // namespace

std::array<AxisExcursion, 12> AnalyzeWorkspace(std::span<const NamedHexapod> hexapods,
                                               const PoseVector& home,
                                               const WorkspaceOptions& options) {
  std::array<AxisExcursion, 12> excursions;
  for (int axis = 0; axis < 6; ++axis) {
    for (int side = 0; side < 2; ++side) {
      excursions[static_cast<std::size_t>(2 * axis + side)] =
          AnalyzeAxis(hexapods, home, axis, side == 0 ? 1 : -1, options);
    }
  }
  return excursions;
}

}  // namespace teleop::kinematics
