#include "teleop/kinematics/workspace.hpp"

#include <array>
#include <cstdio>
#include <span>
#include <string>
#include <string_view>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "teleop/kinematics/inverse_kinematics.hpp"
#include "thesis_platform.hpp"

namespace teleop::kinematics {
namespace {

using testing::Thesis;

constexpr std::array<const char*, 6> kAxisNames{"x", "y", "z", "roll", "pitch", "yaw"};

std::array<NamedHexapod, 2> ThesisHexapods() {
  return {NamedHexapod{"actuators", &Thesis().actuators},
          NamedHexapod{"potentiometers", &Thesis().potentiometers}};
}

PoseVector Along(const AxisExcursion& e, double excursion) {
  PoseVector X_AB = Thesis().home;
  X_AB[e.axis] += e.direction * excursion;
  return X_AB;
}

const std::array<AxisExcursion, 12>& ThesisWorkspace() {
  static const std::array<AxisExcursion, 12> excursions = [] {
    const auto hexapods = ThesisHexapods();
    return AnalyzeWorkspace(hexapods, Thesis().home);
  }();
  return excursions;
}

TEST(Workspace, ReportsEveryAxisAndDirectionInOrder) {
  const auto& excursions = ThesisWorkspace();
  for (int k = 0; k < 12; ++k) {
    EXPECT_EQ(excursions[static_cast<std::size_t>(k)].axis, k / 2);
    EXPECT_EQ(excursions[static_cast<std::size_t>(k)].direction, k % 2 == 0 ? 1 : -1);
  }
}

bool SingularOrDeterminantFlipped(const Hexapod& hexapod, const PoseVector& X_AB) {
  Matrix6d J_home;
  Matrix6d J;
  LegSolution legs;
  SolveInverseKinematics(hexapod, Thesis().home, legs);
  LegJacobian(legs, J_home);
  SolveInverseKinematics(hexapod, X_AB, legs);
  LegJacobian(legs, J);
  return IsSingular(J) || (J.determinant() > 0.0) != (J_home.determinant() > 0.0);
}

const Hexapod* Find(std::span<const NamedHexapod> hexapods, std::string_view name) {
  for (const NamedHexapod& named : hexapods) {
    if (named.name == name) {
      return named.hexapod;
    }
  }
  return nullptr;
}

// Whatever ends each excursion is really there: just inside, every leg of every hexapod is
// within its stroke and no Jacobian is singular; just outside, the named leg is past the named
// limit, or the named hexapod's Jacobian has gone through a singularity, or the search bound
// is reached.
void ExpectEveryExcursionEndsAtItsLimit(const std::array<AxisExcursion, 12>& excursions,
                                        const WorkspaceOptions& options) {
  const auto hexapods = ThesisHexapods();
  for (const AxisExcursion& e : excursions) {
    SCOPED_TRACE(std::string{kAxisNames[static_cast<std::size_t>(e.axis)]} +
                 (e.direction > 0 ? "+" : "-"));
    EXPECT_GT(e.excursion, 0.0);
    for (const NamedHexapod& named : hexapods) {
      LegSolution legs;
      SolveInverseKinematics(*named.hexapod, Along(e, e.excursion - 1e-6), legs);
      EXPECT_TRUE(legs.reachable) << named.name;
      EXPECT_FALSE(SingularOrDeterminantFlipped(*named.hexapod, Along(e, e.excursion - 1e-6)))
          << named.name;
    }
    if (e.limit.hexapod_name.empty()) {
      EXPECT_EQ(e.limit.leg, -1);
      EXPECT_EQ(e.excursion, e.axis < 3 ? options.max_translation_m : options.max_rotation_rad);
      continue;
    }
    const Hexapod* limiting = Find(hexapods, e.limit.hexapod_name);
    ASSERT_NE(limiting, nullptr) << e.limit.hexapod_name;
    if (e.limit.singular) {
      EXPECT_EQ(e.limit.leg, -1);
      EXPECT_TRUE(SingularOrDeterminantFlipped(*limiting, Along(e, e.excursion + 1e-6)));
      continue;
    }
    ASSERT_GE(e.limit.leg, 0);
    const double length = LegLengthsAt(*limiting, Along(e, e.excursion + 1e-6))[e.limit.leg];
    if (e.limit.at_max_length) {
      EXPECT_GT(length, limiting->max_length_m);
    } else {
      EXPECT_LT(length, limiting->min_length_m);
    }
  }
}

TEST(Workspace, EveryExcursionEndsAtTheLimitItNames) {
  ExpectEveryExcursionEndsAtItsLimit(ThesisWorkspace(), WorkspaceOptions{});
  // With the default search bounds every translation and tilt ends at a leg's stroke.
  for (const AxisExcursion& e : ThesisWorkspace()) {
    if (e.axis < 5) {
      EXPECT_GE(e.limit.leg, 0) << e.axis;
    }
  }
}

TEST(Workspace, YawEndsAtTheRotationalSingularityGivenRoomToReachIt) {
  WorkspaceOptions options;
  options.max_rotation_rad = 2.5;
  const auto hexapods = ThesisHexapods();
  const auto excursions = AnalyzeWorkspace(hexapods, Thesis().home, options);
  ExpectEveryExcursionEndsAtItsLimit(excursions, options);
  for (const std::size_t k : {std::size_t{10}, std::size_t{11}}) {
    std::printf("yaw %s: %.6f deg, %s%s\n", k == 10 ? "+" : "-",
                excursions[k].excursion / testing::kDeg,
                std::string{excursions[k].limit.hexapod_name}.c_str(),
                excursions[k].limit.singular ? " singular" : "");
    EXPECT_TRUE(excursions[k].limit.singular);
  }
}

TEST(Workspace, CoversTable3AndIsComparedWithTable2) {
  const auto& envelope = Thesis().envelope;
  std::printf("%-6s %-4s %12s %10s %-15s %-4s %-4s %s\n", "axis", "dir", "excursion", "Table 2",
              "limited by", "leg", "end", "meets Table 2");
  int meets_table2 = 0;
  for (const AxisExcursion& e : ThesisWorkspace()) {
    const auto axis = static_cast<std::size_t>(e.axis);
    const bool rotation = e.axis >= 3;
    const double scale = rotation ? 1.0 / testing::kDeg : 1000.0;
    const double table2 = envelope.axes[axis].displacement;
    const bool meets = e.excursion >= table2;
    meets_table2 += meets ? 1 : 0;
    const std::string limited_by =
        e.limit.hexapod_name.empty() ? "search bound" : std::string{e.limit.hexapod_name};
    const std::string leg = e.limit.leg >= 0 ? std::to_string(e.limit.leg + 1) : "-";
    const char* end = e.limit.leg < 0 ? (e.limit.singular ? "sing" : "-")
                                      : (e.limit.at_max_length ? "max" : "min");
    std::printf("%-6s %-4s %9.3f %-3s %7.1f %-3s %-15s %-4s %-4s %s\n", kAxisNames[axis],
                e.direction > 0 ? "+" : "-", e.excursion * scale, rotation ? "deg" : "mm",
                table2 * scale, rotation ? "deg" : "mm", limited_by.c_str(), leg.c_str(), end,
                meets ? "yes" : "NO");
    const std::string key = std::string{kAxisNames[axis]} + (e.direction > 0 ? "_plus" : "_minus");
    RecordProperty(key + (rotation ? "_deg" : "_mm"), std::to_string(e.excursion * scale));
    const double table3 =
        rotation ? envelope.continuous_rotation_rad : envelope.continuous_translation_m;
    EXPECT_GE(e.excursion, table3) << key;
  }
  RecordProperty("directions_meeting_table2", meets_table2);
}

TEST(Workspace, SearchBoundIsReportedWhenNoLimitIsMet) {
  WorkspaceOptions options;
  options.max_translation_m = 0.01;
  options.max_rotation_rad = 0.01;
  const auto hexapods = ThesisHexapods();
  for (const AxisExcursion& e : AnalyzeWorkspace(hexapods, Thesis().home, options)) {
    EXPECT_EQ(e.limit.leg, -1);
    EXPECT_TRUE(e.limit.hexapod_name.empty());
    EXPECT_DOUBLE_EQ(e.excursion, 0.01);
  }
}

TEST(Workspace, ASecondHexapodCanOnlyShrinkTheWorkspace) {
  const std::array<NamedHexapod, 1> actuators_only{
      NamedHexapod{"actuators", &Thesis().actuators}};
  const auto alone = AnalyzeWorkspace(actuators_only, Thesis().home);
  const auto& both = ThesisWorkspace();
  for (std::size_t k = 0; k < both.size(); ++k) {
    EXPECT_LE(both[k].excursion, alone[k].excursion + 1e-9) << k;
  }
}

}  // namespace
}  // namespace teleop::kinematics
