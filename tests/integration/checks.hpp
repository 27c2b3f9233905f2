#pragma once
// Assertions shared by the job tests (C++ client and spgctl): a fitted model against the study,
// a sensed profile against the mock's truth and the study's compression curves, a grasp against
// its target using the mock's truth. Tolerances and why are in checks.cpp.
#include <string>

#include "spg/v1/gripper.pb.h"
#include "truth.hpp"

namespace spg::test {

void expect_model_matches_study(const v1::FitSPAModelResponse& fit);
void expect_profile_matches_truth(const v1::StiffnessProfile& profile, const MockTruth& truth,
                                  const std::string& tube);

enum class Loop { kOpen, kClosed };
/// Executed grasp by force: the mock's true force at the applied pressure versus the target.
void expect_force_grasp(const v1::GraspResponse& r, double target_n, Loop loop,
                        const MockTruth& truth);
/// Executed grasp by deformation: the true deformation at the applied pressure versus the target.
void expect_deformation_grasp(const v1::GraspResponse& r, double target_mm, Loop loop,
                              const MockTruth& truth);
/// Executed grasp by pressure: applied as asked, prediction and measurement versus truth.
void expect_pressure_grasp(const v1::GraspResponse& r, double pressure_kpa, const MockTruth& truth);

double max_accepted_force_n(const v1::StiffnessProfile& profile);
double max_accepted_deformation_mm(const v1::StiffnessProfile& profile);
int accepted_steps(const v1::StiffnessProfile& profile);

}  // namespace spg::test
