// A scripted in-memory transport for the bus master's tests (ninja-style fake): the replies come
// from a function of the request, on a simulated clock.
#pragma once

#include <deque>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "arm/transport/port.hpp"

namespace arm {

// Replies come from a script: responder(request, attempt) gives the bytes that arrive after the
// write, all at once, `delay` ns later on a simulated clock.
class ScriptedTransport final : public Transport {
public:
    using Bytes = std::vector<std::uint8_t>;
    std::function<Bytes(std::span<const std::uint8_t>, int)> responder;
    Nanos delay = 100'000;
    bool gone = false;
    int writes = 0;
    std::vector<Bytes> sent;

    IoResult write(std::span<const std::uint8_t> b) override {
        if (gone) return {IoStatus::gone, 0, "fake: gone"};
        sent.emplace_back(b.begin(), b.end());
        Bytes r = responder ? responder(b, writes) : Bytes{};
        ++writes;
        for (auto x : r) rx_.push_back({x, now_ + delay});
        return {IoStatus::ok, b.size(), {}};
    }
    IoResult read(std::span<std::uint8_t> buf, Nanos timeout) override {
        if (gone) return {IoStatus::gone, 0, "fake: gone"};
        if (rx_.empty() || rx_.front().second > now_ + timeout) {
            now_ += timeout;
            return {IoStatus::timeout, 0, {}};
        }
        now_ = std::max(now_, rx_.front().second);
        size_t n = 0;
        while (n < buf.size() && !rx_.empty() && rx_.front().second <= now_) {
            buf[n++] = rx_.front().first;
            rx_.pop_front();
        }
        return {IoStatus::ok, n, {}};
    }
    IoResult discard_input() override {
        while (!rx_.empty() && rx_.front().second <= now_) rx_.pop_front();
        return {};
    }
    Nanos now() const override { return now_; }
    void pause(Nanos ns) override { now_ += ns; }
    const std::string& name() const override { return name_; }
    int baud() const override { return 1000000; }

private:
    std::deque<std::pair<std::uint8_t, Nanos>> rx_;
    Nanos now_ = 0;
    std::string name_ = "fake";
};

}  // namespace arm
