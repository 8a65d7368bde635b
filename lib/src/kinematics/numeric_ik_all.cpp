#include "arm/kinematics/numeric_ik_all.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

namespace arm {

namespace {

ChainVector random_start(const SerialChain& chain, std::minstd_rand& rng) {
    ChainVector q(static_cast<Eigen::Index>(chain.joints.size()));
    for (size_t i = 0; i < chain.joints.size(); ++i)
        q[static_cast<Eigen::Index>(i)] = std::uniform_real_distribution<double>(chain.joints[i].min, chain.joints[i].max)(rng);
    return q;
}

bool meets(const TaskError& e, const NumericIkOptions& o) {
    return e.position_mm <= o.position_tolerance_mm &&
           (o.task == IkTask::position || e.orientation_rad <= o.orientation_tolerance_rad);
}

void add_if_new(const SerialChain& chain, const ChainVector& q, std::vector<ChainVector>& found) {
    for (const ChainVector& f : found)
        if (same_solution(chain, f, q)) return;
    found.push_back(q);
}

}  // namespace

bool same_solution(const SerialChain& chain, const ChainVector& a, const ChainVector& b) {
    for (size_t i = 0; i < chain.joints.size(); ++i) {
        const auto k = static_cast<Eigen::Index>(i);
        const double tolerance = chain.joints[i].type == JointType::prismatic ? kDistinctJointMm : kDistinctJointRad;
        if (std::abs(a[k] - b[k]) > tolerance) return false;
    }
    return true;
}

TaskError task_error(const SerialChain& chain, const ChainVector& q, const Eigen::Isometry3d& target, IkTask task) {
    const Eigen::Isometry3d t = chain_fk(chain, q);
    TaskError e;
    e.position_mm = (t.translation() - target.translation()).norm();
    if (task == IkTask::pose) {
        e.orientation_rad = Eigen::AngleAxisd(t.linear().transpose() * target.linear()).angle();
    } else if (task == IkTask::position_approach) {
        const Eigen::Vector3d z = t.linear().col(2), zt = target.linear().col(2);
        e.orientation_rad = std::atan2(z.cross(zt).norm(), z.dot(zt));
    }
    return e;
}

std::vector<ChainVector> numeric_ik_all(const SerialChain& chain, const Eigen::Isometry3d& target,
                                        const ChainVector& seed, const NumericIkOptions& options) {
    using Clock = std::chrono::steady_clock;
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double, std::milli>(options.timeout_ms));
    // Each start is one descent (no restarts of its own): the restarts are this loop's.
    NumericIkOptions one = options;
    one.max_restarts = 0;
    std::minstd_rand rng(options.seed);
    std::vector<ChainVector> found;
    ChainVector start = seed;
    for (int attempt = 0;; ++attempt) {
        const NumericIkResult r = numeric_ik(chain, target, start, one);
        if (r.status == NumericIkStatus::out_of_reach) return {};
        // The solver's verdict is checked again by FK, independently of its error terms.
        if (r.status == NumericIkStatus::ok && meets(task_error(chain, r.q, target, options.task), options))
            add_if_new(chain, r.q, found);
        if (options.max_restarts >= 0 ? attempt >= options.max_restarts : Clock::now() >= deadline) break;
        start = random_start(chain, rng);
    }
    std::stable_sort(found.begin(), found.end(), [&](const ChainVector& a, const ChainVector& b) {
        return (a - seed).squaredNorm() < (b - seed).squaredNorm();
    });
    return found;
}

}  // namespace arm
