// Encoder model and decoders (arm/sim/encoder.hpp) against hand-worked values from Table 2.3 and
// docs/thesis-errata.md (830,000 x4 counts per shoulder-pitch turn, 223,333 edges/s at 6,700 rpm).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "arm/sim/encoder.hpp"

namespace {

arm::EncoderDrive shoulder_pitch() {
    arm::EncoderDrive d;
    d.encoder = *arm::find_encoder("HEDS-5500");
    d.gear_ratio = 415;
    d.motor_rpm = 6700;
    return d;
}

struct Run {
    uint64_t edges = 0;
    arm::IdealCounts ideal;
    arm::ThesisCounters thesis;
    arm::SampledDecoder sampled;
    int64_t true_x4 = 0;
};

Run run(const arm::Motion& m, const arm::EncoderDrive& d, double sample_rate, const arm::Impairments& imp = {},
        double step = 10e-6) {
    arm::DecoderBank bank(d, sample_rate);
    bank.start(arm::start_state(m, d, imp));
    Run r;
    r.edges = arm::generate_edges(m, d, imp, step, [&](const arm::Edge& e) { bank.on_edge(e); });
    r.true_x4 = arm::edge_index_at(d, m.angle_deg(m.duration_s)) - arm::edge_index_at(d, m.angle_deg(0));
    bank.finish(m.duration_s);
    r.ideal = bank.ideal();
    r.thesis = bank.thesis();
    r.sampled = bank.sampled();
    return r;
}

TEST(Encoder, TypesAndAliases) {
    EXPECT_EQ(arm::find_encoder("HEDS-5500")->cpr, 500);
    EXPECT_EQ(arm::find_encoder("heds5500a12")->cpr, 500);
    EXPECT_EQ(arm::find_encoder("IE2-512")->cpr, 512);
    EXPECT_EQ(arm::find_encoder("IE2-515")->cpr, 512);  // the thesis's misprint
    EXPECT_FALSE(arm::find_encoder("HEDS-9000"));
}

TEST(Encoder, QuadratureStatesAreGrayCodeWithALeading) {
    // k = 0..3: (A,B) = 00, 10, 11, 01: A rises first going forward.
    const int a[] = {0, 1, 1, 0}, b[] = {0, 0, 1, 1};
    for (int k = -8; k < 8; ++k) {
        auto s = arm::quad_state(k, 500);
        EXPECT_EQ(s.a, a[((k % 4) + 4) % 4]) << k;
        EXPECT_EQ(s.b, b[((k % 4) + 4) % 4]) << k;
    }
    EXPECT_EQ(arm::quad_state(0, 500).z, 1);
    EXPECT_EQ(arm::quad_state(1, 500).z, 0);
    EXPECT_EQ(arm::quad_state(2000, 500).z, 1);  // once per motor turn
}

TEST(Encoder, OneShoulderPitchTurnIs830000X4Counts) {
    auto d = shoulder_pitch();
    // 415 * 500 * 4 = 830,000.
    EXPECT_DOUBLE_EQ(d.edges_per_joint_deg() * 360.0, 830000.0);
    auto m = arm::trapezoid_move(0, 360, 90, 900);
    auto r = run(m, d, 0);
    EXPECT_EQ(r.ideal.x4, 830000);
    EXPECT_EQ(r.ideal.x2, 415000);
    EXPECT_EQ(r.ideal.x1, 207500);
    EXPECT_EQ(r.edges, 830000u);
    EXPECT_EQ(r.thesis.cw_pulses, 830000u);
    EXPECT_EQ(r.thesis.ccw_pulses, 0u);
    // 830,000 = 12 * 65,536 + 43,568: twelve wraps, and the counter shows the rest.
    EXPECT_EQ(r.thesis.cw_wraps, 12u);
    EXPECT_EQ(r.thesis.cw, 830000 % 65536);
}

TEST(Encoder, PeakEdgeRateAtNoLoadSpeed) {
    auto d = shoulder_pitch();
    auto m = arm::constant_rpm(6700, 415, 0.1);
    auto s = arm::summarize(d, m);
    // 6700 rpm / 60 * 2000 edges per turn = 223,333.3 edges/s.
    EXPECT_NEAR(s.peak_edge_rate_hz, 223333.333, 0.01);
    EXPECT_NEAR(s.full_speed_edge_rate_hz, 223333.333, 0.01);
    EXPECT_EQ(s.counts_per_motor_rev, 2000);
    EXPECT_NEAR(s.wrap_time_s, 65536.0 / 223333.333, 1e-6);
    auto r = run(m, d, 0, {}, 1e-3);
    EXPECT_NEAR(static_cast<double>(r.edges), 22333.0, 1.0);  // 0.1 s of it
}

TEST(Encoder, SampledDecoderAtTwiceTheEdgeRateMissesNothing) {
    auto d = shoulder_pitch();
    auto m = arm::constant_rpm(6700, 415, 0.05);
    auto r = run(m, d, 2.0 * 223333.334, {}, 1e-3);
    EXPECT_EQ(r.sampled.illegal, 0u);
    EXPECT_EQ(r.sampled.missed, 0u);
    EXPECT_EQ(r.sampled.count, r.true_x4);
}

TEST(Encoder, SampledDecoderBelowTheEdgeRateReportsWhatItMissed) {
    auto d = shoulder_pitch();
    auto m = arm::constant_rpm(6700, 415, 0.05);
    auto r = run(m, d, 150000.0, {}, 1e-3);
    EXPECT_GT(r.sampled.illegal, 0u);
    EXPECT_GT(r.sampled.missed, 0u);
    // Each illegal transition loses two counts (or, aliased backward, more): missed >= 2 * illegal is
    // not guaranteed, but the decoded count is short of the truth.
    EXPECT_LT(r.sampled.count, r.true_x4);
}

TEST(Encoder, BackwardMotionCountsDownAndUsesTheCcwCounter) {
    auto d = shoulder_pitch();
    auto m = arm::trapezoid_move(10, -5, 50, 500);
    auto r = run(m, d, 0);
    const int64_t expect = arm::edge_index_at(d, -5) - arm::edge_index_at(d, 10);
    EXPECT_EQ(r.ideal.x4, expect);
    EXPECT_EQ(r.thesis.cw_pulses, 0u);
    EXPECT_EQ(static_cast<int64_t>(r.thesis.ccw_pulses), -expect);
    EXPECT_EQ(r.thesis.net(), expect);
}

TEST(Encoder, GlitchesCancelInTheIdealAndThesisCounts) {
    // A glitch XORed onto one channel toggles it twice: the counters step forth and back. (A glitch
    // that straddles an edge of the other channel makes a real miscount; 1 ns glitches at
    // 1,000 rpm make that unlikely: 1000 glitches x 1 ns x 16,700 edges/s = 0.02 expected.)
    auto d = shoulder_pitch();
    auto m = arm::constant_rpm(1000, 415, 0.05);
    arm::Impairments imp;
    imp.glitch_rate_hz = 20000;
    imp.glitch_width_s = 1e-9;
    imp.seed = 7;
    auto clean = run(m, d, 0, {}, 1e-4);
    auto noisy = run(m, d, 0, imp, 1e-4);
    EXPECT_GT(noisy.edges, clean.edges + 1000);  // about 2 * 1000 glitch edges
    EXPECT_EQ(noisy.ideal.x4, clean.ideal.x4);
    EXPECT_EQ(noisy.thesis.net(), clean.thesis.net());
    EXPECT_GT(noisy.thesis.ccw_pulses, 0u);  // each glitch makes a pulse pair
}

TEST(Encoder, PhaseErrorShrinksTheMarginOfASampledDecoder) {
    auto d = shoulder_pitch();
    auto m = arm::constant_rpm(6700, 415, 0.05);
    // At about 1.4 x the mean edge rate a sample period is 2/3 of the edge spacing: enough for clean
    // quadrature. With B 45 electrical degrees off, edges alternate 0.5 and 1.5 spacings apart,
    // so two edges sometimes fall between two samples.
    auto clean = run(m, d, 1.37 * 223333.334, {}, 1e-3);
    EXPECT_EQ(clean.sampled.illegal, 0u);
    EXPECT_EQ(clean.sampled.missed, 0u);
    arm::Impairments imp;
    imp.phase_error_deg = 45;
    // (1.37, not 1.5: at 1.5 the sample period is commensurate with the edge pattern, 6 samples
    // per 4 edges, and the samples always fall between the close pairs.)
    auto r = run(m, d, 1.37 * 223333.334, imp, 1e-3);
    EXPECT_GT(r.sampled.illegal, 0u);
    EXPECT_GT(r.sampled.missed, 0u);
    // Sampling faster than the closest pair (0.5 spacing) decodes it again.
    auto r3 = run(m, d, 2.5 * 223333.334, imp, 1e-3);
    EXPECT_EQ(r3.sampled.illegal, 0u);
    EXPECT_EQ(r3.sampled.missed, 0u);
    // B's edges moved by half a count: the last one may fall on the other side of the end.
    EXPECT_LE(std::llabs(r3.ideal.x4 - clean.ideal.x4), 1);
}

TEST(Encoder, GlitchEdgesComeInTimeOrder) {
    auto d = shoulder_pitch();
    auto m = arm::constant_rpm(6700, 415, 0.02);
    arm::Impairments imp;
    imp.glitch_rate_hz = 100000;
    imp.glitch_width_s = 2e-6;  // wide enough to straddle regular edges and step ends
    double last = -1;
    bool ordered = true;
    arm::generate_edges(m, d, imp, 1e-4, [&](const arm::Edge& e) {
        ordered &= e.t >= last;
        last = e.t;
    });
    EXPECT_TRUE(ordered);
    // Such wide glitches straddle edges of the other channel and really do miscount.
    auto clean = run(m, d, 0, {}, 1e-4);
    auto noisy = run(m, d, 0, imp, 1e-4);
    EXPECT_NE(noisy.ideal.x4, clean.ideal.x4);
}

TEST(Encoder, ProfileMotionInterpolatesLinearly) {
    arm::Motion m;
    m.kind = arm::Motion::Kind::profile;
    m.points = {{0.0, 0.0}, {0.1, 1.0}, {0.2, 0.5}};
    m.duration_s = 0.2;
    EXPECT_DOUBLE_EQ(m.angle_deg(0.05), 0.5);
    EXPECT_DOUBLE_EQ(m.angle_deg(0.15), 0.75);
    EXPECT_DOUBLE_EQ(m.peak_speed_deg_s(), 10.0);
    auto d = shoulder_pitch();
    auto r = run(m, d, 0);
    EXPECT_EQ(r.ideal.x4, arm::edge_index_at(d, 0.5));
    EXPECT_EQ(static_cast<int64_t>(r.thesis.cw_pulses), arm::edge_index_at(d, 1.0));
}

TEST(Encoder, TrapezoidRespectsItsLimitsAndEndsAtTheGoal) {
    auto m = arm::trapezoid_move(0, 90, 45, 90);
    // accelerate 0.5 s, cruise 1.5 s, decelerate 0.5 s
    EXPECT_NEAR(m.duration_s, 2.5, 1e-12);
    EXPECT_NEAR(m.angle_deg(0.5), 11.25, 1e-9);
    EXPECT_NEAR(m.angle_deg(2.5), 90.0, 1e-9);
    EXPECT_NEAR(m.peak_speed_deg_s(), 45.0, 1e-12);
    auto tri = arm::trapezoid_move(0, 1, 45, 90);  // too short to reach 45 deg/s
    EXPECT_NEAR(tri.peak_speed_deg_s(), std::sqrt(90.0), 1e-9);
    EXPECT_NEAR(tri.angle_deg(tri.duration_s), 1.0, 1e-9);
}

TEST(Encoder, DriveOfAModelJoint) {
    auto model = arm::builtin_model("dc-arm");
    ASSERT_TRUE(model);
    auto d = arm::drive_of_joint(*model, "shoulder-pitch");
    ASSERT_TRUE(d);
    EXPECT_EQ(d->encoder.cpr, 500);
    EXPECT_DOUBLE_EQ(d->gear_ratio, 415);
    EXPECT_DOUBLE_EQ(d->motor_rpm, 6700);
    auto w = arm::drive_of_joint(*model, "wrist");
    ASSERT_TRUE(w);
    EXPECT_EQ(w->encoder.cpr, 512);
    EXPECT_FALSE(arm::drive_of_joint(*model, "no-such-joint"));
}

}  // namespace

