// arm::monitor: the registers watched (against the e-manual's control tables), a sample's values
// and faults (hand-worked conversions), the views' shapes, and a watch of simulated servos with
// a fault injected. RateSchedule (base) is here too: the monitor is what paces by it.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <sstream>

#include "arm/base/rate_schedule.hpp"
#include "arm/monitor/monitor.hpp"
#include "arm/registry/registry.hpp"
#include "arm/sim/servo_bus.hpp"
#include "arm/simhost/sim_port.hpp"

namespace arm::monitor {
namespace {

const registry::ServoModel& model(std::string_view name) {
    const registry::ServoModel* m = registry::find_servo(name);
    EXPECT_NE(m, nullptr) << name;
    return *m;
}

constexpr size_t kPosition = quantity_index("position"), kVelocity = quantity_index("velocity"),
                 kCurrent = quantity_index("current"), kLoad = quantity_index("load"),
                 kVoltage = quantity_index("voltage"), kTemperature = quantity_index("temperature"),
                 kMoving = quantity_index("moving"), kHardwareError = quantity_index("hardware_error");

uint16_t address(const WatchPlan& p, size_t q) { return p.registers[q] ? p.registers[q]->address : 0xFFFF; }

// The e-manual's XM430-W350 control table (docs/en/dxl/x/xm430-w350.md): Hardware Error Status
// 70, Moving 122, Present Current 126 (2 bytes), Present Velocity 128, Present Position 132
// (4 each), Present Input Voltage 144 (2), Present Temperature 146 (1). One READ from 70 to the
// end of 146: 146 + 1 - 70 = 77 bytes.
TEST(WatchPlan, Xm430RegistersAndSpanAreTheManuals) {
    const WatchPlan p = plan_watch(model("XM430-W350"), 3);
    EXPECT_EQ(p.id, 3);
    EXPECT_EQ(address(p, kHardwareError), 70);
    EXPECT_EQ(address(p, kMoving), 122);
    EXPECT_EQ(address(p, kCurrent), 126);
    EXPECT_EQ(address(p, kVelocity), 128);
    EXPECT_EQ(address(p, kPosition), 132);
    EXPECT_EQ(address(p, kVoltage), 144);
    EXPECT_EQ(address(p, kTemperature), 146);
    EXPECT_EQ(p.registers[kLoad], nullptr) << "the XM430 reports current, not load";
    EXPECT_EQ(p.first_address, 70);
    EXPECT_EQ(p.length, 77);
}

// The RX-64 (docs/en/dxl/rx/rx-64.md): Present Position 36, Present Speed 38, Present Load 40
// (2 bytes each), Present Voltage 42, Present Temperature 43, Moving 46 (1 each); no current
// and no Hardware Error Status (1.0 says errors in every status's error byte). 46 + 1 - 36 = 11.
TEST(WatchPlan, Rx64TakesTheProtocol1Names) {
    const WatchPlan p = plan_watch(model("RX-64"), 1);
    EXPECT_EQ(address(p, kPosition), 36);
    EXPECT_EQ(address(p, kVelocity), 38);
    EXPECT_EQ(address(p, kLoad), 40);
    EXPECT_EQ(address(p, kVoltage), 42);
    EXPECT_EQ(address(p, kTemperature), 43);
    EXPECT_EQ(address(p, kMoving), 46);
    EXPECT_EQ(p.registers[kCurrent], nullptr);
    EXPECT_EQ(p.registers[kHardwareError], nullptr);
    EXPECT_EQ(p.first_address, 36);
    EXPECT_EQ(p.length, 11);
}

// Every model the registry has: its span covers every register of the plan and fits one READ
// (a 1.0 READ takes at most 255 bytes), and the units of a quantity agree across models, which
// the CSV header (one unit per column) relies on.
TEST(WatchPlan, EveryModelsSpanCoversItsRegistersAndUnitsAgree) {
    std::array<std::set<std::string>, kQuantityCount> units;
    for (const registry::ServoModel& m : registry::servo_models()) {
        const WatchPlan p = plan_watch(m, 1);
        ASSERT_NE(p.registers[kPosition], nullptr) << m.name;
        EXPECT_LE(p.length, 255) << m.name;
        for (size_t q = 0; q < kQuantityCount; ++q) {
            const registry::Register* r = p.registers[q];
            if (!r) continue;
            EXPECT_GE(r->address, p.first_address) << m.name << " " << r->name;
            EXPECT_LE(r->address + r->size, p.first_address + p.length) << m.name << " " << r->name;
            units[q].insert(r->unit);
        }
    }
    for (size_t q = 0; q < kQuantityCount; ++q) EXPECT_LE(units[q].size(), 1u) << kQuantities[q].name;
}

// Bytes of an XM430 READ from 70, as a servo would send them (little-endian).
std::vector<uint8_t> xm430_bytes(int32_t position, int32_t velocity, int16_t current, uint16_t volts_tenths,
                                 uint8_t temperature, uint8_t moving, uint8_t hardware_error) {
    std::vector<uint8_t> d(77, 0);
    const auto put = [&](int address, int64_t value, int size) {
        for (int i = 0; i < size; ++i) d[address - 70 + i] = static_cast<uint8_t>((static_cast<uint64_t>(value) >> (8 * i)) & 0xFF);
    };
    put(70, hardware_error, 1);
    put(122, moving, 1);
    put(126, current, 2);
    put(128, velocity, 4);
    put(132, position, 4);
    put(144, volts_tenths, 2);
    put(146, temperature, 1);
    return d;
}

// The XM430-W350's units (its e-manual page): 0.088 deg a position tick, 0.229 rpm a velocity
// unit, 2.69 mA a current unit, 0.1 V a voltage unit, 1 degC. Position 1024: 1024 x 0.088 =
// 90.112 deg; velocity -10: -2.29 rpm; current 100: 269.0 mA; voltage 121: 12.1 V. Hardware
// error 0x24 = bit 2 (overheating) + bit 5 (overload), the Shutdown include's names.
TEST(Sample, Xm430ValuesInTheManualsUnits) {
    const WatchPlan p = plan_watch(model("XM430-W350"), 1);
    const Sample s = decode_sample(p, 0x80, xm430_bytes(1024, -10, 100, 121, 45, 1, 0x24));
    ASSERT_EQ(s.state, SampleState::ok);
    EXPECT_EQ(quantity_text(p, s, kPosition), "90.11");
    EXPECT_EQ(quantity_text(p, s, kVelocity), "-2.29");
    EXPECT_EQ(quantity_text(p, s, kCurrent), "269.0");
    EXPECT_EQ(quantity_text(p, s, kVoltage), "12.1");
    EXPECT_EQ(quantity_text(p, s, kTemperature), "45");
    EXPECT_EQ(quantity_text(p, s, kMoving), "1");
    EXPECT_EQ(quantity_text(p, s, kLoad), "");
    EXPECT_EQ(errors_text(p, s), "overheating|overload") << "the alert bit (0x80) alone adds nothing";
}

// A 2.0 status's error number is the servo's word on the request (e-manual, protocol2.md:
// 0x04 Data Range Error); with no hardware error it is all there is to say.
TEST(Sample, Protocol2ErrorNumberIsNamed) {
    const WatchPlan p = plan_watch(model("XM430-W350"), 1);
    const Sample s = decode_sample(p, 0x04, xm430_bytes(0, 0, 0, 120, 30, 0, 0));
    EXPECT_EQ(errors_text(p, s), "data_range");
    const Sample quiet = decode_sample(p, 0x00, xm430_bytes(0, 0, 0, 120, 30, 0, 0));
    EXPECT_EQ(errors_text(p, quiet), "none");
}

// Protocol 1.0 says what is wrong in the status's error byte (e-manual, protocol1.md: bit 2
// Overheating, bit 5 Overload): 0x24 is both. The RX-64's load of 1024 + 300 is 300 x 0.1 % =
// 30.0 % clockwise (bit 10 set): -30.0.
TEST(Sample, Protocol1ErrorByteAndSignedLoad) {
    const WatchPlan p = plan_watch(model("RX-64"), 1);
    std::vector<uint8_t> d(11, 0);
    d[40 - 36] = (1024 + 300) & 0xFF;
    d[41 - 36] = (1024 + 300) >> 8;
    const Sample s = decode_sample(p, 0x24, d);
    EXPECT_EQ(quantity_text(p, s, kLoad), "-30.0");
    EXPECT_EQ(errors_text(p, s), "overheating|overload");
}

TEST(Sample, ShortReplyIsNoValue) {
    const WatchPlan p = plan_watch(model("XM430-W350"), 4);
    const std::vector<uint8_t> d(10, 0);
    const Sample s = decode_sample(p, 0x00, d);
    EXPECT_EQ(s.state, SampleState::short_reply);
    EXPECT_EQ(quantity_text(p, s, kPosition), "");
    EXPECT_NE(errors_text(p, s).find("10 of the 77 bytes"), std::string::npos) << errors_text(p, s);
}

size_t fields(const std::string& csv) { return static_cast<size_t>(std::count(csv.begin(), csv.end(), ',')) + 1; }

// Every model: each table line within 80 columns (the errors cut to fit, ending in '~'), the
// CSV row as wide as its header, and the plain line one token per key.
TEST(View, EveryModelFitsEightyColumnsAndTheCsvHeader) {
    std::vector<WatchPlan> plans;
    std::vector<Sample> samples;
    int id = 1;
    for (const registry::ServoModel& m : registry::servo_models()) {
        plans.push_back(plan_watch(m, id++));
        // The widest values: each register at its most negative (0x80 in its top byte), every
        // error bit set in the 1-byte registers.
        std::vector<uint8_t> d(plans.back().length, 0xFF);
        for (const registry::Register* r : plans.back().registers)
            if (r && r->size > 1) {
                for (int b = 0; b < r->size; ++b) d[r->address - plans.back().first_address + b] = b + 1 == r->size ? 0x80 : 0x00;
            }
        samples.push_back(decode_sample(plans.back(), 0x7F, d));
    }
    for (int width : {80, 45, 20}) {
        const std::string table = table_view({"/dev/serial/by-id/usb-ROBOTIS_OpenRB-150_0123456789ABCDEF-if00", 1'000'000, 10, 9.9, 42, 1, 4'200'000'000},
                                             plans, samples, width);
        std::istringstream lines(table);
        std::string line;
        size_t rows = 0;
        while (std::getline(lines, line)) {
            EXPECT_LE(line.size(), static_cast<size_t>(width)) << line;
            ++rows;
        }
        EXPECT_EQ(rows, 3 + plans.size()) << "status, titles, units, a row per servo";
        EXPECT_NE(table.find('~'), std::string::npos) << "some errors were cut to fit";
    }
    const size_t width = fields(csv_header(plans));
    for (size_t i = 0; i < plans.size(); ++i) {
        EXPECT_EQ(fields(csv_row(plans[i], samples[i])), width) << plans[i].model->name;
        const std::string plain = plain_line(plans[i], samples[i]);
        EXPECT_EQ(plain.find("errors=") + 7, plain.rfind('=') + 1) << "errors= is the last key: " << plain;
    }
}

// The titles' units line: what the registry's units file says position and velocity are in.
// A problem names the port, which may hold any byte: CSV quotes it (RFC 4180), JSON escapes
// it, plain lines keep it one token, and no control byte reaches a terminal.
TEST(View, ProblemTextsStayOneFieldAndPrintable) {
    const WatchPlan p = plan_watch(model("XM430-W350"), 1);
    Sample s;
    s.id = 1;
    s.state = SampleState::port_failed;
    s.problem = "/dev/tty\x1b[2J,\"x\"\n\xff=1";
    const std::string csv = csv_row(p, s);
    EXPECT_EQ(csv.find('\n'), std::string::npos);
    EXPECT_NE(csv.find(",\"/dev/tty\\x1B[2J,\"\"x\"\"\\x0A\\xFF=1\""), std::string::npos) << csv;
    const std::string json = json_line(p, s);
    EXPECT_EQ(json.find_first_of("\n\x1b\xff"), std::string::npos) << json;
    const std::string plain = plain_line(p, s);
    EXPECT_EQ(plain.find(' ', plain.find("errors=")), std::string::npos) << plain;
    EXPECT_EQ(plain.rfind('='), plain.find("errors=") + 6) << plain;
    const std::string table = table_view({"sim", 1'000'000, 10, 10, 1, 0, 0}, std::vector<WatchPlan>{p}, std::vector<Sample>{s}, 200);
    EXPECT_EQ(table.find('\x1b'), std::string::npos) << table;
}

TEST(View, UnitsComeFromTheRegistry) {
    const std::vector<WatchPlan> plans{plan_watch(model("XM430-W350"), 1)};
    const Sample s = decode_sample(plans[0], 0, xm430_bytes(2048, 0, 0, 120, 30, 0, 0));
    const std::string table = table_view({"sim", 1'000'000, 10, 10, 1, 0, 0}, plans, std::vector<Sample>{s}, 80);
    EXPECT_NE(table.find("deg"), std::string::npos);
    EXPECT_NE(table.find("rpm"), std::string::npos);
    EXPECT_EQ(csv_header(plans).substr(0, 50), "t_ms,id,model,state,position[deg],velocity[rpm],cu");
    EXPECT_NE(json_line(plans[0], s).find("\"position\":{\"raw\":2048,\"value\":180.22,\"unit\":\"deg\"}"), std::string::npos)
        << "2048 x 0.088 = 180.224 deg";
}

// A period of 10 ms. Sample 0 ends at 3 ms: sample 1 is due at 10 ms. Sample 1 starts at 10 and
// ends at 35 ms: slots 2 (20 ms) and 3 (30 ms) went by, missed; sample 4 is due at 40 ms.
// Starts at 0, 10 and 40 ms: 2 intervals in 40 ms, 50 Hz.
TEST(RateSchedule, SkipsAndCountsTheSlotsASlowSampleOverran) {
    RateSchedule r(10'000'000);
    EXPECT_EQ(r.due(), 0);
    r.taken(0, 3'000'000);
    EXPECT_EQ(r.due(), 10'000'000);
    EXPECT_EQ(r.missed(), 0);
    r.taken(10'000'000, 35'000'000);
    EXPECT_EQ(r.missed(), 2);
    EXPECT_EQ(r.due(), 40'000'000);
    r.taken(40'000'000, 41'000'000);
    EXPECT_EQ(r.taken_count(), 3);
    EXPECT_DOUBLE_EQ(r.achieved_hz(), 50.0);
}

// Sample 0 ends at 15 ms, half a period into slot 1 (due 10 ms): slot 1 is missed, not taken
// late, and sample 2 is due at 20 ms.
TEST(RateSchedule, ASampleEndingWithinTheNextPeriodMissesThatSlot) {
    RateSchedule r(10'000'000);
    r.taken(0, 15'000'000);
    EXPECT_EQ(r.missed(), 1);
    EXPECT_EQ(r.due(), 20'000'000);
    EXPECT_EQ(r.next(), 2);
}

TEST(RateSchedule, ASampleEndingExactlyAtTheNextSlotMissesNothing) {
    RateSchedule r(10'000'000);
    r.taken(0, 10'000'000);
    EXPECT_EQ(r.missed(), 0);
    EXPECT_EQ(r.due(), 10'000'000);
    EXPECT_DOUBLE_EQ(r.achieved_hz(), 0) << "one sample has no rate";
}

// Three simulated XM430 at 1 Mbit/s, id 2 overheating from the start (arm-bus-sim --fault
// 2:overheating): the watch reads each at rest in the middle of its span (2048 ticks, 180.22
// deg) and shows id 2's fault, by name, from its hardware_error_status.
TEST(Watcher, SimulatedServosAndAnInjectedFault) {
    sim::BusOptions bo;
    bo.baud = 1'000'000;
    bo.timed = true;
    const std::vector<sim::ServoGroup> groups{{&model("XM430-W350"), {1, 2, 3}, 0}};
    std::string error;
    const auto faults = sim::parse_fault_list("2:overheating", groups, error);
    ASSERT_EQ(faults.size(), 1u) << error;
    auto bus = sim::make_servo_bus(groups, bo, faults);
    auto port = sim_transport(*bus, "sim");
    std::vector<setup::Servo> servos;
    for (int id : {3, 1, 2}) servos.push_back({id, 2, 1'000'000, 1020, 48, &model("XM430-W350")});
    Watcher w(*port, servos, setup::LinkOptions{});
    ASSERT_EQ(w.plans().size(), 3u);
    const std::vector<Sample> samples = w.poll_all(0);
    ASSERT_EQ(samples.size(), 3u);
    for (size_t i = 0; i < 3; ++i) {
        EXPECT_EQ(samples[i].id, static_cast<int>(i) + 1) << "in id order";
        EXPECT_EQ(samples[i].state, SampleState::ok) << samples[i].problem;
        EXPECT_EQ(quantity_text(w.plans()[i], samples[i], kPosition), "180.22");
        EXPECT_EQ(errors_text(w.plans()[i], samples[i]), i == 1 ? "overheating" : "none");
    }
    EXPECT_TRUE(samples[1].status_error & 0x80) << "the alert bit of every status while the error stands";
    EXPECT_LT(samples[0].t, samples[2].t) << "each sample stamped when its READ went out";
}

TEST(Watcher, AMissingServoIsNoReplyAndTheOthersStillAnswer) {
    sim::BusOptions bo;
    bo.baud = 1'000'000;
    bo.faults.dead = {2};
    auto bus = sim::make_servo_bus({{&model("XM430-W350"), {1, 2}, 0}}, bo);
    auto port = sim_transport(*bus, "sim");
    std::vector<setup::Servo> servos;
    for (int id : {1, 2}) servos.push_back({id, 2, 1'000'000, 1020, 48, &model("XM430-W350")});
    Watcher w(*port, servos, setup::LinkOptions{1, 1, false});
    const std::vector<Sample> samples = w.poll_all(0);
    ASSERT_EQ(samples.size(), 2u);
    EXPECT_EQ(samples[0].state, SampleState::ok);
    EXPECT_EQ(samples[1].state, SampleState::no_reply);
    EXPECT_EQ(errors_text(w.plans()[1], samples[1]), "no reply");
}

// arm-bus-sim --fault's list: ids of 2.0 servos only, flags by the model's names, a time.
TEST(FaultList, ParsesNamesTimesAndRefusesWhatIsNotThere) {
    const std::vector<sim::ServoGroup> groups{{&model("XM430-W350"), {1, 2}, 0}, {&model("RX-64"), {7}, 0}};
    std::string error;
    const auto f = sim::parse_fault_list("1:overheating+overload@1.5,2:input_voltage", groups, error);
    ASSERT_EQ(f.size(), 2u) << error;
    EXPECT_EQ(f[0].id, 1);
    EXPECT_EQ(f[0].bits, 0x24) << "bit 2 overheating + bit 5 overload";
    EXPECT_EQ(f[0].at, 1'500'000'000);
    EXPECT_EQ(f[1].bits, 0x01);
    EXPECT_EQ(f[1].at, 0);
    for (const char* bad : {"7:overheating", "3:overheating", "1:hot", "1overheating", "1:overheating@-1", "1:overheating@x", "1:",
                            "1:@5", "1:overheating+", "1:+overload"}) {
        EXPECT_TRUE(sim::parse_fault_list(bad, groups, error).empty()) << bad;
        EXPECT_FALSE(error.empty()) << bad;
    }
}

}  // namespace
}  // namespace arm::monitor

// ---- PositionReader: the fewest transactions a sample of positions takes ---------------------

namespace arm::monitor {
namespace {

setup::Servo servo(int id, std::string_view name) {
    const registry::ServoModel& m = model(name);
    return {id, m.protocol, 1'000'000, m.model_number, 0, &m};
}

// Six XM430 (present_position at 132, 4 bytes, on each): one FAST_SYNC_READ. Its packet is the
// e-manual's layout (protocol2.md, Fast Sync Read): FF FF FD 00, id FE, LEN = 1 + 4 + 6 + 2 = 13
// (0x0D 0x00), instruction 0x8A, address 132 = 0x84 0x00, length 4 = 0x04 0x00, the six ids.
TEST(PositionReader, SameTablesTakeOneFastSyncRead) {
    std::vector<setup::Servo> s;
    for (int id = 1; id <= 6; ++id) s.push_back(servo(id, "XM430-W350"));
    const auto plan = plan_position_reads(s, ReadPreference::fast);
    ASSERT_EQ(plan.size(), 1u);
    EXPECT_EQ(plan[0].kind, ReadKind::fast_sync_read);
    const std::vector<uint8_t> head(plan[0].packet.begin(), plan[0].packet.begin() + 18);
    EXPECT_EQ(head, (std::vector<uint8_t>{0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x0D, 0x00, 0x8A, 0x84, 0x00, 0x04, 0x00, 1, 2, 3, 4, 5, 6}));
    EXPECT_EQ(plan[0].packet.size(), 20u) << "and the CRC";
    EXPECT_EQ(plan_position_reads(s, ReadPreference::plain)[0].kind, ReadKind::sync_read);
    EXPECT_EQ(plan_position_reads(s, ReadPreference::each).size(), 6u);
}

// An XL-320 keeps present_position at 37 (2 bytes; docs/en/dxl/x/xl320.md), the X series at 132:
// one bulk read takes both; the RX-64 (1.0, no sync read) a READ of its own.
TEST(PositionReader, MixedTablesTakeABulkReadAndProtocol1AReadEach) {
    const std::vector<setup::Servo> s{servo(1, "XM430-W350"), servo(2, "XL-320"), servo(7, "RX-64")};
    const auto plan = plan_position_reads(s, ReadPreference::fast);
    ASSERT_EQ(plan.size(), 2u);
    EXPECT_EQ(plan[0].kind, ReadKind::fast_bulk_read);
    EXPECT_EQ(plan[0].servos, (std::vector<size_t>{0, 1}));
    EXPECT_EQ(plan[1].kind, ReadKind::each);
    EXPECT_EQ(plan[1].protocol, 1);
    EXPECT_EQ(model("XL-320").find("present_position")->address, 37);
}

// Against the simulator: six XM430 at rest in the middle of the span (2048) and an RX-64 at 512
// (servo_bus.hpp), each value the servo's own, in two transactions. A dead servo breaks the
// fast read's combined reply: a READ of each of the six then gives the five others (1 + 6 + 1
// transactions), and only the dead one is missing.
TEST(PositionReader, ReadsSimulatedServosInTheFewestTransactions) {
    for (bool dead : {false, true}) {
        sim::BusOptions bo;
        bo.baud = 1'000'000;
        if (dead) bo.faults.dead = {3};
        auto bus = sim::make_servo_bus({{&model("XM430-W350"), {1, 2, 3, 4, 5, 6}, 0}, {&model("RX-64"), {7}, 0}}, bo);
        auto port = sim_transport(*bus, "sim");
        std::vector<setup::Servo> s;
        for (int id = 1; id <= 6; ++id) s.push_back(servo(id, "XM430-W350"));
        s.push_back(servo(7, "RX-64"));
        PositionReader reader(*port, s, setup::LinkOptions{0, 1, false});
        const PositionSample p = reader.read();
        EXPECT_EQ(p.transactions, dead ? 8 : 2);
        EXPECT_FALSE(p.port_failed);
        for (size_t i = 0; i < 6; ++i) {
            if (dead && i == 2) EXPECT_FALSE(p.raw[i].has_value());
            else EXPECT_EQ(p.raw[i], 2048) << "id " << i + 1;
        }
        EXPECT_EQ(p.raw[6], 512);
        EXPECT_EQ(p.missing, dead ? 1 : 0);
    }
}

}  // namespace
}  // namespace arm::monitor
