// Why numeric IK (numeric_ik.hpp) found no answer within the joint limits: a second solve with
// the limits widened (every revolute joint a whole turn, every prismatic joint the chain's reach
// further each way) tells a target the limits forbid from one the arm cannot meet at all. What
// arm-ik reports for a failed record of a model without a closed form.
#pragma once

#include "arm/kinematics/numeric_ik.hpp"

namespace arm {

struct LimitVerdict {
    enum class Kind {
        unreachable,  //!< no answer even without the limits
        inside,       //!< an answer within the limits after all (a revolute joint a turn away): q
        outside,      //!< answers only outside the limits: `joint` (0-based) would be `value`
    };
    Kind kind = Kind::unreachable;
    ChainVector q;     //!< the widened solve's answer (for inside: within the limits)
    int joint = -1;
    double value = 0;  //!< [rad or mm]
};

//! The chain with its limits widened: revolute joints cover at least (-π, π], prismatic joints
//! chain_reach_mm(chain) more each way.
SerialChain chain_without_limits(const SerialChain& chain);

//! numeric_ik on chain_without_limits(chain), its answer's revolute joints turned by whole turns
//! into the limits where that puts them inside.
LimitVerdict numeric_ik_limit_verdict(const SerialChain& chain, const Eigen::Isometry3d& target,
                                      const ChainVector& seed, const NumericIkOptions& options);

}  // namespace arm
