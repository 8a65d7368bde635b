// Grasp planning and its parts: how long a whole plan takes (the IK candidates, the pre-grasp
// and lift IK, and every sampled collision check along every move), for a plan found in the
// default order, one that needs another order, one where every order and configuration fails
// (the worst case: all 80 distinct single-joint moves per configuration checked), and the tray
// with both arms; plus one clearance evaluation and one trajectory segment.
#include <benchmark/benchmark.h>

#include "arm/model/calibration.hpp"
#include "arm/planning/grasp.hpp"
#include "arm/planning/trajectory.hpp"

namespace {

const arm::Model& dc() {
    static const arm::Model m = *arm::builtin_model("dc-arm");
    return m;
}
const arm::Calibration& cal() {
    static const arm::Calibration c = *arm::builtin_calibration("dc-arm");
    return c;
}

void plan(benchmark::State& state, Eigen::Vector3d base, arm::ApproachPreference approach, bool expect_ok) {
    arm::GraspOptions opt;
    opt.approach = approach;
    for (auto _ : state) {
        arm::PlanOutcome r = arm::plan_grasp(dc(), cal().obstacles, base, cal().up(), opt);
        if (r.ok != expect_ok) state.SkipWithError("unexpected planning result");
        benchmark::DoNotOptimize(r);
    }
}

void BM_PlanThesisBottle(benchmark::State& s) {
    plan(s, cal().camera_to_base * Eigen::Vector3d(76.35, 1.62, 438.5), arm::ApproachPreference::horizontal, true);
}
void BM_PlanBehindPlatform(benchmark::State& s) {
    plan(s, cal().camera_to_base * Eigen::Vector3d(40.75, -306.68, 516.7), arm::ApproachPreference::horizontal, true);
}
void BM_PlanBlockedInsidePlatform(benchmark::State& s) {
    plan(s, Eigen::Vector3d(0, 450, 80), arm::ApproachPreference::horizontal, false);
}

void BM_PlanTrayBothArms(benchmark::State& state) {
    const arm::Model left = *arm::builtin_model("dc-arm-left");
    const arm::Calibration cl = *arm::builtin_calibration("dc-arm-left");
    arm::GraspOptions opt;
    opt.approach = arm::ApproachPreference::above;
    const Eigen::Vector3d tr = cal().camera_to_base * Eigen::Vector3d(-145.8, -62.2, 533);
    const Eigen::Vector3d tl = cl.camera_to_base * Eigen::Vector3d(281.1, -62.2, 533);
    for (auto _ : state) {
        auto r = arm::plan_grasp(dc(), cal().obstacles, tr, cal().up(), opt);
        auto l = arm::plan_grasp_mirrored(left, cl.obstacles, tl, cl.up(), opt);
        if (!r.ok || !l.ok) state.SkipWithError("tray plan failed");
        benchmark::DoNotOptimize(r);
        benchmark::DoNotOptimize(l);
    }
}

void BM_ArmClearance(benchmark::State& state) {
    arm::JointVector q(arm::kThesisJointCount);
    q << 0.7, 1.4, -1.9, -1.9, -0.5;
    for (auto _ : state) benchmark::DoNotOptimize(arm::arm_clearance(dc(), q, cal().obstacles));
}

void BM_TrapezoidSegmentPlanAndSample100(benchmark::State& state) {
    const arm::JointLimits l = arm::model_limits(dc());
    arm::JointVector a = arm::JointVector::Zero(arm::kThesisJointCount), b(arm::kThesisJointCount);
    b << 0.7, 1.4, -1.9, -1.9, -0.5;
    for (auto _ : state) {
        arm::Segment s = arm::plan_segment(a, b, l, arm::Profile::trapezoid, 0, 0.01);
        for (int i = 0; i < 100; ++i) benchmark::DoNotOptimize(arm::evaluate(s, s.duration * i / 100));
    }
}

}  // namespace

BENCHMARK(BM_PlanThesisBottle)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanBehindPlatform)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanBlockedInsidePlatform)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanTrayBothArms)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ArmClearance);
BENCHMARK(BM_TrapezoidSegmentPlanAndSample100)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
