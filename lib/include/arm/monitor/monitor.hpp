// Part `monitor`: watching the servos on a line (what arm-monitor shows and arm-record records).
//
// What it is: which registers show each servo's state, taken from its registry model
// (watch_plan.hpp), one READ of them per servo and its decoding (sample.hpp), and the views of
// the samples: a table of 80 columns for a terminal, plain key=value lines, CSV and JSON Lines
// (view.hpp). What arm-record takes: every joint's present position in the fewest
// transactions (position_reader.hpp), the joints of an arm or of registry servos
// (joint_source.hpp), samples at a rate with the missed ones kept (recorder.hpp, time_runs.hpp) and what went wrong
// by kind (problem_log.hpp),
// and --teach's torque off and back on where the arm is, its goal clamped into the servo's
// limits (torque.hpp, goal_range.hpp). The pace of the samples,
// missed ones counted, is arm/base/rate_schedule.hpp.
//
// What it may include: base, model, protocol, registry, transport (the bus master over a
// Transport); no port or terminal header: the tool owns the terminal.
#pragma once

#include "arm/monitor/goal_range.hpp"
#include "arm/monitor/joint_source.hpp"
#include "arm/monitor/position_reader.hpp"
#include "arm/monitor/problem_log.hpp"
#include "arm/monitor/recorder.hpp"
#include "arm/monitor/sample.hpp"
#include "arm/monitor/time_runs.hpp"
#include "arm/monitor/torque.hpp"
#include "arm/monitor/view.hpp"
#include "arm/monitor/watcher.hpp"
#include "arm/monitor/watch_plan.hpp"
