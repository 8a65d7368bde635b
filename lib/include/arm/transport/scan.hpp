// Finding the Dynamixel servos on a line: every baud rate asked for, both protocols. Protocol
// 2.0 servos answer one broadcast PING each (ROBOTIS e-manual, docs/en/dxl/protocol2.md: "all
// devices send their Status Packet"); Protocol 1.0 servos do not answer a broadcast, so every id
// is pinged, one PING a slot apart, the replies matched by id. The model comes from the registry by the model number.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "arm/base/time.hpp"
#include "arm/transport/port.hpp"

namespace arm::scan {

//! One servo found.
struct Found {
    int id = 0;
    int protocol = 1;       //!< 1 or 2
    int baud = 0;           //!< the line rate it answered at [bit/s]
    int model_number = 0;
    int firmware = -1;      //!< -1 when it could not be read
    std::string model;      //!< the registry's name, or "" for a model number it does not know
};

//! Nine rates from 9,600 to 4.5 Mbit/s: every rate of the X series' Baud Rate table, and 19,200,
//! which the 1.0 servos' tables add below 57,600 [bit/s].
inline constexpr int kDefaultRates[] = {9600, 19200, 57600, 115200, 1000000, 2000000, 3000000, 4000000, 4500000};

struct Options {
    std::vector<int> rates;  //!< [bit/s], in the order scanned
    bool protocol1 = true, protocol2 = true;
    //! The adapter echoes what is sent (some RS-485 adapters): a 1.0 PING's echo reads as a
    //! status with the input voltage error bit, so the echo of each PING is taken out first.
    bool echo = false;
    int first_id = 0, last_id = 252;
    //! How long replies may take to reach the host after their time on the wire: the adapter's
    //! and the host's latency [ns]. Waited once per sweep, and for each servo's model number.
    Nanos reply_margin = 20'000'000;
};

//! Opens the line at a rate (a fresh open per rate, since the transport has one baud rate).
using OpenAt = std::function<OpenResult(int baud)>;
//! A line of progress for the user ("57600 bit/s: protocol 2.0 ...").
using Progress = std::function<void(std::string_view)>;

//! The wait for a broadcast PING's replies at `baud` [ns]: 253 PING statuses back to back (the
//! most that can answer), the longest return delay, and the margin.
Nanos broadcast_window(int baud, Nanos margin);
//! The wait for one 1.0 PING's reply at `baud` [ns]: its request and reply on the wire, the
//! longest return delay, the margin.
Nanos ping_timeout(int baud, Nanos margin);

//! Scans every rate of `options`; returns what answered, by rate, protocol and id. A rate the
//! port cannot be opened at is skipped (said in `progress`); `error` is set when it could be
//! opened at none, or a write fails (the scan stops there).
std::vector<Found> scan(const OpenAt& open, const Options& options, const Progress& progress, std::string& error);

}  // namespace arm::scan
