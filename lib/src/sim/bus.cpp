// The simulated half-duplex line (sim.hpp, Bus) and its fault injection.
#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>

#include "arm/protocol/control_table.hpp"
#include "arm/sim/bus.hpp"
#include "arm/sim/collision.hpp"

namespace arm::sim {

bool rates_match(int device_bps, int line_bps) {
    if (device_bps <= 0) return true;
    return std::abs(line_bps - device_bps) <= dxl::units::baud_tolerance * device_bps;
}

Bus::Bus(BusOptions options)
    : options_(std::move(options)), host_rate_(options_.baud), rng_(options_.faults.seed) {
    // 8N1: start bit, 8 data bits, stop bit.
    byte_ns_ = options_.timed && options_.baud > 0 ? (10'000'000'000LL + options_.baud / 2) / options_.baud : 0;
}

Bus::~Bus() = default;

void Bus::add_device(std::unique_ptr<Device> device) {
    device->advance_to(now_);
    devices_.push_back(std::move(device));
    held_until_.push_back(kNever);
    held_.emplace_back();
}

void Bus::schedule(std::span<const std::uint8_t> bytes, Nanos ready, Senders senders, int rate) {
    Nanos start = std::max(ready, line_free_);
    for (size_t i = 0; i < bytes.size(); ++i) {
        const Nanos end = start + byte_ns_;
        line_.push_back({bytes[i], end, senders, rate});
        // Device bytes reach the host; so do the host's own when the adapter echoes.
        if (senders || options_.echo) host_rx_.push_back({bytes[i], end, i + 1 == bytes.size()});
        start = end;
    }
    line_free_ = start;
}

void Bus::host_send(std::span<const std::uint8_t> bytes, Nanos t) {
    stats_.host_bytes += static_cast<long>(bytes.size());
    schedule(bytes, std::max(t, now_), nullptr, host_rate_);
}

int Bus::device_rate(size_t index) const {
    const int r = devices_[index]->line_rate();
    return r > 0 ? r : options_.baud;
}

std::vector<std::uint8_t> Bus::apply_faults(size_t index, std::vector<std::uint8_t> burst) {
    const Faults& f = options_.faults;
    for (int id : devices_[index]->ids()) {
        if (std::find(f.dead.begin(), f.dead.end(), id) != f.dead.end()) {
            ++stats_.dropped;
            return {};
        }
    }
    // Draw both numbers for every reply, whatever the probabilities, so that a given seed
    // picks the same replies whichever faults are switched on.
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double drop_draw = u(rng_);
    const double corrupt_draw = u(rng_);
    const std::uint32_t where = rng_();
    if (drop_draw < f.drop) {
        ++stats_.dropped;
        return {};
    }
    if (corrupt_draw < f.corrupt && !burst.empty()) {
        // One bit of one byte: a single-bit error always breaks the additive checksum, so the
        // host must never accept the packet.
        const size_t byte = where % burst.size();
        burst[byte] ^= static_cast<std::uint8_t>(1u << ((where >> 16) % 8));
        ++stats_.corrupted;
    }
    return burst;
}

void Bus::poll_devices() {
    std::vector<Ready> ready;
    for (size_t i = 0; i < devices_.size(); ++i) {
        if (held_until_[i] != kNever && held_until_[i] <= now_) {
            ready.push_back({i, std::move(held_[i])});
            held_[i].clear();
            held_until_[i] = kNever;
        }
        std::vector<std::uint8_t> burst = devices_[i]->take_tx(now_);
        if (burst.empty()) continue;
        burst = apply_faults(i, std::move(burst));
        if (burst.empty()) continue;
        if (options_.faults.delay_ns > 0) {
            held_[i] = std::move(burst);
            held_until_[i] = now_ + options_.faults.delay_ns;
            continue;
        }
        ready.push_back({i, std::move(burst)});
    }
    transmit(ready);
}

// Transmissions that start at the same moment collide (two servos with one ID answering one
// request): the line carries what collide() makes of them, and none of their senders hears it.
// (One that becomes ready while another is on the line waits for the line: a simplification;
// replies to one request start together.)
void Bus::transmit(std::vector<Ready>& ready) {
    if (ready.empty()) return;
    auto senders = std::make_shared<std::vector<size_t>>();
    std::vector<std::vector<std::uint8_t>> bursts;
    for (Ready& r : ready) {
        senders->push_back(r.device);
        stats_.device_bytes += static_cast<long>(r.burst.size());
        ++stats_.replies;
        bursts.push_back(std::move(r.burst));
    }
    if (bursts.size() > 1) ++stats_.collisions;
    const std::vector<std::uint8_t> line = bursts.size() == 1 ? std::move(bursts.front()) : collide(bursts);
    schedule(line, now_, std::move(senders), device_rate(ready.front().device));
}

void Bus::deliver_line_byte() {
    const LineByte b = line_.front();
    line_.pop_front();
    for (size_t i = 0; i < devices_.size(); ++i) {
        if (b.senders && std::find(b.senders->begin(), b.senders->end(), i) != b.senders->end()) continue;
        // A UART at another rate frames the byte as noise: the device does not receive it.
        if (!rates_match(devices_[i]->line_rate(), b.rate)) continue;
        devices_[i]->on_byte(b.byte, b.end);
    }
}

Nanos Bus::next_event() const {
    Nanos e = line_.empty() ? kNever : line_.front().end;
    for (size_t i = 0; i < devices_.size(); ++i) {
        e = std::min(e, devices_[i]->next_event());
        e = std::min(e, held_until_[i]);
    }
    return e;
}

void Bus::run_until(Nanos t) {
    for (;;) {
        const Nanos e = next_event();
        if (e > t) break;
        now_ = std::max(now_, e);
        for (auto& d : devices_) d->advance_to(now_);
        // One byte, then the devices: one that a byte completes a request for starts its reply
        // before the next byte is heard, even when bytes take no time (untimed), so that two
        // requests in one write get their replies in order and servos answering one request
        // start together.
        if (!line_.empty() && line_.front().end <= now_) deliver_line_byte();
        poll_devices();
    }
    if (t > now_) {
        now_ = t;
        for (auto& d : devices_) d->advance_to(now_);
    }
}

Nanos Bus::next_host_rx() const { return host_rx_.empty() ? kNever : host_rx_.front().arrival; }

Nanos Bus::next_host_burst_end() const {
    for (const HostByte& b : host_rx_)
        if (b.ends_burst) return b.arrival;
    return kNever;  // none pending (every transmission's last byte is marked)
}

size_t Bus::take_host_rx(Nanos t, std::vector<std::uint8_t>& out) {
    size_t n = 0;
    while (!host_rx_.empty() && host_rx_.front().arrival <= t) {
        out.push_back(host_rx_.front().byte);
        host_rx_.pop_front();
        ++n;
    }
    return n;
}

}  // namespace arm::sim
