// Numeric IK of a general serial chain against KDL in the same run (issue 15): 10,000 random
// reachable poses of the UR5 (FK of fixed-seed random joint values within its limits), every
// solver from the zero seed, each pose timed on its own (steady_clock) so that the mean and the
// 99th percentile per pose are both reported. A pose counts as solved only when FK of the answer
// (armkit's chain_fk, the same check for every solver) is within 1e-5 m and 1e-4 rad of the
// target and the answer is inside the limits.
//   armkit numeric_ik (task pose, its default budget: 5 ms, restarts as needed), and with a
//   budget of 200 restarts instead (the same answers at any load);
//   KDL ChainIkSolverPos_LMA (eps 1e-5, 500 iterations: its defaults), in metres;
//   KDL ChainIkSolverPos_NR_JL with the UR5's limits (eps 1e-5, 100 iterations), in metres.
// And the 5-DOF thesis arms and the 4-DOF OpenManipulator-X (whose approach axis lies in the
// vertical plane through its base axis: position + pitch) with the position and the approach axis
// (IkTask::position_approach), armkit only (KDL's solvers take whole poses). The UR5 and the
// OpenManipulator-X are the built-in models (lib/src/model/ur5.cpp, openmanipulator_x.cpp).
// Counters: success_pct, mean_us, p99_us, max_us. Run: build/bin/chain_ik_bench (one pass each).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <functional>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <random>
#include <vector>

#include "../tests/unit/kinematics/kdl_peer.hpp"
#include "../tests/unit/kinematics/ur5_chain.hpp"
#include "arm/kinematics/numeric_ik.hpp"