namespace {

// The work counted before a run (encoder_work, what arm-encoder-sim bounds) is the work the run
// does: its edges those generate_edges emits (A and B, plus the index's two per motor turn), its
// steps the time steps, its samples the sampled decoder's.
TEST(EncoderWork, CountsWhatTheRunDoes) {
    const arm::EncoderDrive d = shoulder_pitch();
    const arm::Motion moves[] = {arm::constant_rpm(6700, 415, 0.05), arm::trapezoid_move(0, -3, 20, 400),
                                 arm::constant_rpm(-1000, 415, 0.2)};
    for (const arm::Motion& m : moves) {
        const double step = 10e-6, rate = 50e3;
        const arm::EncoderWork w = arm::encoder_work(m, d, {}, step, rate);
        uint64_t ab = 0, index = 0, steps_seen = 0;
        double last_t = -1;
        arm::generate_edges(m, d, {}, step, [&](const arm::Edge& e) {
            (e.channel < 2 ? ab : index) += 1;
            if (e.t > last_t) last_t = e.t;
        });
        steps_seen = static_cast<uint64_t>(std::ceil(m.duration_s / step - 1e-9));
        // Whole edges against a continuous count: within one edge at each end of the motion.
        EXPECT_NEAR(static_cast<double>(ab + index), w.edges, 2.0 + 1e-6 * w.edges) << m.duration_s;
        EXPECT_NEAR(static_cast<double>(steps_seen), w.steps, 1.0);
        arm::DecoderBank bank(d, rate);
        bank.finish(m.duration_s);
        EXPECT_NEAR(static_cast<double>(bank.sampled().samples), w.samples, 2.0);
    }
}

// A hostile motion is counted, not run: 1e300 s at 10 us steps is a finite count far past the
// bound, and NaN-free.
TEST(EncoderWork, HostileMotionsCountPastTheBound) {
    const arm::EncoderDrive d = shoulder_pitch();
    const arm::EncoderWork w = arm::encoder_work(arm::trapezoid_move(0, 90, 1e-300, 1e-300), d, {}, 10e-6, 1e3);
    EXPECT_FALSE(w.steps <= arm::kMaxEncoderWork);
    EXPECT_FALSE(w.samples <= arm::kMaxEncoderWork);
    EXPECT_NEAR(w.edges, 90 * d.edges_per_joint_deg() * (1 + 2.0 / 2000), 1);
}

}  // namespace
