// The encoder's VCD (arm/sim/vcd.hpp) against the format's rules (IEEE 1364-2005 §18.2): the
// header's $timescale and $var declarations close with $enddefinitions, #0 with $dumpvars
// gives every declared wire a value, time stamps strictly increase, every value change names a
// declared wire; and against the run itself: replaying the dump gives every edge's level.
#include "arm/sim/vcd.hpp"

#include <gtest/gtest.h>

#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace arm {
namespace {

struct Dump {
    std::string timescale;
    std::map<char, std::string> wires;  // id -> name
    std::map<char, int> start;          // $dumpvars values
    std::vector<long long> times;
    std::map<std::string, std::vector<std::pair<long long, int>>> changes;  // name -> (ns, level)
    std::string error;                  // the first rule broken, or empty
};

// A small reader of the subset of VCD the writer claims to write, checking the rules as it goes.
Dump read_vcd(const std::string& text) {
    Dump d;
    std::istringstream in(text);
    std::string line;
    bool defined = false, in_dumpvars = false, seen_zero = false;
    long long now = -1;
    while (std::getline(in, line)) {
        if (!defined) {
            if (line.rfind("$timescale ", 0) == 0) d.timescale = line.substr(11, line.size() - 16);
            if (line.rfind("$var wire 1 ", 0) == 0) {
                std::istringstream v(line.substr(12));
                std::string id, name;
                v >> id >> name;
                d.wires[id[0]] = name;
            }
            if (line == "$enddefinitions $end") defined = true;
            continue;
        }
        if (line.empty()) continue;
        if (line[0] == '#') {
            const long long t = std::stoll(line.substr(1));
            if (t <= now && d.error.empty()) d.error = "time " + line + " does not increase";
            if (t == 0) seen_zero = true;
            now = t;
            d.times.push_back(t);
        } else if (line == "$dumpvars") {
            if (!seen_zero) d.error = "$dumpvars before #0";
            in_dumpvars = true;
        } else if (line == "$end") {
            in_dumpvars = false;
        } else if ((line[0] == '0' || line[0] == '1') && line.size() == 2) {
            if (!d.wires.count(line[1]) && d.error.empty()) d.error = "undeclared wire in " + line;
            if (in_dumpvars)
                d.start[line[1]] = line[0] - '0';
            else
                d.changes[d.wires[line[1]]].emplace_back(now, line[0] - '0');
        } else if (d.error.empty()) {
            d.error = "not a VCD line: " + line;
        }
    }
    if (!defined) d.error = "no $enddefinitions";
    return d;
}

EncoderDrive shoulder_pitch() {
    EncoderDrive d;
    d.encoder = *find_encoder("HEDS-5500");
    d.gear_ratio = 415;
    d.motor_rpm = 6700;
    return d;
}

TEST(EncoderVcd, FollowsTheFormatAndReplaysTheEdges) {
    const EncoderDrive drive = shoulder_pitch();
    // 2 joint deg: 2 × 4 × 500 × 415 / 360 = 4,611 x4 edges, and the index edges.
    const Motion m = trapezoid_move(0, 2, 100, 2000);
    const Impairments imp;
    const QuadState s0 = start_state(m, drive, imp);
    const long long unit = EncoderVcd::timescale_ns_for(imp);
    EXPECT_EQ(unit, 100);  // no glitches: 100 ns
    EncoderVcd vcd(s0, unit);
    DecoderBank bank(drive, 1e6);
    bank.start(s0);
    std::vector<Edge> edges;
    std::string text;
    generate_edges(m, drive, imp, 10e-6, [&](const Edge& e) {
        const long long before = bank.thesis().cw_pulses - bank.thesis().ccw_pulses;
        bank.on_edge(e);
        const long long after = bank.thesis().cw_pulses - bank.thesis().ccw_pulses;
        vcd.edge(e, e.channel < 2 ? static_cast<int>(after - before) : 0);
        edges.push_back(e);
        text += vcd.text();  // drained piecewise, as the tool does
        vcd.clear();
    });
    vcd.finish(m.duration_s);
    text += vcd.text();
    ASSERT_GE(edges.size(), 4611u);

    const Dump d = read_vcd(text);
    EXPECT_EQ(d.error, "");
    EXPECT_EQ(d.timescale, "100ns");
    EXPECT_EQ(d.wires, (std::map<char, std::string>{
                           {'!', "A"}, {'"', "B"}, {'#', "Z"}, {'$', "CW"}, {'%', "CCW"}}));
    EXPECT_EQ(d.start, (std::map<char, int>{
                           {'!', s0.a}, {'"', s0.b}, {'#', s0.z}, {'$', 0}, {'%', 0}}));
    ASSERT_GE(d.times.size(), 2u);
    EXPECT_EQ(d.times.front(), 0);
    // Nothing changes at the time of $dumpvars: the motion starts 1 µs (10 units) into the dump.
    EXPECT_EQ(d.times[1] * unit, EncoderVcd::kLeadNs + std::llround(edges.front().t * 1e9 / unit) * unit);
    EXPECT_GT(d.times[1], 0);
    // The last stamp lies one unit past the last pulse's end: 1 µs after the motion's end.
    EXPECT_EQ(d.times.back(), 10 + std::llround(m.duration_s * 1e9 / unit) + 10 + 1);
    // Replay: A, B and Z change exactly as the edges say, at their times in units (rounded).
    std::map<std::string, std::vector<std::pair<long long, int>>> want;
    const char* names[] = {"A", "B", "Z"};
    for (const Edge& e : edges) want[names[e.channel]].emplace_back(10 + std::llround(e.t * 1e9 / unit), e.level);
    for (const char* n : names) EXPECT_EQ(d.changes.at(n), want[n]) << n;
    // A forward move at 100 deg/s: one x4 edge every 1 / (100 x 2,305.6) s = 4.3 µs, so one CW
    // pulse per edge, each 1 µs (10 units) high, then low until the next; none lost, no CCW.
    const auto& cw = d.changes.at("CW");
    ASSERT_EQ(cw.size(), 2 * bank.thesis().cw_pulses);
    EXPECT_EQ(vcd.lost_pulses(), 0u);
    for (size_t i = 0; i + 1 < cw.size(); i += 2) {
        EXPECT_EQ(cw[i].second, 1);
        EXPECT_EQ(cw[i + 1].second, 0);
        EXPECT_EQ((cw[i + 1].first - cw[i].first) * unit, 1000);
        if (i + 2 < cw.size()) {
            EXPECT_GE((cw[i + 2].first - cw[i + 1].first) * unit, 120);
        }
    }
    EXPECT_EQ(d.changes.count("CCW"), 0u);
}

// An index edge at the same instant as a counted A edge leaves the pulse its 1 µs (the old
// writer ended the pulse at the next change: zero wide); a second event while the line is high,
// or under 120 ns after it fell, makes no pulse and is counted as lost; a reverse run from
// phase 0 starts after $dumpvars, not at it.
TEST(EncoderVcd, PulsesKeepTheirWidthAndCloseEventsAreLost) {
    EncoderVcd vcd(QuadState{0, 0, 1}, 100);
    vcd.edge({2e-6, 0, 1}, +1);    // A rises at 2 µs: CW high from unit 10 + 20 = 30 to 40
    vcd.edge({2e-6, 2, 0}, 0);     // the index falls at the same instant
    vcd.edge({2.5e-6, 1, 1}, +1);  // 0.5 µs later: the CW line is high, lost
    vcd.edge({3.1e-6, 0, 0}, +1);  // unit 41: low since 40, 100 ns < 120 ns, lost
    vcd.edge({3.2e-6, 1, 0}, +1);  // unit 42: low 200 ns, a pulse to 52
    vcd.edge({3.3e-6, 0, 1}, -1);  // CCW is another line: a pulse
    vcd.finish(4e-6);
    const Dump d = read_vcd(vcd.text());
    EXPECT_EQ(d.error, "");
    EXPECT_EQ(d.changes.at("CW"), (std::vector<std::pair<long long, int>>{{30, 1}, {40, 0}, {42, 1}, {52, 0}}));
    EXPECT_EQ(d.changes.at("CCW"), (std::vector<std::pair<long long, int>>{{43, 1}, {53, 0}}));
    EXPECT_EQ(d.changes.at("Z"), (std::vector<std::pair<long long, int>>{{30, 0}}));
    EXPECT_EQ(vcd.lost_pulses(), 2u);
    EncoderVcd at_zero(QuadState{0, 0, 1}, 100);
    at_zero.edge({0.0, 1, 1}, -1);
    EXPECT_EQ(read_vcd(at_zero.text()).changes.at("B").front().first, 10);
}

}  // namespace
}  // namespace arm
