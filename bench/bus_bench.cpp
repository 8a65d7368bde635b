// Bus round trips over a real pty to arm-bus-sim (started from this binary's directory):
//  - PING round trip without pacing: median over 10,000 transactions (target < 200 µs);
//  - with --pace at 1 Mbit/s, a 5-joint SYNC_WRITE plus five READs of present position,
//    against the time its bytes take on the wire (target: within 10 %).
// The bus master is the library's, over the termios backend, exactly as arm-send runs it.
// The peer of the PING figure: an 8-byte round trip through a pty to a bare echo process (no
// library code on either side), what a pty round trip costs on the machine in the same run.
// What the paced figure is made of: one-way pty hops per placement (the measure behind
// arm-bus-sim's latency credit) and the cost of a system call that does nothing.
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/syscall.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "arm/connect/open_port.hpp"
#include "arm/protocol/command.hpp"
#include "arm/protocol/dxl.hpp"
#include "arm/sim/sim.hpp"
#include "arm/simhost/simhost.hpp"
#include "arm/transport/bus_master.hpp"
#include "arm/transport/port.hpp"
#include "sim_process.hpp"

namespace {

using armbench::SimProcess;

double percentile(std::vector<double> v, double p) {
    std::sort(v.begin(), v.end());
    return v[static_cast<size_t>(p * (v.size() - 1))];
}

void BM_PtyPingRoundTrip(benchmark::State& state) {
    const arm::Model model = *arm::builtin_model("ai-arm");
    SimProcess sim({"--model", "ai-arm"});
    arm::OpenResult port = arm::open_port(sim.path(), 0, model);
    if (!port.transport) {
        state.SkipWithError(port.error.c_str());
        return;
    }
    arm::BusMasterOptions o;
    o.timing = arm::model_timing(model, 0, 20);
    arm::BusMaster master(*port.transport, o);
    const auto ping = arm::dxl::ping(1);
    std::vector<double> us;
    us.reserve(10000);
    for (auto _ : state) {
        const auto t0 = std::chrono::steady_clock::now();
        const arm::TransactionResult r = master.send(ping);
        const auto t1 = std::chrono::steady_clock::now();
        if (r.status != arm::TransactionStatus::ok) {
            state.SkipWithError(r.message.c_str());
            return;
        }
        us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
    state.counters["median_us"] = percentile(us, 0.5);
    state.counters["p90_us"] = percentile(us, 0.9);
    state.counters["p99_us"] = percentile(us, 0.99);
}
BENCHMARK(BM_PtyPingRoundTrip)->Iterations(10000)->Unit(benchmark::kMicrosecond);

// The PING's peer: 8 bytes to a forked process that echoes them back through a raw pty, each
// side blocking in poll as the library's do; the difference to BM_PtyPingRoundTrip is what the
// bus master and the simulator add. (Not a floor for the paced figure: there the simulator is
// awake just before each reply, and a core that is not idle takes a wake-up much faster on
// this project's VM than an idle one.)
void BM_PtyEchoFloor(benchmark::State& state) {
    int pty = posix_openpt(O_RDWR | O_NOCTTY);
    if (pty < 0 || grantpt(pty) != 0 || unlockpt(pty) != 0) {
        state.SkipWithError("cannot create a pty");
        return;
    }
    const int line = open(ptsname(pty), O_RDWR | O_NOCTTY);
    termios t{};
    tcgetattr(line, &t);
    cfmakeraw(&t);
    tcsetattr(line, TCSANOW, &t);
    const pid_t echo = fork();
    if (echo == 0) {
        close(line);
        std::uint8_t b[64];
        for (;;) {
            pollfd p{pty, POLLIN, 0};
            if (poll(&p, 1, -1) < 0) _exit(1);
            const ssize_t n = read(pty, b, sizeof b);
            if (n <= 0 || write(pty, b, static_cast<size_t>(n)) != n) _exit(0);
        }
    }
    close(pty);
    const std::uint8_t request[8] = {0xFF, 0xFF, 1, 4, 2, 36, 2, 0xD2};
    std::uint8_t b[64];
    std::vector<double> us;
    us.reserve(10000);
    for (auto _ : state) {
        const auto t0 = std::chrono::steady_clock::now();
        if (write(line, request, sizeof request) != sizeof request) {
            state.SkipWithError("write failed");
            break;
        }
        for (size_t got = 0; got < sizeof request;) {
            pollfd p{line, POLLIN, 0};
            poll(&p, 1, -1);
            const ssize_t n = read(line, b, sizeof b);
            if (n <= 0) {
                state.SkipWithError("the echo process is gone");
                break;
            }
            got += static_cast<size_t>(n);
        }
        const auto t1 = std::chrono::steady_clock::now();
        us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
    close(line);  // the echo process reads EIO and exits
    waitpid(echo, nullptr, 0);
    if (us.empty()) return;
    state.counters["median_us"] = percentile(us, 0.5);
    state.counters["p90_us"] = percentile(us, 0.9);
}
BENCHMARK(BM_PtyEchoFloor)->Iterations(10000)->Unit(benchmark::kMicrosecond);

// One-way hops through a pty between two threads on CPUs (a, b), -1 = where the scheduler puts
// them, in one of the two patterns of arm::sim::HopPattern: the self-test behind arm-bus-sim's
// latency credit, one placement and pattern at a time. Every paced READ takes two hops (request,
// reply), of which the simulator may credit at most one byte time on the request side and a
// lower bound of the hop on the reply side (lib/src/simhost/pacing.hpp); the rest of each is time above
// the wire. (Hops inside a paced READ are not those of any one pattern here;
// BM_PacedSyncWriteAndReads's read_excess_us is their direct measure.)
void BM_PtyHop(benchmark::State& state) {
    const int a = static_cast<int>(state.range(0)), b = static_cast<int>(state.range(1));
    const auto pattern =
        state.range(2) ? arm::sim::HopPattern::reply : arm::sim::HopPattern::ping_pong;
    std::vector<arm::Nanos> hops;
    std::string error;
    for (auto _ : state) {
        if (!arm::sim::measure_pty_hops(1000, a, b, pattern, hops, error)) {
            state.SkipWithError(error.c_str());
            return;
        }
    }
    std::vector<double> us(hops.begin(), hops.end());
    for (double& u : us) u *= 1e-3;
    state.counters["min_us"] = percentile(us, 0.0);
    state.counters["p10_us"] = percentile(us, 0.1);
    state.counters["median_us"] = percentile(us, 0.5);
    state.counters["p90_us"] = percentile(us, 0.9);
}
// Args: CPU of the device end, of the line end, pattern (0 ping-pong, 1 reply).
BENCHMARK(BM_PtyHop)
    ->ArgsProduct({{0}, {0, 1}, {0, 1}})
    ->Args({1, 1, 0})
    ->Args({1, 1, 1})
    ->Args({-1, -1, 0})
    ->Args({-1, -1, 1})
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond);

// A system call that does nothing: the unit every pty hop is paid in (a hop is a write, a
// kernel worker and a wake-up, each several calls and context switches).
void BM_NullSyscall(benchmark::State& state) {
    for (auto _ : state) benchmark::DoNotOptimize(syscall(SYS_getppid));
}
BENCHMARK(BM_NullSyscall)->Unit(benchmark::kNanosecond);

void BM_PacedSyncWriteAndReads(benchmark::State& state) {
    const arm::Model model = *arm::builtin_model("ai-arm");
    SimProcess sim({"--model", "ai-arm", "--pace", "--baud", "1000000"});
    arm::OpenResult port = arm::open_port(sim.path(), 1000000, model);
    if (!port.transport) {
        state.SkipWithError(port.error.c_str());
        return;
    }
    arm::BusMasterOptions o;
    o.timing = arm::model_timing(model, 1000000, 20);
    arm::BusMaster master(*port.transport, o);
    // Return delay 0 on every servo (broadcast WRITE, no reply) so that the reference is the
    // wire alone; the master's timeouts still assume the model's 500 µs.
    const std::uint8_t zero[] = {0};
    master.send(arm::dxl::write(arm::dxl::kBroadcastId, 5, zero));
    // The 5-joint move as arm-packet-encode writes it (one SYNC_WRITE to the six servos).
    arm::motion::Command move;
    move.kind = arm::motion::Kind::move;
    move.q = {0.1, 0.2, -0.3, -0.4, 0.2};
    arm::motion::Bytes sync;
    if (auto e = arm::motion::encode(model, move, sync)) {
        state.SkipWithError(e->c_str());
        return;
    }
    std::vector<arm::motion::Bytes> reads;
    for (const auto& j : model.joints)
        reads.push_back(arm::dxl::read(static_cast<std::uint8_t>(j.actuator.devices.front().id), 36, 2));
    size_t bytes = sync.size();
    for (const auto& r : reads) bytes += r.size() + arm::dxl::kMinPacketSize + 2;
    const double wire_us = static_cast<double>(arm::wire_time_ns(bytes, 1000000)) * 1e-3;
    // Where the time above the wire goes: each READ's round trip (from the bus master's write
    // to its last read) less the READ's own bytes on the wire; the first READ also waits for the
    // SYNC_WRITE's bytes ahead of it on the line.
    const auto read_wire_us = [&](size_t i) {
        const size_t reply = arm::dxl::kMinPacketSize + 2;  // status with 2 bytes of position
        return static_cast<double>(arm::wire_time_ns(reads[i].size() + reply, 1000000)) * 1e-3;
    };
    const double sync_wire_us = static_cast<double>(arm::wire_time_ns(sync.size(), 1000000)) * 1e-3;
    std::vector<double> ratio, first_excess, later_excess;
    for (auto _ : state) {
        const auto t0 = std::chrono::steady_clock::now();
        master.send(sync);
        for (size_t i = 0; i < reads.size(); ++i) {
            const arm::TransactionResult r = master.send(reads[i]);
            if (r.status != arm::TransactionStatus::ok) {
                state.SkipWithError("a READ failed");
                return;
            }
            const double excess = static_cast<double>(r.round_trip_ns) * 1e-3 - read_wire_us(i);
            if (i == 0) first_excess.push_back(excess - sync_wire_us);
            else later_excess.push_back(excess);
        }
        const auto t1 = std::chrono::steady_clock::now();
        ratio.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() / wire_us);
    }
    state.counters["wire_us"] = wire_us;
    state.counters["bytes"] = static_cast<double>(bytes);
    state.counters["median_ratio"] = percentile(ratio, 0.5);
    state.counters["p90_ratio"] = percentile(ratio, 0.9);
    state.counters["read1_excess_us"] = percentile(first_excess, 0.5);
    state.counters["read_excess_us"] = percentile(later_excess, 0.5);
}
BENCHMARK(BM_PacedSyncWriteAndReads)->Iterations(2000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
