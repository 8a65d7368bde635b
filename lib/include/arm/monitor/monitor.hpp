// Part `monitor`: watching the servos on a line (what arm-monitor shows).
//
// What it is: which registers show each servo's state, taken from its registry model
// (watch_plan.hpp), one READ of them per servo and its decoding (sample.hpp), and the views of
// the samples: a table of 80 columns for a terminal, plain key=value lines, CSV and JSON Lines
// (view.hpp). The pace of the samples, missed ones counted, is arm/base/rate_schedule.hpp.
//
// What it may include: base, model, protocol, registry, transport (the bus master over a
// Transport); no port or terminal header: the tool owns the terminal.
#pragma once

#include "arm/monitor/position_reader.hpp"
#include "arm/monitor/sample.hpp"
#include "arm/monitor/view.hpp"
#include "arm/monitor/watcher.hpp"
#include "arm/monitor/watch_plan.hpp"
