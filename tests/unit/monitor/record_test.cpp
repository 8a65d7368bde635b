// What arm-record is made of (monitor/joint_source.hpp, recorder.hpp, time_runs.hpp,
// torque.hpp): the joints of the thesis arm and their angles worked by hand from the RX-64's
// units, registry servos in their registry unit, a recording of the simulated arm, a silent
// servo named with its sample times, and --teach's torque off and back on where a hand left it.
#include <gtest/gtest.h>

#include <cmath>

#include "arm/base/units.hpp"
#include "arm/monitor/monitor.hpp"
#include "arm/registry/registry.hpp"
#include "arm/sim/dxl1_servo.hpp"
#include "arm/sim/dxl2_servo.hpp"
#include "arm/sim/model_bus.hpp"
#include "arm/sim/servo_bus.hpp"
#include "arm/simhost/sim_port.hpp"

namespace arm::monitor {
namespace {

constexpr Nanos kMs = 1'000'000;

const registry::ServoModel& servo_model(std::string_view name) { return *registry::find_servo(name); }

// Ten ms slots: 20 alone, then 50, 60, 70, 80 in a row, then 200 (a gap of more than a period):
// slot indexes 2, 5..8, 20.
TEST(TimeRuns, ConsecutiveSlotsAreOneRun) {
    TimeRuns r;
    EXPECT_EQ(r.text(), "none");
    for (Nanos t : {20, 50, 60, 70, 80, 200}) r.add(t / 10, t * kMs);
    EXPECT_EQ(r.count(), 6);
    EXPECT_EQ(r.text(), "20 ms, 50..80 ms (4), 200 ms");
    TimeRuns fine;
    fine.add(0, 12'345'678);  // 12.345678 ms: three decimals
    EXPECT_EQ(fine.text(), "12.346 ms");
}

// A dead servo at 10 Hz: each sample waits out its timeout, so samples 0, 1, 2, 3 come at 0,
// 200.1, 400.2 and 600.3 ms, two periods apart; consecutive samples, they are one run
// "0..600.3 ms (4)". Sample 6 (after 4 and 5 answered) starts the next.
TEST(TimeRuns, ConsecutiveSamplesAreOneRunWhateverTheirTimes) {
    TimeRuns r;
    r.add(0, 0);
    r.add(1, 200'100'000);
    r.add(2, 400'200'000);
    r.add(3, 600'300'000);
    r.add(6, 1'200'000'000);
    EXPECT_EQ(r.count(), 5);
    EXPECT_EQ(r.text(), "0..600.3 ms (4), 1200 ms");
}

// Past kMaxListedRuns (20) runs the rest are counted: runs at even indexes 0, 2, ..., 48 (25 of
// them, at 10 ms a slot: 0, 20, ..., 480 ms), the last one two long (indexes 48, 49): 20 listed,
// 0 to 380 ms; 5 more runs, of 4 + 2 = 6 times, counted.
TEST(TimeRuns, RunsPastTheCapAreCounted) {
    TimeRuns r;
    for (std::int64_t i = 0; i <= 48; i += 2) r.add(i, i * 10 * kMs);
    r.add(49, 490 * kMs);
    EXPECT_EQ(r.count(), 26);
    const std::string text = r.text();
    EXPECT_EQ(text.rfind("0 ms, 20 ms, 40 ms", 0), 0u) << text;
    EXPECT_NE(text.find(", 380 ms, and 5 more runs (6 times) not listed"), std::string::npos) << text;
    EXPECT_EQ(text.find("400 ms"), std::string::npos) << text;
    // Its last listed run, extended while it is the last, stays listed.
    TimeRuns one;
    for (std::int64_t i = 0; i < 1000; ++i) one.add(i, i * kMs);
    EXPECT_EQ(one.text(), "0..999 ms (1000)");
}

// Problems by kind: "" is none; "a" twice and "b" once are two kinds, each new one said once.
// Past kMaxProblemKinds (8) kinds, the samples of later kinds are counted together: kinds k0..k7
// kept, k8 and k9 (one sample each) are "other problems (2 samples)".
TEST(ProblemLog, EachKindOnceWithItsSamples) {
    ProblemLog log;
    EXPECT_FALSE(log.add(""));
    EXPECT_EQ(log.count(), 0);
    EXPECT_EQ(log.text(), "none");
    EXPECT_TRUE(log.add("a"));
    EXPECT_FALSE(log.add("a"));
    EXPECT_TRUE(log.add("b"));
    EXPECT_EQ(log.count(), 3);
    EXPECT_EQ(log.text(), "a (2 samples); b (1 sample)");
    ProblemLog many;
    for (int k = 0; k < 8; ++k) EXPECT_TRUE(many.add("k" + std::to_string(k))) << k;
    EXPECT_FALSE(many.add("k8"));
    EXPECT_FALSE(many.add("k9"));
    EXPECT_FALSE(many.add("k0"));
    EXPECT_EQ(many.count(), 11);
    EXPECT_EQ(many.text(), "k0 (2 samples); k1 (1 sample); k2 (1 sample); k3 (1 sample); k4 (1 sample); k5 (1 sample); "
                           "k6 (1 sample); k7 (1 sample); other problems (2 samples)");
}

// The thesis arm (model.cpp): joints on servos 1, 2 (3 its mirrored partner), 4, 5, 6, the
// gripper on 7; a sample reads the five first servos, --teach switches all seven.
TEST(JointSource, ThesisArmReadsEachJointsFirstServo) {
    std::string error;
    const auto src = model_joints(*builtin_model("ai-arm"), 1'000'000, error);
    ASSERT_TRUE(src) << error;
    std::vector<int> read, all;
    for (const auto& s : src->read) read.push_back(s.id);
    for (const auto& s : src->all) all.push_back(s.id);
    EXPECT_EQ(read, (std::vector<int>{1, 2, 4, 5, 6}));
    EXPECT_EQ(all, (std::vector<int>{1, 2, 3, 4, 5, 6, 7}));
    for (const auto& s : src->all) {
        EXPECT_EQ(s.protocol, 1);
        EXPECT_EQ(s.model, &servo_model("RX-64"));
    }
    EXPECT_FALSE(model_joints(*builtin_model("dc-arm"), 115200, error));
    EXPECT_NE(error.find("no Dynamixel servos"), std::string::npos) << error;
}

// RX-64 joint: raw = 512 + 1023/300 x angle (model.cpp). Raw 614: (614 - 512) x 300 / 1023 =
// 29.912 deg; raw 512: 0; raw 0: -512 x 300 / 1023 = -150.147 deg. Registry servos: the
// XM430-W350's 0.088 deg per unit, 2048 -> 180.224 deg; the RX-64's 0.29, 100 -> 29 deg.
TEST(JointSource, RawPositionsBecomeJointAnglesByTheActuatorOrTheRegistryUnit) {
    std::string error;
    const auto arm = model_joints(*builtin_model("ai-arm"), 1'000'000, error);
    ASSERT_TRUE(arm);
    PositionSample s;
    s.raw = {614, 512, 0, 512, 512};
    const auto q = joint_values(*arm, s);
    ASSERT_TRUE(q);
    EXPECT_NEAR(rad_to_deg((*q)[0]), 29.912, 1e-3);
    EXPECT_NEAR(rad_to_deg((*q)[1]), 0, 1e-12);
    EXPECT_NEAR(rad_to_deg((*q)[2]), -150.147, 1e-3);
    s.raw[3] = std::nullopt;
    EXPECT_FALSE(joint_values(*arm, s)) << "a joint without a value: no record";

    const JointSource raw = servo_joints({{&servo_model("XM430-W350"), 3}, {&servo_model("RX-64"), 7}}, 1'000'000);
    EXPECT_EQ(raw.read.size(), 2u);
    EXPECT_EQ(raw.read[1].protocol, 1);
    PositionSample r;
    r.raw = {2048, 100};
    const auto v = joint_values(raw, r);
    ASSERT_TRUE(v);
    EXPECT_NEAR(rad_to_deg((*v)[0]), 180.224, 1e-9);
    EXPECT_NEAR(rad_to_deg((*v)[1]), 29.0, 1e-9);
}

// The simulated thesis arm at rest at joint zero: every sample's joints are 0 and their times
// grow by at least a period (20 ms at 50 Hz) on the transport's clock; servo 4 dead: no sample
// is complete and the summary names it with every sample's time.
TEST(Recorder, RecordsTheSimulatedArmAndNamesASilentServo) {
    for (bool dead : {false, true}) {
        SimPortOptions so;
        if (dead) so.dead = {4};
        OpenResult port = open_sim(*builtin_model("ai-arm"), 1'000'000, so);
        ASSERT_TRUE(port.transport) << port.error;
        std::string error;
        auto src = model_joints(*builtin_model("ai-arm"), 1'000'000, error);
        Recorder rec(*port.transport, *src, setup::LinkOptions{0, 1, false}, 20 * kMs);
        Nanos last = -20 * kMs;
        for (int k = 0; k < 4; ++k) {
            const auto s = rec.next();
            ASSERT_TRUE(s);
            EXPECT_GE(s->t - last, 20 * kMs) << k;
            last = s->t;
            EXPECT_EQ(s->q.has_value(), !dead);
            // Servo 4's silence is the sample's problem, new at the first sample only.
            EXPECT_EQ(s->new_problem, dead && k == 0) << k << ": " << s->sample.problem;
            if (!dead) {
                for (double q : *s->q) EXPECT_NEAR(q, 0, 1e-12);
            }
        }
        EXPECT_EQ(rec.complete(), dead ? 0 : 4);
        EXPECT_EQ(rec.silent()[2].count(), dead ? 4 : 0) << "servo 4 is the third read";
        const std::string summary = rec.summary();
        EXPECT_NE(summary.find("4 samples of 5 joints"), std::string::npos) << summary;
        EXPECT_EQ(summary.find("id 4 gave no position at 4 of them") != std::string::npos, dead) << summary;
        EXPECT_EQ(rec.problems().count(), dead ? 4 : 0);
        EXPECT_EQ(summary.find("; problems: ") != std::string::npos, dead) << summary;
        if (dead) {
            EXPECT_NE(summary.find("problems: "), std::string::npos) << summary;
            EXPECT_NE(summary.find("no reply from id 4", summary.find("problems: ")), std::string::npos) << summary;
        }
        // Four samples in a row: one run "0..T ms (4)", whatever the timeouts did to their times.
        if (dead) {
            const std::string runs = rec.silent()[2].text();
            EXPECT_TRUE(runs.starts_with("0..") && runs.ends_with(" ms (4)")) << runs;
        }
    }
}

// A period shorter than a sample: the thesis arm's five READs take 5 x (8 + 8 bytes x 10 us +
// 500 us return delay) = 3.3 ms of the simulated line at 1 Mbit/s, so at 1 ms a sample overruns
// the next slots, which are missed: each kept as a slot time on the 1 ms grid, as many as the
// schedule counts, none of them a slot a sample was taken at.
TEST(Recorder, SlotsASampleOverranAreMissedAtTheirTimes) {
    OpenResult port = open_sim(*builtin_model("ai-arm"), 1'000'000);
    ASSERT_TRUE(port.transport) << port.error;
    std::string error;
    Recorder rec(*port.transport, *model_joints(*builtin_model("ai-arm"), 1'000'000, error),
                 setup::LinkOptions{0, 1, false}, 1 * kMs);
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(rec.next());
    EXPECT_GE(rec.schedule().missed(), 4) << "at least 2 slots after each of the first two samples";
    EXPECT_EQ(rec.missed().count(), rec.schedule().missed());
    const std::string text = rec.missed().text();
    // The first sample's 3.3 ms overran slots 1, 2 and 3: the run "1..3 ms (3)" opens the list.
    EXPECT_EQ(text.rfind("1..3 ms (3)", 0), 0u) << text;
}

// --teach on two simulated XM430-W350 (kept here to look into): torque off on both; a hand takes
// id 2 to 200 units; back on, goal_position is where the hand left it (200), not the 2048 it
// rested at, and the servo holds there.
TEST(Torque, OffThenBackOnWhereTheHandLeftIt) {
    sim::BusOptions bo;
    bo.baud = 1'000'000;
    auto bus = sim::make_servo_bus({{&servo_model("XM430-W350"), {1, 2}, 0}}, bo);
    auto port = sim_transport(*bus, "sim");
    const JointSource src = servo_joints({{&servo_model("XM430-W350"), 1}, {&servo_model("XM430-W350"), 2}}, 1'000'000);
    const setup::LinkOptions link{0, 1, false};
    auto* two = dynamic_cast<sim::Dxl2Servo*>(&bus->device(1));
    ASSERT_NE(two, nullptr);
    ASSERT_TRUE(hold_where_they_are(*port, src.all, link).outcome.ok());
    EXPECT_EQ(two->value("torque_enable"), 1);
    EXPECT_EQ(two->value("goal_position"), 2048);
    const setup::Outcome off = torque_off(*port, src.all, link);
    ASSERT_TRUE(off.ok()) << off.message;
    EXPECT_EQ(two->value("torque_enable"), 0);
    EXPECT_EQ(dynamic_cast<sim::Dxl2Servo*>(&bus->device(0))->value("torque_enable"), 0);
    two->set_hand({{bus->now(), 200}});
    port->pause(10 * kMs);
    const setup::Outcome on = hold_where_they_are(*port, src.all, link).outcome;
    ASSERT_TRUE(on.ok()) << on.message;
    EXPECT_EQ(two->value("torque_enable"), 1);
    EXPECT_EQ(two->value("goal_position"), 200);
    port->pause(500 * kMs);
    EXPECT_EQ(two->value("present_position"), 200);
    // An RX-64 (Protocol 1.0) keeps its old goal when the torque goes on (the X series, and the
    // simulated 2.0 servo, take the present position as the goal themselves): limp, moved by the
    // hand from 512 to 600 units, switched on again it must hold at 600, not drive back to 512.
    auto bus1 = sim::make_servo_bus({{&servo_model("RX-64"), {7}, 0}}, bo);
    auto port1 = sim_transport(*bus1, "sim");
    const JointSource rx = servo_joints({{&servo_model("RX-64"), 7}}, 1'000'000);
    auto* seven = dynamic_cast<sim::Dxl1Servo*>(&bus1->device(0));
    ASSERT_NE(seven, nullptr);
    ASSERT_TRUE(hold_where_they_are(*port1, rx.all, link).outcome.ok());
    ASSERT_TRUE(torque_off(*port1, rx.all, link).ok());
    seven->set_hand({{bus1->now(), 600}});
    port1->pause(10 * kMs);
    ASSERT_TRUE(hold_where_they_are(*port1, rx.all, link).outcome.ok());
    // At the RX-64's 1309 units/s the 88 units back to 512 would take 67 ms: 500 ms is plenty.
    port1->pause(500 * kMs);
    EXPECT_DOUBLE_EQ(seven->position(), 600);
    // A dead servo: the first failure is its no reply, and the other is still switched.
    bo.faults.dead = {1};
    auto bus2 = sim::make_servo_bus({{&servo_model("XM430-W350"), {1, 2}, 0}}, bo);
    auto port2 = sim_transport(*bus2, "sim");
    const setup::Outcome o = hold_where_they_are(*port2, src.all, link).outcome;
    EXPECT_EQ(o.status, setup::Status::no_reply) << o.message;
    EXPECT_EQ(dynamic_cast<sim::Dxl2Servo*>(&bus2->device(1))->value("torque_enable"), 1);
}

}  // namespace
}  // namespace arm::monitor
