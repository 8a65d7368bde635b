// In-process simulator backend (--port sim): the model's simulated bus on a simulated clock.
// Writing puts the bytes on the simulated line; reading runs the bus forward to the first byte
// that reaches the host (or to the timeout), so waiting costs no wall time and the round-trip
// times it reports are those of the wire: bytes at the baud rate plus the servos' return delays.
#include <fmt/format.h>

#include <algorithm>

#include "arm/sim/model_bus.hpp"
#include "arm/simhost/sim_port.hpp"
#include "arm/transport/port.hpp"

namespace arm {
namespace {

class SimTransport final : public Transport {
public:
    // `owned` is the bus when the transport owns it (null when the caller keeps it).
    SimTransport(std::unique_ptr<sim::Bus> owned, sim::Bus& bus, std::string name, int baud)
        : owned_(std::move(owned)), bus_(&bus), name_(std::move(name)), baud_(baud) {}

    IoResult write(std::span<const std::uint8_t> bytes) override {
        bus_->host_send(bytes, now_);
        return {IoStatus::ok, bytes.size(), {}};
    }
    IoResult read(std::span<std::uint8_t> buf, Nanos timeout_ns) override {
        if (!carry_.empty()) {
            const size_t n = std::min(carry_.size(), buf.size());
            std::copy_n(carry_.begin(), n, buf.begin());
            carry_.erase(carry_.begin(), carry_.begin() + static_cast<long>(n));
            return {IoStatus::ok, n, {}};
        }
        const Nanos deadline = now_ + std::max<Nanos>(timeout_ns, 0);
        // Step event by event until a byte is on its way to the host or the deadline passes.
        while (bus_->next_host_rx() > now_) {
            const Nanos next = std::min(bus_->next_event(), bus_->next_host_rx());
            if (next > deadline) {
                now_ = deadline;
                bus_->run_until(now_);
                break;
            }
            now_ = std::max(now_, next);
            bus_->run_until(now_);
        }
        pending_.clear();
        bus_->take_host_rx(now_, pending_);
        if (pending_.empty()) return {IoStatus::timeout, 0, {}};
        const size_t n = std::min(pending_.size(), buf.size());
        std::copy_n(pending_.begin(), n, buf.begin());
        // Bytes beyond the caller's buffer stay for the next read.
        carry_.insert(carry_.end(), pending_.begin() + static_cast<long>(n), pending_.end());
        return {IoStatus::ok, n, {}};
    }
    IoResult discard_input() override {
        bus_->run_until(now_);
        pending_.clear();
        bus_->take_host_rx(now_, pending_);
        carry_.clear();
        return {};
    }
    Nanos now() const override { return now_; }
    void pause(Nanos ns) override {
        now_ += std::max<Nanos>(ns, 0);
        bus_->run_until(now_);
    }
    const std::string& name() const override { return name_; }
    int baud() const override { return baud_; }

private:
    std::unique_ptr<sim::Bus> owned_;
    sim::Bus* bus_;
    std::string name_;
    int baud_;
    Nanos now_ = 0;
    std::vector<std::uint8_t> pending_, carry_;
};

// The simulated line of an in-process port: timed (waits cost simulated time, not wall time).
sim::BusOptions line_options(int baud, const SimPortOptions& o) {
    sim::BusOptions opt;
    opt.baud = baud;
    opt.timed = true;
    opt.echo = o.echo;
    opt.faults.seed = o.seed;
    opt.faults.drop = o.drop;
    opt.faults.corrupt = o.corrupt;
    opt.faults.delay_ns = static_cast<Nanos>(o.delay_ms * 1e6);
    opt.faults.dead = o.dead;
    return opt;
}

}  // namespace

OpenResult open_sim(const Model& model, int baud, const SimPortOptions& o) {
    OpenResult r;
    const sim::BusOptions opt = line_options(baud > 0 ? baud : model.serial.baud, o);
    std::string error;
    auto bus = sim::make_model_bus(model, opt, error);
    if (!bus) {
        r.error = fmt::format("sim:{}: {}", model.name, error);
        return r;
    }
    sim::Bus& line = *bus;
    r.transport = std::make_unique<SimTransport>(std::move(bus), line, "sim:" + model.name, opt.baud);
    return r;
}

OpenResult open_sim_servos(const std::vector<sim::ServoGroup>& groups, int baud, const SimPortOptions& o) {
    OpenResult r;
    const sim::BusOptions opt = line_options(baud, o);
    auto bus = sim::make_servo_bus(groups, opt);
    sim::Bus& line = *bus;
    r.transport = std::make_unique<SimTransport>(std::move(bus), line, "sim", opt.baud);
    return r;
}

std::unique_ptr<Transport> sim_transport(sim::Bus& bus, std::string name) {
    return std::make_unique<SimTransport>(nullptr, bus, std::move(name), bus.options().baud);
}

}  // namespace arm
