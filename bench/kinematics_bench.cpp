// Kinematics benchmarks with KDL, the peer, in the same run (scripts/bench prints the ratios):
//   FK of one configuration: armkit vs KDL ChainFkSolverPos_recursive;
//   pose IK: armkit's closed form vs KDL ChainIkSolverPos_LMA on the same reachable poses, each
//   with its measured success rate (counter success_rate);
//   position IK with the redundancy resolved over the whole family: a stream (each seed the
//   previous answer, what arm-ik does), random seeds, the zero seed, and a pinned swivel.
#include <benchmark/benchmark.h>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/frames.hpp>
#include <random>
#include <vector>

#include "arm/kinematics/fk.hpp"
#include "arm/kinematics/ik.hpp"
#include "arm/model/model.hpp"

namespace {

using arm::JointVector;

const arm::Model& model() {
    static const arm::Model m = *arm::builtin_model("dc-arm");
    return m;
}

// The same DH rows in KDL; `scale` 1e-3 gives metres (what LMA's default tolerances expect).
KDL::Chain kdl_chain(double scale) {
    KDL::Chain chain;
    for (const arm::Joint& j : model().joints)
        chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ),
                                      KDL::Frame::DH(j.dh.a * scale, j.dh.alpha, j.dh.d * scale,
                                                     j.dh.theta_offset)));
    return chain;
}

// Fixed-seed random configurations inside the limits.
const std::vector<JointVector>& configs() {
    static const std::vector<JointVector> qs = [] {
        std::mt19937_64 rng(2011);
        std::vector<JointVector> v(4096, JointVector::Zero(arm::kThesisJointCount));
        for (auto& q : v)
            for (int i = 0; i < arm::kThesisJointCount; ++i)
                q[i] = std::uniform_real_distribution<double>(model().joints[i].min,
                                                              model().joints[i].max)(rng);
        return v;
    }();
    return qs;
}

void BM_Fk_Armkit(benchmark::State& state) {
    const auto& qs = configs();
    size_t k = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(arm::forward_kinematics(model(), qs[k]));
        k = (k + 1) & (qs.size() - 1);
    }
}
BENCHMARK(BM_Fk_Armkit);

void BM_Fk_Kdl(benchmark::State& state) {
    const KDL::Chain chain = kdl_chain(1.0);
    KDL::ChainFkSolverPos_recursive solver(chain);
    const auto& qs = configs();
    std::vector<KDL::JntArray> jq(qs.size(), KDL::JntArray(arm::kThesisJointCount));
    for (size_t k = 0; k < qs.size(); ++k)
        for (int i = 0; i < arm::kThesisJointCount; ++i) jq[k](i) = qs[k][i];
    KDL::Frame f;
    size_t k = 0;
    for (auto _ : state) {
        solver.JntToCart(jq[k], f);
        benchmark::DoNotOptimize(f);
        k = (k + 1) & (qs.size() - 1);
    }
}
BENCHMARK(BM_Fk_Kdl);

// Reachable poses: FK of the random configurations.
const std::vector<Eigen::Isometry3d>& poses() {
    static const std::vector<Eigen::Isometry3d> ps = [] {
        std::vector<Eigen::Isometry3d> v;
        for (const auto& q : configs()) v.push_back(arm::forward_kinematics(model(), q));
        return v;
    }();
    return ps;
}

// A pose answer counts as a success when its FK reproduces the target to 1e-6 mm and 1e-9 rad
// (armkit) or when LMA reports convergence (its default eps 1e-5) and reproduces it to 0.01 mm
// and 1e-4 rad.
bool reproduces(const Eigen::Isometry3d& want, const Eigen::Isometry3d& got, double mm, double rad) {
    return (want.translation() - got.translation()).norm() <= mm &&
           Eigen::AngleAxisd(want.linear().transpose() * got.linear()).angle() <= rad;
}

void BM_PoseIk_Armkit(benchmark::State& state) {
    const auto& ps = poses();
    size_t k = 0;
    long tried = 0, ok = 0;
    for (auto _ : state) {
        const arm::IkResult r = arm::ik_pose(model(), ps[k], JointVector::Zero(arm::kThesisJointCount));
        benchmark::DoNotOptimize(r.q);
        ++tried;
        ok += r.status == arm::IkStatus::ok;
        k = (k + 1) & (ps.size() - 1);
    }
    // Success checked outside the timed loop, on every pose.
    long verified = 0;
    for (const auto& T : ps) {
        const arm::IkResult r = arm::ik_pose(model(), T, JointVector::Zero(arm::kThesisJointCount));
        verified += r.status == arm::IkStatus::ok &&
                    reproduces(T, arm::forward_kinematics(model(), r.q), 1e-6, 1e-9);
    }
    state.counters["success_rate"] = static_cast<double>(verified) / ps.size();
    state.counters["status_ok_rate"] = static_cast<double>(ok) / tried;
}
BENCHMARK(BM_PoseIk_Armkit);

