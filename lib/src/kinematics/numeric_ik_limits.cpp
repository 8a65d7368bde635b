#include "arm/kinematics/numeric_ik_limits.hpp"

#include <algorithm>
#include <cmath>

namespace arm {

namespace {

// The representative of q (± whole turns) inside [lo, hi], or q when there is none.
double turned_into(double q, double lo, double hi) {
    constexpr double kTurn = 2 * kPi;
    const double k = std::ceil((lo - q) / kTurn);  // fewest turns up that reach lo
    const double turned = q + k * kTurn;
    return turned <= hi ? turned : q;
}

}  // namespace

SerialChain chain_without_limits(const SerialChain& chain) {
    SerialChain wide = chain;
    const double reach = chain_reach_mm(chain);
    for (ChainJoint& j : wide.joints) {
        if (j.type == JointType::revolute) {
            j.min = std::min(j.min, -kPi);
            j.max = std::max(j.max, kPi);
        } else {
            j.min -= reach;
            j.max += reach;
        }
    }
    return wide;
}

LimitVerdict numeric_ik_limit_verdict(const SerialChain& chain, const Eigen::Isometry3d& target,
                                      const ChainVector& seed, const NumericIkOptions& options) {
    const NumericIkResult r = numeric_ik(chain_without_limits(chain), target, seed, options);
    LimitVerdict v;
    if (r.status != NumericIkStatus::ok) return v;
    v.q = r.q;
    v.kind = LimitVerdict::Kind::inside;
    for (size_t i = 0; i < chain.joints.size(); ++i) {
        const ChainJoint& j = chain.joints[i];
        const auto k = static_cast<Eigen::Index>(i);
        if (j.type == JointType::revolute) v.q[k] = turned_into(v.q[k], j.min, j.max);
        if (v.kind == LimitVerdict::Kind::inside && (v.q[k] < j.min || v.q[k] > j.max)) {
            v.kind = LimitVerdict::Kind::outside;
            v.joint = static_cast<int>(i);
            v.value = r.q[k];
        }
    }
    return v;
}

}  // namespace arm
