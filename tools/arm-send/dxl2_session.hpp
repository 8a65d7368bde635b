// arm-send without an arm, on Protocol 2.0 servos (--protocol dxl2): each packet checked against
// its servo's registry model (arm/protocol/request_checks_dxl2.hpp), sent through the bus master
// (every 2.0 reply shape, retries, status return levels), and printed as arm-packet-decode
// prints it; --read-back reads every addressed servo's present position.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <set>
#include <span>
#include <string>

#include "arm/base/latency_stats.hpp"
#include "arm/protocol/framer.hpp"
#include "arm/protocol/packet_text.hpp"
#include "arm/protocol/request_checks_dxl2.hpp"
#include "arm/protocol/timed_stream.hpp"
#include "arm/transport/bus_master.hpp"
#include "arm/transport/present_position.hpp"
#include "arm/transport/timed_pacer.hpp"
#include "cli.hpp"

namespace armsend {

struct Dxl2Options {
    bool json = false, quiet = false, keep_going = false, unsafe = false;
    int retries = 2;
    double latency_ms = 20;  //!< margin for the OS and the adapter [ms]
    double settle_timeout_s = 30;  //!< --read-back: the longest wait for the servos to stop [s]
    bool echo = false;
    //! A Protocol 2.0 arm model (--model): packets are also held to its joint and gripper limits
    //! (targets_of_packet), printed with their joint targets, and may be timed (t=MS).
    const arm::Model* model = nullptr;
    std::function<bool()> stopped;  //!< ends a wait for a timed packet's time early (a signal)
    //! --clock monotonic: a timed packet's t= is a CLOCK_MONOTONIC time [ms] (the leader's read),
    //! not a time from the first timed packet; the latency to each write is measured.
    bool monotonic_clock = false;
};

class Dxl2Session {
public:
    //! `servos`: each id's model (the checks and the bus master's status return levels);
    //! `printer_servo`: the model whose table names registers in the printed packets;
    //! `transport` nullptr: a dry run.
    Dxl2Session(const Dxl2Options& opt, arm::dxl2check::ServoMap servos, const arm::registry::ServoModel* printer_servo,
                arm::Transport* transport, std::string port);

    //! One packet, with its time when it starts a timed line (an arm model's stream only);
    //! returns the exit status it calls for (0 = go on).
    int packet(std::span<const std::uint8_t> bytes, std::optional<double> t_ms = std::nullopt);
    //! Why a timed stream cannot be sent here ("" when it can: with an arm model).
    std::string timed_refusal() const;
    //! Bytes that hold no 2.0 packet.
    int junk(const arm::stream::Event& ev);
    //! --read-back: every addressed servo's present_position, raw and in degrees.
    int read_back();
    //! A read-back READ that gave no reading: says why, returns its exit status.
    int read_failure(int id, const arm::PositionReading& p);
    //! --torque-off-on-exit: Torque Enable 0 on every servo addressed.
    void torque_off();
    //! After a run that retried or rejected a reply: what the bus met.
    void summary();
    //! --keep-going: what became of the packets.
    void keep_going_summary() const;
    int first_failure() const { return first_failure_; }
    long count() const { return count_; }

private:
    std::string describe(std::span<const std::uint8_t> b, arm::text::Direction d, bool json);
    void print_request(std::span<const std::uint8_t> bytes);
    void print_transaction(std::span<const std::uint8_t> bytes, const arm::TransactionResult& r);
    std::string status_text(const arm::TransactionResult& r) const;
    int dry_run(std::span<const std::uint8_t> bytes);
    //! Waits for a timed packet's time (from the first timed packet, or --clock monotonic's);
    //! false when a signal stopped the wait.
    bool wait_for_time(double t_ms);
    std::string arm_refusal(std::span<const std::uint8_t> bytes, bool& joint_packet) const;
    int failed(int status);
    int bad(const std::string& message);
    void error(const std::string& message) const;
    int flush();

    Dxl2Options opt_;
    arm::dxl2check::ServoMap servos_;
    const arm::registry::ServoModel* printer_servo_;
    std::string port_;
    std::optional<arm::BusMaster> master_;
    arm::text::Printer text_printer_, json_printer_;
    armcli::Output out_;
    std::set<int> addressed_;
    arm::motion::TimedStream timed_;
    std::optional<arm::TimedPacer> pacer_;
    arm::LatencyStats latency_;  //!< --clock monotonic: from each timed packet's t= to its write
    long count_ = 0, rejected_ = 0, sent_ = 0, no_reply_ = 0, error_replies_ = 0;
    int first_failure_ = 0;
};

//! The line rate of a servo model as it leaves the factory: its baud_rate register's default
//! [bit/s], or 0 when the model gives none.
int initial_baud(const arm::registry::ServoModel& model);

}  // namespace armsend
