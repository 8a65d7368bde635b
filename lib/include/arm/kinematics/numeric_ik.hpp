// Numeric inverse kinematics for any serial chain (chain.hpp), within its joint limits:
// damped least squares (Levenberg-Marquardt) on the task the caller chooses (the full pose,
// the position and the approach axis, or the position alone), restarted from random joint
// values when a descent stalls, until the tolerance is met or the time budget is spent. What a
// mask leaves free is resolved toward the seed: every descent starts there, the first restart
// included, and a restart is drawn only when the seed's descent fails.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <string_view>

#include "arm/kinematics/chain.hpp"

namespace arm {

enum class IkTask : uint8_t {
    pose,              //!< position and orientation (6 conditions): arms of six joints or more
    position_approach, //!< position and the tool's z axis (5): 5-DOF arms
    position,          //!< position only (3)
};

struct NumericIkOptions {
    IkTask task = IkTask::pose;
    double position_tolerance_mm = 1e-2;     //!< |p - target| at most this [mm] (1e-5 m)
    double orientation_tolerance_rad = 1e-4; //!< rotation angle (or approach-axis angle) [rad]
    double timeout_ms = 5;                   //!< budget for one target, restarts included [ms]
    int max_iterations = 30;                 //!< per descent, before a restart
    //! Also stop after this many restarts (-1: the time budget alone). A count gives the same
    //! answers on any machine at any load (the tests count successes with it).
    int max_restarts = -1;
    std::uint32_t seed = 1;                  //!< of the restarts' random joint values
};

enum class NumericIkStatus {
    ok,
    out_of_reach,    //!< the target is farther from the first joint than the arm reaches
    no_convergence,  //!< the budget ran out; q is the best found (inside the limits)
};
std::string_view to_string(NumericIkStatus s);

struct NumericIkResult {
    NumericIkStatus status = NumericIkStatus::no_convergence;
    ChainVector q;                   //!< inside the joint limits
    double position_error_mm = 0;    //!< of q
    double orientation_error_rad = 0;
    int iterations = 0;              //!< over every descent
    int restarts = 0;
    std::string message;             //!< for status != ok: why, in mm and degrees
};

//! Joint values within the chain's limits whose tool frame meets `target` (world frame) in
//! `options.task`, starting from `seed` (clamped into the limits).
NumericIkResult numeric_ik(const SerialChain& chain, const Eigen::Isometry3d& target,
                           const ChainVector& seed, const NumericIkOptions& options = {});

//! An upper bound of the distance from the first joint's axis origin to the tool [mm]: the sum
//! of every link's lengths and the prismatic joints' largest travel, for the reach test.
double chain_reach_mm(const SerialChain& chain);

}  // namespace arm
