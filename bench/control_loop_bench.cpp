// A servo control loop over a pty, the way an arm runs one: each cycle writes 6 goal positions
// with one SYNC_WRITE and reads 6 present positions with one FAST_SYNC_READ, to
// `arm-bus-sim --servos XM430-W350:1-6 --pace --baud 1000000` (bytes delivered at 1 Mbit/s, as
// a real line would; docs/simulator.md). The same loop is run by
//   (a) ROBOTIS DynamixelSDK: GroupSyncWrite + GroupFastSyncRead over its PortHandlerLinux on the
//       pty, compiled from -DARM_DYNAMIXEL_SDK_DIR (cmake/ArmDynamixelSdk.cmake; without it its
//       benchmark reports that it was skipped);
//   (b) armkit: the BusMaster over the termios backend, as arm-send runs it.
// Both talk to one simulator process, so that both get the same pty latency credit (measured
// once, at its start), and the wire time of one cycle's bytes is the floor neither can beat.
// Counters: cycles_per_s (cycles over the wall time of the loop), the median and p90 cycle,
// the floor and the median's ratio to it, the fastest cycle's ratio (below 1 would mean a reply
// came before its bytes could have crossed the wire: with the SDK, a late reply of a timed-out
// cycle taken for the next one's, since its input flush can run before the pty hands the late
// bytes over), the slowest cycle, and failed cycles (on this project's loaded VM, cycles where
// the client or the simulator was descheduled for longer than the SDK's 35 ms timeout; the
// label names the first).
// Run with --benchmark_repetitions=N --benchmark_enable_random_interleaving=true so that the
// two alternate (scripts/bench control-loop).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "arm/protocol/dxl2.hpp"
#include "arm/registry/registry.hpp"
#include "arm/transport/bus_master.hpp"
#include "arm/transport/port.hpp"
#include "sim_process.hpp"

#ifdef ARM_HAVE_DYNAMIXEL_SDK
#include <dynamixel_sdk.h>
#endif

