// Part `transport`: real ports and the bus master above them.
//
// What it is: the port interface with its backends, libserialport for serial devices and
// termios for pseudo terminals (port.hpp, fd_io.hpp), and the request/reply master with its
// retries and timeouts (bus_master.hpp), the pacing of timed packets (timed_pacer.hpp), finding
// the servos on a line (scan.hpp) and the USB adapter's latency timer (latency_timer.hpp).
//
// What it may include: base, model, protocol, registry, and the system's port headers. It does not know
// the simulator: connect/open_port.hpp opens a port by name, simulated or real.
#pragma once

#include "arm/transport/bus_master.hpp"
#include "arm/transport/fd_io.hpp"
#include "arm/transport/latency_timer.hpp"
#include "arm/transport/port.hpp"
#include "arm/transport/scan.hpp"
#include "arm/transport/timed_pacer.hpp"
