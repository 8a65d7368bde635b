// The simulated line: devices on one half-duplex serial link, bytes timed at the baud rate,
// faults injected on demand.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "arm/sim/device.hpp"

namespace arm::sim {

//! Faults on demand, reproducible: the same seed gives the same faults for the same traffic.
struct Faults {
    std::uint32_t seed = 1;
    double drop = 0;       //!< probability that a reply never reaches the line
    double corrupt = 0;    //!< probability that one bit of a reply is flipped
    Nanos delay_ns = 0;    //!< extra delay before every reply [ns]
    std::vector<int> dead; //!< device ids that never transmit (they still listen)
};

//! How the line behaves.
struct BusOptions {
    int baud = 1000000;   //!< [bit/s]; 8N1 → a byte takes 10 bit times
    //! True: bytes take their wire time and servos wait their return delay (the in-process
    //! simulator, and arm-bus-sim --pace). False: bytes move instantly and replies come at once
    //! (arm-bus-sim without --pace: as fast as the pty allows).
    bool timed = true;
    bool echo = false;    //!< the host's own bytes come back to it (an echoing RS-485 adapter)
    Faults faults;
};

//! Counters of what happened on the bus (for tests and arm-bus-sim's exit summary).
struct BusStats {
    long host_bytes = 0;     //!< bytes the host sent
    long device_bytes = 0;   //!< bytes devices put on the line
    long replies = 0;        //!< transmissions that reached the line
    long dropped = 0;        //!< replies lost by --drop or a dead id
    long corrupted = 0;      //!< replies with a bit flipped
    long collisions = 0;     //!< times two or more devices started transmitting at once
};

//! Whether a UART at `device_bps` reads bytes sent at `line_bps` (both [bit/s]): within
//! dxl::units::baud_tolerance of each other (e-manual: less than 3 % does not affect the UART);
//! a device rate of 0 reads every rate.
bool rates_match(int device_bps, int line_bps);

//! A half-duplex line with devices on it. Bytes from the host and from devices are scheduled
//! back to back on the line (start = max(ready, line free)) and delivered when their stop bit
//! ends; every byte reaches every device except its sender, and device bytes reach the host.
class Bus {
public:
    explicit Bus(BusOptions options);
    ~Bus();
    Bus(const Bus&) = delete;
    Bus& operator=(const Bus&) = delete;

    void add_device(std::unique_ptr<Device> device);
    //! The host sends bytes at time t (they queue behind whatever is on the line).
    void host_send(std::span<const std::uint8_t> bytes, Nanos t);
    //! The line rate the host sends at from now on [bit/s] (arm-bus-sim: the rate the client set
    //! on the pty); options().baud until set. Devices whose rate does not match do not hear it.
    void set_host_rate(int bps) { host_rate_ = bps; }
    int host_rate() const { return host_rate_; }
    //! Simulates every event up to and including time t.
    void run_until(Nanos t);
    //! Time of the next pending event (a byte delivery or a device event), kNever if none.
    Nanos next_event() const;
    //! Arrival time at the host of the first byte not yet taken, kNever if none.
    Nanos next_host_rx() const;
    //! Arrival time at the host of the last byte of the first transmission (a reply, or the
    //! echo of one host write) not yet taken in full, kNever if none: the earliest moment the
    //! whole of it may be handed to the host, never before its last stop bit ends.
    Nanos next_host_burst_end() const;
    //! Moves the bytes that have arrived at the host by t into `out` (appends). Returns count.
    size_t take_host_rx(Nanos t, std::vector<std::uint8_t>& out);
    //! Wire time of one byte [ns] (0 when not timed).
    Nanos byte_time() const { return byte_ns_; }
    Nanos now() const { return now_; }
    const BusOptions& options() const { return options_; }
    const BusStats& stats() const { return stats_; }
    size_t device_count() const { return devices_.size(); }
    Device& device(size_t i) { return *devices_[i]; }

private:
    //! The devices that sent a transmission (more than one when they collided); none = the host.
    using Senders = std::shared_ptr<const std::vector<size_t>>;
    struct LineByte {
        std::uint8_t byte;
        Nanos end;        //!< stop bit ends
        Senders senders;  //!< nullptr for the host; they do not hear their own bytes
        int rate;         //!< the rate it was sent at [bit/s]
    };
    struct Ready {  //!< a transmission a device starts now
        size_t device;
        std::vector<std::uint8_t> burst;
    };
    struct HostByte {
        std::uint8_t byte;
        Nanos arrival;
        bool ends_burst;  //!< the last byte of its transmission
    };
    void schedule(std::span<const std::uint8_t> bytes, Nanos ready, Senders senders, int rate);
    void poll_devices();
    void transmit(std::vector<Ready>& ready);
    void deliver_line_byte();
    int device_rate(size_t index) const;
    std::vector<std::uint8_t> apply_faults(size_t device_index, std::vector<std::uint8_t> burst);

    BusOptions options_;
    Nanos byte_ns_ = 0;
    Nanos now_ = 0;
    Nanos line_free_ = 0;
    int host_rate_ = 0;
    std::vector<std::unique_ptr<Device>> devices_;
    std::vector<Nanos> held_until_;               //!< --delay-ms: a device's reply held back
    std::vector<std::vector<std::uint8_t>> held_; //!< the held reply
    std::deque<LineByte> line_;
    std::deque<HostByte> host_rx_;
    std::mt19937 rng_;
    BusStats stats_;
};

}  // namespace arm::sim