namespace {

// The loop's registers, the X series' control table (docs/en/dxl/x/xm430-w350.md in the
// e-manual; data/servos/XM430-W350.toml): Return Delay Time (9, 1 byte, 2 us units), Torque
// Enable (64, 1 byte), Goal Position (116, 4 bytes), Present Position (132, 4 bytes).
constexpr uint16_t kReturnDelay = 9, kTorqueEnable = 64, kGoalPosition = 116, kPresentPosition = 132;
constexpr uint16_t kPositionSize = 4;  // [bytes]
constexpr int kBaud = 1'000'000;       // [bit/s]
constexpr std::array<uint8_t, 6> kIds = {1, 2, 3, 4, 5, 6};
constexpr int kCycles = 3000;

armbench::SimProcess& simulator() {
    static armbench::SimProcess sim({"--servos", "XM430-W350:1-6", "--pace", "--baud", std::to_string(kBaud)});
    return sim;
}

// Goal of servo `i` in cycle `n` [ticks]: 100 ticks either side of the centre (2048), in turn,
// so that the shafts keep moving; never a byte pattern that needs stuffing.
uint32_t goal(size_t i, long n) { return static_cast<uint32_t>(2048 + (n % 2 ? 100 : -100) + 10 * static_cast<long>(i)); }

// The bytes of one cycle on the wire, request and reply, built by armkit's codec (which
// tests/unit/protocol/dxl2_test.cpp holds to bytes captured from the SDK): SYNC_WRITE 44,
// FAST_SYNC_READ 20, its combined reply 8 + 6 x 8 = 56; 120 bytes, 1,200 us at 1 Mbit/s.
arm::Nanos cycle_wire_ns() {
    std::vector<arm::dxl2::SyncWriteEntry> goals;
    std::vector<arm::dxl2::Reply> slots;
    for (size_t i = 0; i < kIds.size(); ++i) {
        goals.push_back({kIds[i], arm::dxl2::value_bytes(goal(i, 0), kPositionSize)});
        slots.push_back({kIds[i], 0, arm::dxl2::value_bytes(goal(i, 0), kPositionSize)});
    }
    const size_t bytes = arm::dxl2::sync_write(kGoalPosition, kPositionSize, goals).size() +
                         arm::dxl2::sync_read(kPresentPosition, kPositionSize, kIds, true).size() +
                         arm::dxl2::fast_read_reply(slots).size();
    return arm::wire_time_ns(bytes, kBaud);
}

double percentile(std::vector<double> v, double p) {
    std::sort(v.begin(), v.end());
    return v[static_cast<size_t>(p * static_cast<double>(v.size() - 1))];
}

// Cycle times [us] and the loop's wall time, into the counters both benchmarks report.
void report(benchmark::State& state, const std::vector<double>& cycle_us, double wall_s, long failed) {
    const double floor_us = static_cast<double>(cycle_wire_ns()) * 1e-3;
    state.counters["cycles_per_s"] = static_cast<double>(cycle_us.size()) / wall_s;
    state.counters["median_us"] = percentile(cycle_us, 0.5);
    state.counters["p90_us"] = percentile(cycle_us, 0.9);
    state.counters["floor_us"] = floor_us;
    state.counters["median_over_floor"] = percentile(cycle_us, 0.5) / floor_us;
    state.counters["fastest_over_floor"] = percentile(cycle_us, 0.0) / floor_us;
    state.counters["slowest_ms"] = percentile(cycle_us, 1.0) * 1e-3;
    state.counters["failed"] = static_cast<double>(failed);
}

double since_us(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
}

// Before a benchmark's loop: the previous benchmark may have left requests the simulator has
// not answered yet (a cycle of it that timed out while the machine stalled them), whose late
// replies a client could take for its own. Waiting this long before the first cycle (the
// caller then flushes its input) lets them go by [ms].
constexpr int kSettleMs = 300;
void settle() { std::this_thread::sleep_for(std::chrono::milliseconds(kSettleMs)); }

// ---- (b) armkit ---------------------------------------------------------------------------

// One cycle: the goals out (SYNC_WRITE, not answered), the positions in (FAST_SYNC_READ, the
// master's combined-reply split into one Reply per servo). Returns "" or why it failed.
std::string armkit_cycle(arm::BusMaster& master, long n) {
    std::vector<arm::dxl2::SyncWriteEntry> goals;
    for (size_t i = 0; i < kIds.size(); ++i) goals.push_back({kIds[i], arm::dxl2::value_bytes(goal(i, n), kPositionSize)});
    if (const auto w = master.send(arm::dxl2::sync_write(kGoalPosition, kPositionSize, goals));
        w.status != arm::TransactionStatus::ok)
        return w.message;
    const arm::TransactionResult r = master.send(arm::dxl2::sync_read(kPresentPosition, kPositionSize, kIds, true));
    if (r.status != arm::TransactionStatus::ok) return r.message;
    if (r.replies.size() != kIds.size()) return "not one slot per servo";
    for (const arm::Reply& reply : r.replies) {
        const auto v = arm::dxl2::value_of(reply.data);
        if (reply.error != 0 || !v || *v > 4095) return "a slot that is not a position";
    }
    return "";
}

void BM_ControlLoop_Armkit(benchmark::State& state) {
    arm::OpenResult port = arm::open_termios(simulator().path(), kBaud);
    if (!port.transport) {
        state.SkipWithError(port.error.c_str());
        return;
    }
    arm::BusMasterOptions o;
    o.protocol = arm::Protocol::dynamixel2;
    o.timing.baud = kBaud;
    o.timing.return_delay_us = 0;
    o.servo_model = arm::registry::find_servo("XM430-W350");
    arm::BusMaster master(*port.transport, o);
    // Return delay 0 and torque on, by broadcast writes, as the SDK's half does.
    const uint8_t off[] = {0}, on[] = {1};
    master.send(arm::dxl2::write(arm::dxl2::kBroadcastId, kTorqueEnable, off));
    master.send(arm::dxl2::write(arm::dxl2::kBroadcastId, kReturnDelay, off));
    master.send(arm::dxl2::write(arm::dxl2::kBroadcastId, kTorqueEnable, on));
    settle();
    port.transport->discard_input();
    std::vector<double> cycle_us;
    cycle_us.reserve(kCycles);
    long n = 0, failed = 0;
    const auto start = std::chrono::steady_clock::now();
    for (auto _ : state) {
        const auto t0 = std::chrono::steady_clock::now();
        const std::string why = armkit_cycle(master, n++);
        cycle_us.push_back(since_us(t0));
        if (!why.empty() && failed++ == 0)
            state.SetLabel("first failure: " + why + " after " + std::to_string(cycle_us.back() * 1e-3) + " ms");
    }
    report(state, cycle_us, since_us(start) * 1e-6, failed);
}
BENCHMARK(BM_ControlLoop_Armkit)->Iterations(kCycles)->UseRealTime()->Unit(benchmark::kMicrosecond);

// ---- (a) DynamixelSDK ----------------------------------------------------------------------

#ifdef ARM_HAVE_DYNAMIXEL_SDK

// Return delay 0 (as arms set it for a fast loop; the initial 250 x 2 us would add 500 us to
// every cycle) and torque on, by broadcast writes, which no servo answers.
void sdk_prepare(dynamixel::PortHandler* port, dynamixel::PacketHandler* ph) {
    ph->write1ByteTxOnly(port, BROADCAST_ID, kTorqueEnable, 0);
    ph->write1ByteTxOnly(port, BROADCAST_ID, kReturnDelay, 0);
    ph->write1ByteTxOnly(port, BROADCAST_ID, kTorqueEnable, 1);
}

void sdk_goal_bytes(uint32_t v, uint8_t* b) {
    b[0] = DXL_LOBYTE(DXL_LOWORD(v));
    b[1] = DXL_HIBYTE(DXL_LOWORD(v));
    b[2] = DXL_LOBYTE(DXL_HIWORD(v));
    b[3] = DXL_HIBYTE(DXL_HIWORD(v));
}

// One cycle: the goals out, the positions in. Returns "" or why the cycle failed: the SDK's
// result text, or a slot that is not a position (error bits, or beyond one turn).
std::string sdk_cycle(dynamixel::PacketHandler* ph, dynamixel::GroupSyncWrite& w, dynamixel::GroupFastSyncRead& r,
                      long n) {
    for (size_t i = 0; i < kIds.size(); ++i) {
        uint8_t b[4];
        sdk_goal_bytes(goal(i, n), b);
        w.changeParam(kIds[i], b);
    }
    int rc = w.txPacket();
    if (rc == COMM_SUCCESS) rc = r.txRxPacket();
    if (rc != COMM_SUCCESS) return ph->getTxRxResult(rc);
    for (uint8_t id : kIds) {
        uint8_t error = 0xFF;
        if (!r.getError(id, &error) || error != 0 || r.getData(id, kPresentPosition, kPositionSize) > 4095)
            return "a slot that is not a position";
    }
    return "";
}

void BM_ControlLoop_DynamixelSdk(benchmark::State& state) {
    dynamixel::PortHandler* port = dynamixel::PortHandler::getPortHandler(simulator().path().c_str());
    dynamixel::PacketHandler* ph = dynamixel::PacketHandler::getPacketHandler(2.0);
    if (!port->openPort() || !port->setBaudRate(kBaud)) {
        state.SkipWithError("DynamixelSDK cannot open the simulator's pty");
        return;
    }
    sdk_prepare(port, ph);
    dynamixel::GroupSyncWrite w(port, ph, kGoalPosition, kPositionSize);
    dynamixel::GroupFastSyncRead r(port, ph, kPresentPosition, kPositionSize);
    for (size_t i = 0; i < kIds.size(); ++i) {
        uint8_t b[4];
        sdk_goal_bytes(goal(i, 0), b);
        w.addParam(kIds[i], b);
        r.addParam(kIds[i]);
    }
    settle();
    port->clearPort();
    std::vector<double> cycle_us;
    cycle_us.reserve(kCycles);
    long n = 0, failed = 0;
    const auto start = std::chrono::steady_clock::now();
    for (auto _ : state) {
        const auto t0 = std::chrono::steady_clock::now();
        const std::string why = sdk_cycle(ph, w, r, n++);
        cycle_us.push_back(since_us(t0));
        if (!why.empty() && failed++ == 0)
            state.SetLabel("first failure: " + why + " after " + std::to_string(cycle_us.back() * 1e-3) + " ms");
    }
    const double wall_s = since_us(start) * 1e-6;
    port->closePort();
    delete port;
    report(state, cycle_us, wall_s, failed);
}

#else

void BM_ControlLoop_DynamixelSdk(benchmark::State& state) {
    state.SkipWithError("skipped: built without DynamixelSDK (configure with -DARM_DYNAMIXEL_SDK_DIR=/path/to/DynamixelSDK/c++)");
}

#endif

BENCHMARK(BM_ControlLoop_DynamixelSdk)->Iterations(kCycles)->UseRealTime()->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
