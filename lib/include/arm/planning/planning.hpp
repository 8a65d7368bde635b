// Part `planning`: motion planned from goals.
//
// What it is: the grasp planner, from a camera target to a checked sequence of moves
// (grasp.hpp), timed joint trajectories within speed and acceleration limits (trajectory.hpp),
// and recorded motions replayed with their timing within those limits (timed_path.hpp). What
// it may include: base, model, kinematics; it does no I/O.
#pragma once

#include "arm/planning/grasp.hpp"
#include "arm/planning/timed_path.hpp"
#include "arm/planning/trajectory.hpp"
