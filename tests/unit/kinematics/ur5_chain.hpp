// The UR5, the 6-DOF arm the chain and numeric-IK tests and bench/chain_ik_bench.cpp share: the
// built-in model "ur5" (lib/src/model/ur5.cpp, Universal Robots' published DH table, joint limits
// ±360°) as a chain, so that its numbers are written once.
#pragma once

#include "arm/kinematics/chain.hpp"
#include "arm/model/model.hpp"

namespace arm::test {

inline SerialChain ur5() { return chain_of_model(*builtin_model("ur5")); }

}  // namespace arm::test
