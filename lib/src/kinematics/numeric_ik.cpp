#include "arm/kinematics/numeric_ik.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>

#include "kinematics/dh_transform.hpp"

namespace arm {

namespace {

// The damping added to JᵀJ's diagonal is μ (E + kDampingFloor), E = ½|e|² the weighted cost:
// large far from the target, where the linear model is poor, and vanishing near it, where the
// step becomes Gauss-Newton's and converges quadratically (Sugihara 2011, "Solvability-unconcerned
// inverse kinematics by the Levenberg-Marquardt method"). μ adapts: down after a step that lowers
// the cost, up after one that does not. The factors were tuned on the UR5 benchmark
// (docs/performance.md); damping scaled by JᵀJ's diagonal (Marquardt's) needed 4x the iterations.
constexpr double kDampingFloor = 1e-6;
constexpr double kMuStart = 1, kMuDown = 0.5, kMuUp = 3, kMuGiveUp = 1e8;
// A descent that lowers its cost by less than 30 % over 4 iterations is in a local minimum or
// crawling along a valley: a restart from random joint values is cheaper than following it.
constexpr int kStallWindow = 4;
constexpr double kStallRatio = 0.7;
// Position errors are weighted by this many per reach [1/mm], so that a radian of orientation
// error weighs as much as a third of the arm's reach (UR5: 1 rad as 400 mm). A tenth of the reach
// took twice the iterations on the UR5, three to ten times the same.
constexpr double kPositionWeightPerReach = 3;

using Residual = Eigen::Matrix<double, 6, 1>;
using Normal = Eigen::Matrix<double, kMaxChainJoints, kMaxChainJoints>;

struct Evaluation {
    Residual error = Residual::Zero();  // weighted, 6 rows (unused rows zero)
    ChainJacobian jacobian;             // weighted to match
    double position_error_mm = 0;
    double orientation_error_rad = 0;
    double cost = 0;                    // ½|error|²
};

// What one solve keeps: the chain's links with their constant sines and cosines, the target, the
// limits as arrays.
struct Problem {
    detail::DhLinks links;
    Eigen::Isometry3d target;
    IkTask task = IkTask::pose;
    double position_weight = 0;  // [1/mm]
    int n = 0;
    double lo[kMaxChainJoints] = {}, hi[kMaxChainJoints] = {};
};

// The rotation vector taking `from` to `to` (both rotations in the world frame): axis x angle.
Eigen::Vector3d rotation_error(const Eigen::Matrix3d& from, const Eigen::Matrix3d& to) {
    const Eigen::AngleAxisd aa(to * from.transpose());
    return aa.axis() * aa.angle();
}

// The approach axis only: the rotation about the tool's z axis is left free, so its component is
// projected out of both the error and the angular rows.
void approach_error(const Eigen::Matrix3d& r, const Eigen::Matrix3d& target, Evaluation& ev) {
    const Eigen::Vector3d z = r.col(2), zt = target.col(2);
    const Eigen::Vector3d axis = z.cross(zt);
    const double s = axis.norm();
    ev.orientation_error_rad = std::atan2(s, z.dot(zt));
    ev.error.tail<3>() = s > 1e-15 ? Eigen::Vector3d(axis * (ev.orientation_error_rad / s)) : Eigen::Vector3d::Zero();
    const Eigen::Matrix3d across = Eigen::Matrix3d::Identity() - z * z.transpose();
    ev.jacobian.bottomRows<3>() = across * ev.jacobian.bottomRows<3>();
}

Evaluation evaluate(const Problem& p, const ChainVector& q) {
    Evaluation ev;
    const detail::Rigid pose = detail::walk(p.links, q, &ev.jacobian);
    const Eigen::Vector3d dp = p.target.translation() - pose.p;
    ev.position_error_mm = dp.norm();
    ev.error.head<3>() = p.position_weight * dp;
    ev.jacobian.topRows<3>() *= p.position_weight;
    if (p.task == IkTask::pose) {
        const Eigen::Vector3d dr = rotation_error(pose.r, p.target.linear());
        ev.orientation_error_rad = dr.norm();
        ev.error.tail<3>() = dr;
    } else if (p.task == IkTask::position_approach) {
        approach_error(pose.r, p.target.linear(), ev);
    } else {
        ev.jacobian.bottomRows<3>().setZero();
    }
    ev.cost = 0.5 * ev.error.squaredNorm();
    return ev;
}

bool meets(const Evaluation& ev, const NumericIkOptions& o) {
    return ev.position_error_mm <= o.position_tolerance_mm &&
           (o.task == IkTask::position || ev.orientation_error_rad <= o.orientation_tolerance_rad);
}

void clamp_into_limits(const Problem& p, ChainVector& q) {
    for (int i = 0; i < p.n; ++i) q[i] = std::clamp(q[i], p.lo[i], p.hi[i]);
}

// A minimal standard LCG: seeding it costs nothing (a Mersenne twister's 624-word seeding took
// 15 % of a solve), and restarts need spread, not statistical quality.
ChainVector random_inside_limits(const Problem& p, std::minstd_rand& rng) {
    ChainVector q(p.n);
    for (int i = 0; i < p.n; ++i) q[i] = std::uniform_real_distribution<double>(p.lo[i], p.hi[i])(rng);
    return q;
}

// Solves a x = b in place for the symmetric positive definite top-left n x n of `a` (Cholesky,
// lower triangle): for n <= 8 the plain loops beat Eigen's dynamic-size LDLT, which took 16 % of a
// solve. False when `a` is not positive definite (then b is garbage).
bool cholesky_solve(Normal& a, ChainVector& b, int n) {
    for (int j = 0; j < n; ++j) {
        double d = a(j, j);
        for (int k = 0; k < j; ++k) d -= a(j, k) * a(j, k);
        if (!(d > 0)) return false;
        d = std::sqrt(d);
        a(j, j) = d;
        for (int i = j + 1; i < n; ++i) {
            double s = a(i, j);
            for (int k = 0; k < j; ++k) s -= a(i, k) * a(j, k);
            a(i, j) = s / d;
        }
    }
    for (int i = 0; i < n; ++i) {
        double s = b[i];
        for (int k = 0; k < i; ++k) s -= a(i, k) * b[k];
        b[i] = s / a(i, i);
    }
    for (int i = n - 1; i >= 0; --i) {
        double s = b[i];
        for (int k = i + 1; k < n; ++k) s -= a(k, i) * b[k];
        b[i] = s / a(i, i);
    }
    return true;
}

// The damped step (JᵀJ + λ I) δ = Jᵀe, or false when it cannot be solved.
bool damped_step(const Evaluation& ev, double mu, int n, ChainVector& step) {
    Normal normal;
    normal.topLeftCorner(n, n).noalias() = ev.jacobian.transpose() * ev.jacobian;
    step = ev.jacobian.transpose() * ev.error;
    const double lambda = mu * (ev.cost + kDampingFloor);
    for (int i = 0; i < n; ++i) normal(i, i) += lambda;
    return cholesky_solve(normal, step, n);
}

// One damped least-squares descent from `q` (in place). Returns its last evaluation.
Evaluation descend(const Problem& p, ChainVector& q, const NumericIkOptions& o, int& iterations) {
    Evaluation ev = evaluate(p, q);
    double mu = kMuStart, window_cost = ev.cost;
    ChainVector step;
    for (int it = 0; it < o.max_iterations && !meets(ev, o); ++it) {
        ++iterations;
        if (!damped_step(ev, mu, p.n, step)) {
            mu *= kMuUp;
            continue;
        }
        ChainVector tried = q + step;
        clamp_into_limits(p, tried);
        const Evaluation next = evaluate(p, tried);
        if (next.cost < ev.cost) {
            q = tried;
            ev = next;
            mu = std::max(mu * kMuDown, 1e-9);
        } else if ((mu *= kMuUp) > kMuGiveUp) {
            break;  // no descent direction left within the limits
        }
        if ((it + 1) % kStallWindow == 0) {
            if (ev.cost > kStallRatio * window_cost) break;
            window_cost = ev.cost;
        }
    }
    return ev;
}

Problem problem_of(const SerialChain& chain, const Eigen::Isometry3d& target, IkTask task) {
    Problem p;
    p.links = detail::dh_links(chain);
    p.target = target;
    p.task = task;
    p.position_weight = kPositionWeightPerReach / std::max(chain_reach_mm(chain), 1e-9);
    p.n = static_cast<int>(chain.joints.size());
    for (int i = 0; i < p.n; ++i) {
        p.lo[i] = chain.joints[static_cast<size_t>(i)].min;
        p.hi[i] = chain.joints[static_cast<size_t>(i)].max;
    }
    return p;
}

}  // namespace

std::string_view to_string(NumericIkStatus s) {
    switch (s) {
        case NumericIkStatus::ok: return "ok";
        case NumericIkStatus::out_of_reach: return "out of reach";
        case NumericIkStatus::no_convergence: return "no convergence";
    }
    return "?";
}

double chain_reach_mm(const SerialChain& chain) {
    double reach = chain.tool.translation().norm();
    for (const ChainJoint& j : chain.joints) {
        reach += std::abs(j.dh.a) + std::abs(j.dh.d);
        if (j.type == JointType::prismatic) reach += std::max(std::abs(j.min), std::abs(j.max));
    }
    return reach;
}

NumericIkResult numeric_ik(const SerialChain& chain, const Eigen::Isometry3d& target,
                           const ChainVector& seed, const NumericIkOptions& options) {
    using Clock = std::chrono::steady_clock;
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double, std::milli>(options.timeout_ms));
    // The problem holds at most kMaxChainJoints joints (fixed arrays): a longer or broken chain is
    // the caller's bug, refused before it is read.
    if (const auto why = chain_problem(chain)) throw std::invalid_argument("numeric_ik: " + *why);
    if (seed.size() != static_cast<Eigen::Index>(chain.joints.size()))
        throw std::invalid_argument(fmt::format("numeric_ik: {} seed values for {} joints", seed.size(), chain.joints.size()));
    const Problem p = problem_of(chain, target, options.task);
    NumericIkResult result;
    const double distance = (target.translation() - chain.base.translation()).norm();
    const double reach = chain_reach_mm(chain);
    if (distance > reach) {
        result.status = NumericIkStatus::out_of_reach;
        result.q = seed;
        clamp_into_limits(p, result.q);
        result.message = fmt::format("{:.1f} mm from the base, the arm reaches at most {:.1f} mm", distance, reach);
        return result;
    }
    std::minstd_rand rng(options.seed);
    ChainVector q = seed;
    clamp_into_limits(p, q);
    Evaluation best;
    best.cost = INFINITY;
    for (int attempt = 0;; ++attempt) {
        const Evaluation ev = descend(p, q, options, result.iterations);
        // An answer wins over any earlier descent, even one of lower cost: the cost weighs
        // position against orientation, the tolerances hold each on its own.
        const bool answer = meets(ev, options);
        if (answer || ev.cost < best.cost) {
            best = ev;
            result.q = q;
        }
        if (answer) {
            result.status = NumericIkStatus::ok;
            break;
        }
        if (Clock::now() >= deadline || (options.max_restarts >= 0 && attempt >= options.max_restarts)) break;
        q = random_inside_limits(p, rng);
        result.restarts = attempt + 1;
    }
    result.position_error_mm = best.position_error_mm;
    result.orientation_error_rad = best.orientation_error_rad;
    if (result.status != NumericIkStatus::ok)
        result.message = fmt::format("no joint values within the limits found in {} restarts (budget {} ms): the "
                                     "best is {:.3f} mm and {:.3f} deg away",
                                     result.restarts, options.timeout_ms, best.position_error_mm,
                                     rad_to_deg(best.orientation_error_rad));
    return result;
}

}  // namespace arm
