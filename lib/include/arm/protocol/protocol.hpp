// Part `protocol`: the wire formats, as pure functions over bytes and text.
//
// What it is: Dynamixel Protocol 1.0 (dxl.hpp) and 2.0 (dxl2.hpp), the RX-64 control table
// (control_table.hpp), the DC joint-controller protocol (dc.hpp), the framer that finds packets
// in a byte stream (framer.hpp), the motion-command records and their encoding into packets
// (command.hpp), packets printed as text (packet_text.hpp), capture formats read and written
// (capture.hpp, socat_log.hpp), and the rules of a timed packet stream (timed_stream.hpp).
//
// What it may include: base, model, records (the lexer). Codecs know no port and do no I/O: bytes in, bytes or text
// out, through buffers and callbacks.
#pragma once

#include "arm/protocol/capture.hpp"
#include "arm/protocol/command.hpp"
#include "arm/protocol/control_table.hpp"
#include "arm/protocol/dc.hpp"
#include "arm/protocol/dxl.hpp"
#include "arm/protocol/dxl2.hpp"
#include "arm/protocol/framer.hpp"
#include "arm/protocol/packet_text.hpp"
#include "arm/protocol/socat_log.hpp"
#include "arm/protocol/timed_stream.hpp"