namespace {

using arm::ChainVector;
using arm::SerialChain;

constexpr int kPoses = 10'000;
constexpr double kToleranceMm = 1e-2;   // 1e-5 m
constexpr double kToleranceRad = 1e-4;
constexpr double kMetre = 1e-3;         // mm to m for KDL

ChainVector random_inside(const SerialChain& c, std::mt19937_64& rng) {
    ChainVector q(static_cast<Eigen::Index>(c.joints.size()));
    for (size_t i = 0; i < c.joints.size(); ++i)
        q[static_cast<Eigen::Index>(i)] =
            std::uniform_real_distribution<double>(c.joints[i].min, c.joints[i].max)(rng);
    return q;
}

std::vector<Eigen::Isometry3d> targets_of(const SerialChain& c, uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::vector<Eigen::Isometry3d> v;
    for (int k = 0; k < kPoses; ++k) v.push_back(arm::chain_fk(c, random_inside(c, rng)));
    return v;
}

bool inside(const SerialChain& c, const ChainVector& q) {
    for (size_t i = 0; i < c.joints.size(); ++i) {
        const double v = q[static_cast<Eigen::Index>(i)];
        if (!(v >= c.joints[i].min && v <= c.joints[i].max)) return false;
    }
    return true;
}

bool meets(const SerialChain& c, arm::IkTask task, const Eigen::Isometry3d& want, const ChainVector& q) {
    const Eigen::Isometry3d got = arm::chain_fk(c, q);
    if (!inside(c, q) || (want.translation() - got.translation()).norm() > kToleranceMm) return false;
    if (task == arm::IkTask::position_approach) {
        const Eigen::Vector3d a = want.linear().col(2), b = got.linear().col(2);
        return std::atan2(a.cross(b).norm(), a.dot(b)) <= kToleranceRad;
    }
    return Eigen::AngleAxisd(want.linear().transpose() * got.linear()).angle() <= kToleranceRad;
}

// Times `solve` on every target, one at a time (wall clock, steady_clock), then checks each answer
// after the pass. cpu_mean_us is the pass's process CPU time per pose: under load it shows how
// much of the wall time was other processes' (docs/performance.md).
void run(benchmark::State& state, const SerialChain& c, arm::IkTask task,
         const std::vector<Eigen::Isometry3d>& targets,
         const std::function<ChainVector(const Eigen::Isometry3d&)>& solve) {
    std::vector<double> us;
    std::vector<ChainVector> answers;
    std::clock_t cpu = 0;
    for (auto _ : state) {
        us.clear();
        answers.clear();
        us.reserve(targets.size());
        answers.reserve(targets.size());
        const std::clock_t cpu_start = std::clock();
        for (const Eigen::Isometry3d& t : targets) {
            const auto start = std::chrono::steady_clock::now();
            answers.push_back(solve(t));
            const auto stop = std::chrono::steady_clock::now();
            us.push_back(std::chrono::duration<double, std::micro>(stop - start).count());
        }
        cpu = std::clock() - cpu_start;
    }
    long solved = 0;
    for (size_t k = 0; k < targets.size(); ++k) solved += meets(c, task, targets[k], answers[k]);
    double sum = 0;
    for (double u : us) sum += u;
    std::sort(us.begin(), us.end());
    const auto count = static_cast<double>(us.size());
    state.counters["success_pct"] = 100.0 * static_cast<double>(solved) / count;
    state.counters["mean_us"] = sum / count;
    state.counters["p99_us"] = us[us.size() * 99 / 100];
    state.counters["max_us"] = us.back();
    state.counters["cpu_mean_us"] = 1e6 * static_cast<double>(cpu) / CLOCKS_PER_SEC / count;
}

const SerialChain& ur5() {
    static const SerialChain c = arm::test::ur5();
    return c;
}
const std::vector<Eigen::Isometry3d>& ur5_targets() {
    static const auto v = targets_of(ur5(), 2023);
    return v;
}

void BM_Ur5Ik_Armkit(benchmark::State& state) {
    arm::NumericIkOptions o;  // task pose, 1e-5 m and 1e-4 rad, the default budget
    const ChainVector zero = ChainVector::Zero(6);
    long iterations = 0, restarts = 0, calls = 0, first = 0;
    run(state, ur5(), arm::IkTask::pose, ur5_targets(), [&](const Eigen::Isometry3d& t) {
        const arm::NumericIkResult r = arm::numeric_ik(ur5(), t, zero, o);
        iterations += r.iterations, restarts += r.restarts, ++calls;
        first += r.restarts == 0 && r.status == arm::NumericIkStatus::ok;
        return r.q;
    });
    state.counters["iterations"] = static_cast<double>(iterations) / static_cast<double>(calls);
    state.counters["restarts"] = static_cast<double>(restarts) / static_cast<double>(calls);
    state.counters["seed_descent_pct"] = 100.0 * static_cast<double>(first) / static_cast<double>(calls);
}
BENCHMARK(BM_Ur5Ik_Armkit)->Iterations(1)->Unit(benchmark::kMillisecond);

// The same with a budget of restarts instead of milliseconds: what the solver finds whatever the
// machine's load (a 5 ms wall-clock budget also runs out while another process has the core).
void BM_Ur5Ik_Armkit_RestartBudget(benchmark::State& state) {
    arm::NumericIkOptions o;
    o.max_restarts = 200;
    o.timeout_ms = 60'000;
    const ChainVector zero = ChainVector::Zero(6);
    run(state, ur5(), arm::IkTask::pose, ur5_targets(),
        [&](const Eigen::Isometry3d& t) { return arm::numeric_ik(ur5(), t, zero, o).q; });
}
BENCHMARK(BM_Ur5Ik_Armkit_RestartBudget)->Iterations(1)->Unit(benchmark::kMillisecond);

ChainVector from_kdl(const KDL::JntArray& q) {
    ChainVector v(static_cast<Eigen::Index>(q.rows()));
    for (unsigned i = 0; i < q.rows(); ++i) v[i] = q(i);
    return v;
}

void BM_Ur5Ik_KdlLma(benchmark::State& state) {
    const KDL::Chain chain = arm::test::kdl_chain(ur5(), kMetre);
    KDL::ChainIkSolverPos_LMA solver(chain);  // its defaults: eps 1e-5, 500 iterations
    KDL::JntArray zero(6), out(6);
    run(state, ur5(), arm::IkTask::pose, ur5_targets(), [&](const Eigen::Isometry3d& t) {
        solver.CartToJnt(zero, arm::test::kdl_frame(t, kMetre), out);
        return from_kdl(out);
    });
}
BENCHMARK(BM_Ur5Ik_KdlLma)->Iterations(1)->Unit(benchmark::kMillisecond);

void BM_Ur5Ik_KdlNrJl(benchmark::State& state) {
    const KDL::Chain chain = arm::test::kdl_chain(ur5(), kMetre);
    KDL::JntArray lo(6), hi(6), zero(6), out(6);
    for (unsigned i = 0; i < 6; ++i) lo(i) = ur5().joints[i].min, hi(i) = ur5().joints[i].max;
    KDL::ChainFkSolverPos_recursive fk(chain);
    KDL::ChainIkSolverVel_pinv vel(chain);
    KDL::ChainIkSolverPos_NR_JL solver(chain, lo, hi, fk, vel, 100, 1e-5);
    run(state, ur5(), arm::IkTask::pose, ur5_targets(), [&](const Eigen::Isometry3d& t) {
        solver.CartToJnt(zero, arm::test::kdl_frame(t, kMetre), out);
        return from_kdl(out);
    });
}
BENCHMARK(BM_Ur5Ik_KdlNrJl)->Iterations(1)->Unit(benchmark::kMillisecond);

// A built-in model of 4 or 5 joints: the position and the approach axis, the roll about it left
// free (a thesis arm, 5 joints; the OpenManipulator-X, 4 joints, whose targets from FK of its own
// joint values are reachable in position and approach together).
void BM_ModelIk_PositionApproach(benchmark::State& state, const char* name) {
    const SerialChain c = arm::chain_of_model(*arm::builtin_model(name));
    arm::NumericIkOptions o;
    o.task = arm::IkTask::position_approach;
    const ChainVector zero = ChainVector::Zero(static_cast<Eigen::Index>(c.joints.size()));
    long iterations = 0, restarts = 0, calls = 0;
    run(state, c, o.task, targets_of(c, 2011), [&](const Eigen::Isometry3d& t) {
        const arm::NumericIkResult r = arm::numeric_ik(c, t, zero, o);
        iterations += r.iterations, restarts += r.restarts, ++calls;
        return r.q;
    });
    state.counters["iterations"] = static_cast<double>(iterations) / static_cast<double>(calls);
    state.counters["restarts"] = static_cast<double>(restarts) / static_cast<double>(calls);
}
BENCHMARK_CAPTURE(BM_ModelIk_PositionApproach, ai_arm, "ai-arm")->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ModelIk_PositionApproach, dc_arm, "dc-arm")->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ModelIk_PositionApproach, openmanipulator_x, "openmanipulator-x")
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
