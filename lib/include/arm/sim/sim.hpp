// Part `sim`: simulated devices on a simulated line.
//
// What it is: the half-duplex bus stepped in simulated time (bus.hpp; devices that transmit at
// once collide: collision.hpp), the device interface
// (device.hpp), the RX-64 servo (rx64.hpp), the Protocol 2.0 servo of any registry model
// (dxl2_servo.hpp) and a bus of registry servos (servo_bus.hpp), the DC joint controller running the firmware's
// portable core (model_bus.hpp builds either arm's bus), and the joint encoder with its counters
// (encoder.hpp) and its signals as a VCD (vcd.hpp, text only), a hand moving limp servos
// (hand.hpp), servos found by id (servo_lookup.hpp) and an arm's joint values read off them
// (joint_probe.hpp). The same bus runs inside arm-send
// (--port sim, on a simulated clock) and behind a pty in arm-bus-sim (part `simhost`, on the
// wall clock).
//
// What it may include: base, model, protocol, registry, and the firmware core (firmware/core). Devices know no port: no
// transport header, no system I/O header; serving them on a pty is `simhost`'s job.
#pragma once

#include "arm/sim/bus.hpp"
#include "arm/sim/collision.hpp"
#include "arm/sim/device.hpp"
#include "arm/sim/dxl2_servo.hpp"
#include "arm/sim/encoder.hpp"
#include "arm/sim/hand.hpp"
#include "arm/sim/joint_probe.hpp"
#include "arm/sim/model_bus.hpp"
#include "arm/sim/rx64.hpp"
#include "arm/sim/servo_bus.hpp"
#include "arm/sim/servo_lookup.hpp"
#include "arm/sim/vcd.hpp"
