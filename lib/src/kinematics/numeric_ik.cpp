#include "arm/kinematics/numeric_ik.hpp"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <chrono>
#include <cmath>
#include <random>

namespace arm {

namespace {

// Position errors are weighted into metres so that the task's two tolerances, 1e-5 m and
// 1e-4 rad, weigh alike in the least-squares cost.
constexpr double kPositionWeight = 1e-3;  // [1/mm]

using Residual = Eigen::Matrix<double, 6, 1>;
using Normal = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxChainJoints, kMaxChainJoints>;

struct Evaluation {
    Residual error = Residual::Zero();  // weighted, 6 rows (unused rows zero)
    ChainJacobian jacobian;             // weighted to match
    double position_error_mm = 0;
    double orientation_error_rad = 0;
    double cost = 0;                    // ½|error|²
};

// The rotation vector taking `from` to `to` (both rotations in the world frame): axis x angle.
Eigen::Vector3d rotation_error(const Eigen::Matrix3d& from, const Eigen::Matrix3d& to) {
    const Eigen::AngleAxisd aa(to * from.transpose());
    return aa.axis() * aa.angle();
}

Evaluation evaluate(const SerialChain& chain, const Eigen::Isometry3d& target, const ChainVector& q,
                    IkTask task) {
    Evaluation ev;
    Eigen::Isometry3d pose;
    ev.jacobian = chain_jacobian(chain, q, &pose);
    const Eigen::Vector3d dp = target.translation() - pose.translation();
    ev.position_error_mm = dp.norm();
    ev.error.head<3>() = kPositionWeight * dp;
    ev.jacobian.topRows<3>() *= kPositionWeight;
    if (task == IkTask::pose) {
        const Eigen::Vector3d dr = rotation_error(pose.linear(), target.linear());
        ev.orientation_error_rad = dr.norm();
        ev.error.tail<3>() = dr;
    } else if (task == IkTask::position_approach) {
        // The approach axis only: the rotation about the tool's z axis is left free, so its
        // component is projected out of both the error and the angular rows.
        const Eigen::Vector3d z = pose.linear().col(2), zt = target.linear().col(2);
        const Eigen::Vector3d axis = z.cross(zt);
        ev.orientation_error_rad = std::atan2(axis.norm(), z.dot(zt));
        const double s = axis.norm();
        ev.error.tail<3>() = s > 1e-15 ? Eigen::Vector3d(axis * (ev.orientation_error_rad / s)) : Eigen::Vector3d::Zero();
        const Eigen::Matrix3d across = Eigen::Matrix3d::Identity() - z * z.transpose();
        ev.jacobian.bottomRows<3>() = across * ev.jacobian.bottomRows<3>();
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

void clamp_into_limits(const SerialChain& chain, ChainVector& q) {
    for (Eigen::Index i = 0; i < q.size(); ++i) {
        const ChainJoint& j = chain.joints[static_cast<size_t>(i)];
        q[i] = std::clamp(q[i], j.min, j.max);
    }
}

ChainVector random_inside_limits(const SerialChain& chain, std::mt19937& rng) {
    ChainVector q(static_cast<Eigen::Index>(chain.joints.size()));
    for (size_t i = 0; i < chain.joints.size(); ++i) {
        std::uniform_real_distribution<double> u(chain.joints[i].min, chain.joints[i].max);
        q[static_cast<Eigen::Index>(i)] = u(rng);
    }
    return q;
}

// One damped least-squares descent from `q` (in place). Returns its last evaluation.
Evaluation descend(const SerialChain& chain, const Eigen::Isometry3d& target, ChainVector& q,
                   const NumericIkOptions& o, int& iterations) {
    Evaluation ev = evaluate(chain, target, q, o.task);
    double damping = 1e-3;  // relative to the diagonal of JᵀJ (Marquardt's scaling)
    const auto n = q.size();
    for (int it = 0; it < o.max_iterations && !meets(ev, o); ++it) {
        ++iterations;
        const Normal normal = ev.jacobian.transpose() * ev.jacobian;
        const ChainVector gradient = ev.jacobian.transpose() * ev.error;
        Normal damped = normal;
        for (Eigen::Index i = 0; i < n; ++i) damped(i, i) += damping * normal(i, i) + 1e-12;
        ChainVector step = damped.ldlt().solve(gradient);
        ChainVector tried = q + step;
        clamp_into_limits(chain, tried);
        const Evaluation next = evaluate(chain, target, tried, o.task);
        if (next.cost < ev.cost) {
            q = tried;
            const bool stalled = ev.cost - next.cost < 1e-14 * ev.cost;
            ev = next;
            damping = std::max(damping * 0.3, 1e-9);
            if (stalled) break;
        } else {
            damping *= 5;
            if (damping > 1e8) break;  // no descent direction left within the limits
        }
    }
    return ev;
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
    NumericIkResult result;
    const double distance = (target.translation() - chain.base.translation()).norm();
    const double reach = chain_reach_mm(chain);
    if (distance > reach) {
        result.status = NumericIkStatus::out_of_reach;
        result.q = seed;
        clamp_into_limits(chain, result.q);
        result.message = fmt::format("{:.1f} mm from the base, the arm reaches at most {:.1f} mm", distance, reach);
        return result;
    }
    std::mt19937 rng(options.seed);
    ChainVector q = seed;
    clamp_into_limits(chain, q);
    Evaluation best;
    best.cost = INFINITY;
    for (int attempt = 0;; ++attempt) {
        const Evaluation ev = descend(chain, target, q, options, result.iterations);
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
        q = random_inside_limits(chain, rng);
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
