// Host tests of firmware/core/fw_mul.h: the 8x8-product multiplies of the control tick give the
// bits of the plain products they replaced (`e * kp_q16` and `(v + 8 a) * ff_q16` in 32 bits),
// over the whole range each is used on, computed here in 64 bits.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "fw_joint.h"
#include "fw_mul.h"
#include "fw_table.h"

namespace {

// Each statement macro as a function of its two operands.
#define FW_MUL_AS_FUNCTION(name, R, MACRO, A, B) \
    R name(A a, B b) {                          \
        R r;                                    \
        MACRO(r, a, b);                         \
        return r;                               \
    }
FW_MUL_AS_FUNCTION(mul_u16, uint32_t, FW_MUL_U16, uint16_t, uint16_t)
FW_MUL_AS_FUNCTION(mul_u32_u16, uint32_t, FW_MUL_U32_U16, uint32_t, uint16_t)
FW_MUL_AS_FUNCTION(mul_s16_u16, int32_t, FW_MUL_S16_U16, int16_t, uint16_t)
FW_MUL_AS_FUNCTION(mul_s32_u32, int32_t, FW_MUL_S32_U32, int32_t, uint32_t)

// The old formula's 32-bit result: the product modulo 2^32 as a signed value.
int32_t old_product(int64_t x, int64_t k) { return static_cast<int32_t>(static_cast<uint32_t>(static_cast<uint64_t>(x * k))); }

// Factors that exercise every carry of the column sums: each byte 00, 01, 7F, 80, FE or FF,
// every single-byte value in either byte, and a spread of others (a fixed LCG).
std::vector<uint16_t> factors16() {
    std::vector<uint16_t> f;
    const uint8_t edge[] = {0x00, 0x01, 0x7F, 0x80, 0xFE, 0xFF};
    for (uint8_t hi : edge)
        for (uint8_t lo : edge) f.push_back(static_cast<uint16_t>(hi << 8 | lo));
    for (int v = 0; v < 256; ++v) {
        f.push_back(static_cast<uint16_t>(v));
        f.push_back(static_cast<uint16_t>(v << 8));
        f.push_back(static_cast<uint16_t>(0xFFFF - v));
    }
    uint32_t s = 12345;
    for (int k = 0; k < 200; ++k) {
        s = s * 1103515245u + 12345u;
        f.push_back(static_cast<uint16_t>(s >> 12));
    }
    return f;
}

TEST(FwMul, SixteenBySixteenIsTheFullProductForEveryFirstFactor) {
    const auto bs = factors16();
    for (uint32_t a = 0; a <= 0xFFFF; ++a)
        for (uint16_t b : bs) ASSERT_EQ(mul_u16(static_cast<uint16_t>(a), b), a * b) << a << " x " << b;
}

TEST(FwMul, ThirtyTwoBySixteenIsTheProductModulo2To32) {
    const auto bs = factors16();
    const auto lows = factors16();
    for (uint16_t hi : factors16())
        for (uint16_t lo : lows)
            for (uint16_t b : {bs[7], bs[35], bs[100], bs[400], bs.back(), uint16_t{0xFFFF}, uint16_t{1}}) {
                uint32_t a = static_cast<uint32_t>(hi) << 16 | lo;
                ASSERT_EQ(mul_u32_u16(a, b), static_cast<uint32_t>(static_cast<uint64_t>(a) * b)) << a << " x " << b;
            }
}

// The P term: e is clamped to +-32767 and kp_q16 to 0..65535 (fw_init); every e of int16_t
// against the gain of every Table 2.3 joint, the clamp's 65535 and the factor set above.
TEST(FwMul, ProportionalProductEqualsTheOldFormulaForEveryError) {
    std::vector<uint16_t> ks = factors16();
    for (uint8_t id = 1; id <= 6; ++id) {
        fw_config c;
        fw_joint j;
        ASSERT_EQ(fw_config_for_id(&c, id), 1);
        ASSERT_EQ(fw_init(&j, &c, 0, 0), 1);
        ASSERT_LE(j.kp_q16, 65535);
        ks.push_back(static_cast<uint16_t>(j.kp_q16));
    }
    for (int e = -32768; e <= 32767; ++e)
        for (uint16_t k : ks) ASSERT_EQ(mul_s16_u16(static_cast<int16_t>(e), k), old_product(e, k)) << e << " x " << k;
}

// The feed-forward term for a controller: every x = v + 8 a the loop can form, |x| <= 8 (full_q8
// + 63) (fw_control), against its ff_q16.
void expect_feed_forward_range(const fw_joint& j) {
    const int32_t lim = 8 * (j.full_q8 + 63);
    const uint32_t ff = static_cast<uint32_t>(j.ff_q16);
    for (int32_t x = -lim; x <= lim; ++x) ASSERT_EQ(mul_s32_u32(x, ff), old_product(x, ff)) << x << " x " << ff;
}

TEST(FwMul, FeedForwardProductEqualsTheOldFormulaOverTheLoopsRangeForEveryJoint) {
    for (uint8_t id = 1; id <= 6; ++id) {
        fw_config c;
        fw_joint j;
        ASSERT_EQ(fw_config_for_id(&c, id), 1);
        ASSERT_EQ(fw_init(&j, &c, 0, 0), 1);
        ASSERT_LT(j.ff_q16, 65536) << id;  // the 16-bit-gain path
        expect_feed_forward_range(j);
    }
    // A slow drive (rpm x cpr = 20,000: full_q8 = 341, under 1024): ff_q16 = 196,000 needs 18 bits,
    // and the loop's x fits 16: the path with the factors swapped.
    fw_config c;
    fw_joint j;
    fw_config_default(&c, 1, 10, 100, 200);
    ASSERT_EQ(fw_init(&j, &c, 0, 0), 1);
    ASSERT_GE(j.ff_q16, 65536);
    ASSERT_LT(8 * (j.full_q8 + 63), 65536);
    expect_feed_forward_range(j);
}

TEST(FwMul, BothFactorsWideFallBackToThePlainProduct) {
    uint32_t s = 777;
    for (int k = 0; k < 100000; ++k) {
        s = s * 1103515245u + 12345u;
        const int32_t x = static_cast<int32_t>((s & 0x3FFFFFFFu) | 0x10000u) * ((k & 1) ? -1 : 1);  // |x| >= 2^16
        const uint32_t f = (s >> 3) | 0x10000u;
        ASSERT_EQ(mul_s32_u32(x, f), old_product(x, f)) << x << " x " << f;
    }
}

}  // namespace
