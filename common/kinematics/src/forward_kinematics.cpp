#include "teleop/kinematics/forward_kinematics.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include <Eigen/Geometry>

#include "rotation.hpp"

namespace teleop::kinematics {
namespace {

// A pivot of the Newton matrix below this fraction of its largest entry means the matrix is
// singular or so ill-conditioned that the pose is not determined by the lengths. On the thesis
// platform the smallest pivot ratio is about 6 / cond(J) near a singularity, so this matches
// kSingularConditionNumber to within a factor of ten, at no SVD's cost; inside the Table 2
// envelope it stays above 0.08 (0.16 at home).
constexpr double kSingularPivotRatio = 1e-6;

// Backtracking halves a Newton step at most this many times (down to 1/1024 of it). A
// residual that still does not fall has stalled: Newton with a line search is then being drawn
// to a singular pose that does not have these lengths, creeping ever more slowly (its steps
// grow, the accepted fractions shrink). Lengths that a pose has are met with full steps.
constexpr int kMaxStepHalvings = 10;

// The other face of a stall: steps that each take off less than 10 % of sum f^2, several in a
// row. Newton on lengths a pose has cuts sum f^2 at least in half per step from home to
// anywhere in the Table 2 envelope (and by orders of magnitude once close); on inconsistent
// lengths it creeps at 0.99 per step.
constexpr double kSlowStepRatio = 0.9;
constexpr int kMaxSlowSteps = 3;

// Everything the iteration needs at one pose: f, the leg vectors, and the pieces of the
// Newton matrix, with sin and cos computed once.
struct Evaluation {
  std::array<Eigen::Vector3d, kLegCount> d_AiBi_A;
  std::array<Eigen::Vector3d, kLegCount> p_BoBi_A;
  // Rotation axes of roll, pitch and yaw, expressed in A: dR/dtheta_k b = axis_k x (R b).
  Eigen::Vector3d roll_axis_A;
  Eigen::Vector3d pitch_axis_A;
  Vector6d f_m2;
  double sum_abs_m2 = 0.0;
  double sum_squares_m4 = 0.0;
};

void Evaluate(const Hexapod& hexapod, const LegLengths& lengths_m, const PoseVector& a,
              Evaluation& out) noexcept {
  // R_AB as RotationAB, keeping the sines and cosines for the pitch axis.
  const detail::EulerSines t = detail::SinesOf(a);
  const Eigen::Matrix3d R_AB = detail::Rotation(t);
  // Roll turns about B's x axis (R's first column), pitch about Rz(yaw) y, yaw about A's z.
  out.roll_axis_A = R_AB.col(0);
  out.pitch_axis_A = {-t.sy, t.cy, 0.0};
  const Eigen::Vector3d p_AoBo_A = a.head<3>();
  out.sum_abs_m2 = 0.0;
  out.sum_squares_m4 = 0.0;
  for (int i = 0; i < kLegCount; ++i) {
    const auto leg = static_cast<std::size_t>(i);
    out.p_BoBi_A[leg] = R_AB * hexapod.p_BoBi_B[leg];
    out.d_AiBi_A[leg] = p_AoBo_A + out.p_BoBi_A[leg] - hexapod.p_AoAi_A[leg];
    // Thesis eq. (4): f_i = d_ix^2 + d_iy^2 + d_iz^2 - l_i^2.
    const double f = out.d_AiBi_A[leg].squaredNorm() - lengths_m[i] * lengths_m[i];
    out.f_m2[i] = f;
    out.sum_abs_m2 += std::abs(f);
    out.sum_squares_m4 += f * f;
  }
}

// The Newton system [A | C] of steps 4 and 5, one row per leg.
using NewtonSystem = Eigen::Matrix<double, kLegCount, kLegCount + 1>;

// The thesis' A_ij = df_i/da_j and C_i = -f_i. df_i/dp = 2 d_i; df_i/dtheta_k =
// 2 d_i . (dR/dtheta_k b_i) = 2 d_i . (axis_k x R b_i) = 2 axis_k . (R b_i x d_i).
void BuildNewtonSystem(const Evaluation& e, NewtonSystem& system) noexcept {
  for (int i = 0; i < kLegCount; ++i) {
    const auto leg = static_cast<std::size_t>(i);
    const Eigen::Vector3d& d = e.d_AiBi_A[leg];
    const Eigen::Vector3d m = e.p_BoBi_A[leg].cross(d);
    system(i, 0) = 2.0 * d.x();
    system(i, 1) = 2.0 * d.y();
    system(i, 2) = 2.0 * d.z();
    system(i, 3) = 2.0 * e.roll_axis_A.dot(m);
    system(i, 4) = 2.0 * e.pitch_axis_A.dot(m);
    system(i, 5) = 2.0 * m.z();
    system(i, kLegCount) = -e.f_m2[i];
  }
}

// Solves A delta = C by Gaussian elimination with partial pivoting on [A | C] (destroyed).
// Returns false when a pivot is below kSingularPivotRatio of A's largest entry or is not
// finite. Fixed size, no allocation. Stored column by column: the pivot search and each
// column's update run down contiguous memory, and with every trip count a constant the
// compiler unrolls the whole elimination. Entries below the diagonal are left stale (never
// read again).
bool SolveNewtonSystem(NewtonSystem& system, Vector6d& delta) noexcept {
  const double scale = system.leftCols<kLegCount>().cwiseAbs().maxCoeff();
  if (!(scale > 0.0) || !std::isfinite(scale)) {
    return false;
  }
  const double smallest_pivot = kSingularPivotRatio * scale;
  Vector6d inverse_pivots;
#pragma GCC unroll 6
  for (int k = 0; k < kLegCount; ++k) {
    int pivot_row = k;
    double pivot_abs = std::abs(system(k, k));
#pragma GCC unroll 6
    for (int r = k + 1; r < kLegCount; ++r) {
      const double candidate = std::abs(system(r, k));
      pivot_row = candidate > pivot_abs ? r : pivot_row;
      pivot_abs = candidate > pivot_abs ? candidate : pivot_abs;
    }
    if (!(pivot_abs >= smallest_pivot)) {
      return false;
    }
#pragma GCC unroll 7
    for (int j = k; j <= kLegCount; ++j) {
      std::swap(system(k, j), system(pivot_row, j));
    }
    inverse_pivots[k] = 1.0 / system(k, k);
    double multipliers[kLegCount];
#pragma GCC unroll 6
    for (int r = k + 1; r < kLegCount; ++r) {
      multipliers[r] = system(r, k) * inverse_pivots[k];
    }
#pragma GCC unroll 7
    for (int j = k + 1; j <= kLegCount; ++j) {
      const double pivot_row_entry = system(k, j);
#pragma GCC unroll 6
      for (int r = k + 1; r < kLegCount; ++r) {
        system(r, j) -= multipliers[r] * pivot_row_entry;
      }
    }
  }
#pragma GCC unroll 6
  for (int k = kLegCount - 1; k >= 0; --k) {
    double sum = system(k, kLegCount);
#pragma GCC unroll 6
    for (int j = k + 1; j < kLegCount; ++j) {
      sum -= system(k, j) * delta[j];
    }
    delta[k] = sum * inverse_pivots[k];
  }
  return true;
}

bool AllFinite(const Vector6d& v) noexcept {
  for (int i = 0; i < 6; ++i) {
    if (!std::isfinite(v[i])) {
      return false;
    }
  }
  return true;
}

}  // namespace

std::string_view ToString(FkStatus status) noexcept {
  switch (status) {
    case FkStatus::kConverged:
      return "converged";
    case FkStatus::kIterationLimit:
      return "iteration limit";
    case FkStatus::kSingularJacobian:
      return "singular jacobian";
    case FkStatus::kInconsistentLengths:
      return "inconsistent lengths";
    case FkStatus::kLengthOutOfRange:
      return "length out of range";
    case FkStatus::kInvalidInput:
      return "invalid input";
  }
  return "unknown";
}

FkResult SolveForwardKinematics(const Hexapod& hexapod, const LegLengths& lengths_m,
                                const PoseVector& guess, const FkOptions& options) noexcept {
  FkResult result;
  result.residual_m2 = std::numeric_limits<double>::infinity();
  if (!AllFinite(guess)) {
    result.status = FkStatus::kInvalidInput;
    return result;
  }
  result.pose = guess;
  for (int i = 0; i < kLegCount; ++i) {
    if (!std::isfinite(lengths_m[i]) || !(lengths_m[i] > 0.0)) {
      result.status = FkStatus::kInvalidInput;
      return result;
    }
  }

  // Two evaluations that trade places when a step is accepted (pointers, not copies).
  Evaluation evaluations[2];
  Evaluation* current = &evaluations[0];
  Evaluation* trial = &evaluations[1];
  Evaluate(hexapod, lengths_m, guess, *current);
  result.residual_m2 = current->sum_abs_m2;
  for (int i = 0; i < kLegCount; ++i) {
    if (lengths_m[i] < hexapod.min_length_m - options.range_tolerance_m ||
        lengths_m[i] > hexapod.max_length_m + options.range_tolerance_m) {
      result.status = FkStatus::kLengthOutOfRange;
      return result;
    }
  }

  PoseVector a = guess;
  NewtonSystem system;
  bool shortened_steps = false;
  int slow_steps = 0;
  for (int iteration = 0;; ++iteration) {
    // Step 5: C = -f; stop when sum |C| is below the tolerance.
    if (current->sum_abs_m2 < options.residual_tolerance_m2) {
      result.status = FkStatus::kConverged;
      break;
    }
    if (iteration >= options.max_iterations) {
      result.status = FkStatus::kIterationLimit;
      break;
    }
    // Steps 4 and 6: A delta = C.
    BuildNewtonSystem(*current, system);
    Vector6d delta;
    if (!SolveNewtonSystem(system, delta)) {
      // A singular A at the guess, or reached by full steps, is a singular pose; reached while
      // the safeguard was shortening steps, it is where a stalled residual was heading.
      result.status = shortened_steps ? FkStatus::kInconsistentLengths
                                      : FkStatus::kSingularJacobian;
      break;
    }
    result.iterations = iteration + 1;

    // Step 7 with a safeguard: the full Newton step whenever it reduces sum f^2 (the usual
    // case, so the fast path costs one evaluation per iteration), else halve it. The Newton
    // direction always descends sum f^2 when A is regular, so a step that cannot be made to
    // descend means the residual has stalled: no pose near here has these lengths.
    double step_fraction = 1.0;
    bool descended = false;
    for (int halving = 0; halving <= kMaxStepHalvings; ++halving) {
      Evaluate(hexapod, lengths_m, a + step_fraction * delta, *trial);
      if (trial->sum_squares_m4 < current->sum_squares_m4) {
        descended = true;
        break;
      }
      step_fraction *= 0.5;
    }
    if (!descended) {
      result.status = FkStatus::kInconsistentLengths;
      break;
    }
    shortened_steps = shortened_steps || step_fraction < 1.0;
    slow_steps =
        trial->sum_squares_m4 > kSlowStepRatio * current->sum_squares_m4 ? slow_steps + 1 : 0;
    a += step_fraction * delta;
    std::swap(current, trial);
    if (slow_steps >= kMaxSlowSteps && !(current->sum_abs_m2 < options.residual_tolerance_m2)) {
      result.status = FkStatus::kInconsistentLengths;
      break;
    }

    // Step 6's second test: a vanishing step ends the iteration; it has converged only if
    // the residual agrees, otherwise the steps died out on a residual that will not fall.
    if (step_fraction * delta.cwiseAbs().sum() < options.step_tolerance) {
      result.status = current->sum_abs_m2 < options.residual_tolerance_m2
                          ? FkStatus::kConverged
                          : FkStatus::kInconsistentLengths;
      break;
    }
  }
  result.pose = a;
  result.residual_m2 = current->sum_abs_m2;
  return result;
}

FkResult ForwardKinematicsTracker::Solve(const Hexapod& hexapod, const LegLengths& lengths_m,
                                         const FkOptions& options) noexcept {
  const PoseVector& last = history_[0];
  FkResult result;
  if (known_ >= 2) {
    const PoseVector predicted =
        known_ >= 3 ? PoseVector{3.0 * (history_[0] - history_[1]) + history_[2]}
                    : PoseVector{2.0 * history_[0] - history_[1]};
    result = SolveForwardKinematics(hexapod, lengths_m, predicted, options);
    // Invalid or out-of-range lengths fail from any start: no second try for them.
    const bool start_dependent = result.status == FkStatus::kIterationLimit ||
                                 result.status == FkStatus::kSingularJacobian ||
                                 result.status == FkStatus::kInconsistentLengths;
    if (!result.converged() && start_dependent) {
      const int predicted_iterations = result.iterations;
      result = SolveForwardKinematics(hexapod, lengths_m, last, options);
      result.iterations += predicted_iterations;
    }
  } else {
    result = SolveForwardKinematics(hexapod, lengths_m, last, options);
  }
  if (result.converged()) {
    history_[2] = history_[1];
    history_[1] = history_[0];
    history_[0] = result.pose;
    known_ = known_ < 3 ? known_ + 1 : 3;
  } else {
    known_ = 1;
  }
  return result;
}

}  // namespace teleop::kinematics