void BM_PoseIk_KdlLma(benchmark::State& state) {
    const KDL::Chain chain = kdl_chain(1e-3);
    KDL::ChainIkSolverPos_LMA solver(chain);  // KDL's defaults: eps 1e-5, 500 iterations
    KDL::ChainFkSolverPos_recursive fk(chain);
    const auto& ps = poses();
    std::vector<KDL::Frame> targets;
    for (const auto& T : ps) {
        KDL::Frame f;
        for (int r = 0; r < 3; ++r) {
            f.p(r) = T.translation()[r] * 1e-3;
            for (int c = 0; c < 3; ++c) f.M(r, c) = T.linear()(r, c);
        }
        targets.push_back(f);
    }
    KDL::JntArray init(arm::kThesisJointCount), out(arm::kThesisJointCount);  // the zero seed, as armkit's
    size_t k = 0;
    long tried = 0, ok = 0;
    for (auto _ : state) {
        const int rc = solver.CartToJnt(init, targets[k], out);
        state.PauseTiming();
        ++tried;
        if (rc >= 0) {
            KDL::Frame f;
            fk.JntToCart(out, f);
            Eigen::Isometry3d got = Eigen::Isometry3d::Identity();
            for (int r = 0; r < 3; ++r) {
                got.translation()[r] = f.p(r) * 1e3;
                for (int c = 0; c < 3; ++c) got.linear()(r, c) = f.M(r, c);
            }
            ok += reproduces(ps[k], got, 1e-2, 1e-4);
        }
        k = (k + 1) & (ps.size() - 1);
        state.ResumeTiming();
    }
    state.counters["success_rate"] = static_cast<double>(ok) / tried;
}
BENCHMARK(BM_PoseIk_KdlLma)->Iterations(4096);

// Points of a smooth closed path through the workspace (about 1 mm apart): the stream case.
const std::vector<Eigen::Vector3d>& path() {
    static const std::vector<Eigen::Vector3d> pts = [] {
        std::vector<Eigen::Vector3d> v;
        for (int k = 0; k < 4096; ++k) {
            const double t = 2 * arm::kPi * k / 4096.0;
            v.emplace_back(350 * std::cos(t), 250 * std::sin(2 * t) + 100, 150 * std::sin(3 * t));
        }
        return v;
    }();
    return pts;
}

const std::vector<Eigen::Vector3d>& points() {
    static const std::vector<Eigen::Vector3d> pts = [] {
        std::vector<Eigen::Vector3d> v;
        for (const auto& q : configs()) v.push_back(arm::fk_position(model(), q));
        return v;
    }();
    return pts;
}

void BM_PositionIk_Stream(benchmark::State& state) {
    const auto& pts = path();
    JointVector seed = JointVector::Zero(arm::kThesisJointCount);
    size_t k = 0;
    long ok = 0, tried = 0;
    for (auto _ : state) {
        const arm::IkResult r = arm::ik_position(model(), pts[k], seed);
        if (r.status == arm::IkStatus::ok) seed = r.q, ++ok;
        ++tried;
        k = (k + 1) & (pts.size() - 1);
    }
    state.counters["success_rate"] = static_cast<double>(ok) / tried;
}
BENCHMARK(BM_PositionIk_Stream);

void BM_PositionIk_RandomSeed(benchmark::State& state) {
    const auto& pts = points();
    const auto& seeds = configs();
    size_t k = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(arm::ik_position(model(), pts[k], seeds[(k * 7 + 3) & 4095]).q);
        k = (k + 1) & (pts.size() - 1);
    }
}
BENCHMARK(BM_PositionIk_RandomSeed);

void BM_PositionIk_ZeroSeed(benchmark::State& state) {
    const auto& pts = points();
    size_t k = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(arm::ik_position(model(), pts[k], JointVector::Zero(arm::kThesisJointCount)).q);
        k = (k + 1) & (pts.size() - 1);
    }
}
BENCHMARK(BM_PositionIk_ZeroSeed);

void BM_PositionIk_PinnedSwivel(benchmark::State& state) {
    const auto& pts = points();
    arm::PositionIkOptions o;
    o.swivel = 0.5;
    size_t k = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(arm::ik_position(model(), pts[k], JointVector::Zero(arm::kThesisJointCount), o).q);
        k = (k + 1) & (pts.size() - 1);
    }
}
BENCHMARK(BM_PositionIk_PinnedSwivel);

}  // namespace

BENCHMARK_MAIN();
