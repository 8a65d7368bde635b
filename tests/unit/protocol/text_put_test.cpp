// The decoders' text writers (lib/src/protocol/text_put.hpp) against fmt, their peer: each must
// write the characters fmt writes for the same value, which is what arm-packet-decode printed
// before they replaced fmt on its hot path.
#include "protocol/text_put.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>

#include "arm/registry/registry.hpp"

using namespace arm::text::put_text;

namespace {

template <int Decimals>
std::string fixed(double x) {
    Buf out;
    put_fixed<Decimals>(out, x);
    return std::string(out.data(), out.size());
}

template <int Decimals>
std::string fmt_fixed(double x) {
    if constexpr (Decimals == 1) return fmt::format("{:.1f}", x);
    else if constexpr (Decimals == 2) return fmt::format("{:.2f}", x);
    else return fmt::format("{:.3f}", x);
}

template <int Decimals>
void expect_as_fmt(double x) {
    EXPECT_EQ(fixed<Decimals>(x), fmt_fixed<Decimals>(x)) << fmt::format("{:.17g}", x);
}

void expect_all_as_fmt(double x) {
    expect_as_fmt<1>(x);
    expect_as_fmt<2>(x);
    expect_as_fmt<3>(x);
}

}  // namespace

TEST(PutText, FixedHandWorked) {
    // 2048 x 0.088 deg (XM430 position) = 180.224: 180.2 with one decimal, 180.224 with three.
    EXPECT_EQ(fixed<1>(2048 * 0.088), "180.2");
    EXPECT_EQ(fixed<3>(2048 * 0.088), "180.224");
    // -3 x 2.69 mA = -8.07: -8.1.
    EXPECT_EQ(fixed<1>(-3 * 2.69), "-8.1");
    // 0.45 is stored as 0.4500000000000000111: above the tie, so 0.5 (x10 rounds to 4.5 exactly,
    // which must not decide it).
    EXPECT_EQ(fixed<1>(0.45), "0.5");
    EXPECT_EQ(fixed<1>(0.0), "0.0");
    EXPECT_EQ(fixed<3>(7.0), "7.000");
}

TEST(PutText, FixedAsFmtAtTiesSignsAndEdges) {
    // Exact ties (0.25, 2.5, 0.125, 0.0625 ...), values stored just beside a tie, signed zeros
    // and tiny negatives (fmt keeps the sign: "-0.0"), the fast path's bound, NaN, infinities.
    const double cases[] = {0.25, 2.5, 0.125, 0.0625, 0.375, 1.0625, 0.05, 0.15, 0.35, 0.45, 1.45, 2.675,
                            1.0005, 0.0005, -0.0, 0.0, -0.01, -0.04, -0.05, -0.0004, 1e-300, -1e-300,
                            214748364.75, 214748364.85, 2147483.6475, 2147483647.9, 4e9, 1e15, 1e300,
                            -1e300, std::numeric_limits<double>::infinity(),
                            -std::numeric_limits<double>::infinity(), std::nan(""),
                            std::numeric_limits<double>::denorm_min()};
    for (double x : cases) {
        expect_all_as_fmt(x);
        expect_all_as_fmt(-x);
    }
    // Every tenth, hundredth and thousandth's tie up to 100 and the doubles beside it.
    for (int k = 0; k < 200000; ++k) {
        const double tie = (k + 0.5) / 1000.0;
        expect_all_as_fmt(tie);
        expect_all_as_fmt(std::nextafter(tie, 0.0));
        expect_all_as_fmt(std::nextafter(tie, 1e9));
    }
}

TEST(PutText, FixedAsFmtOnRandomValues) {
    std::mt19937_64 rng(14);
    std::uniform_real_distribution<double> exponent(-12, 12);
    std::uniform_int_distribution<int> sign(0, 1);
    for (int i = 0; i < 300000; ++i) {
        const double x = (sign(rng) ? -1 : 1) * std::pow(10.0, exponent(rng));
        expect_all_as_fmt(x);
    }
}

// What the decoder formats: every 2.0 model's unit factors times raw numbers of their registers.
TEST(PutText, FixedAsFmtOnRegistryProducts) {
    std::mt19937 rng(15);
    for (const auto& m : arm::registry::servo_models()) {
        for (const auto& r : m.registers) {
            const auto factor = arm::registry::unit_factor(m, r);
            if (!factor || r.size > 4) continue;
            std::uniform_int_distribution<int64_t> value(r.min, r.max);
            for (int i = 0; i < 2000; ++i) {
                const double x = *arm::registry::physical_value(m, r, i < 1000 ? r.min + i : value(rng));
                expect_as_fmt<1>(x);
                expect_as_fmt<3>(x);
            }
        }
    }
}

TEST(PutText, IntegersAndHexAsFmt) {
    const int64_t cases[] = {0, 1, -1, 9, 10, 99, 100, -100, 4095, 65535, -2147483648LL, 4294967295LL,
                             std::numeric_limits<int64_t>::max(), std::numeric_limits<int64_t>::min()};
    for (int64_t v : cases) {
        Buf i;
        put_i(i, v);
        EXPECT_EQ(std::string(i.data(), i.size()), fmt::format("{}", v));
        if (v >= 0) {
            Buf u;
            put_u(u, uint64_t(v));
            EXPECT_EQ(std::string(u.data(), u.size()), fmt::format("{}", v));
        }
    }
    Buf u;
    put_u(u, std::numeric_limits<uint64_t>::max());
    EXPECT_EQ(std::string(u.data(), u.size()), "18446744073709551615");
    for (int b = 0; b < 256; ++b) {
        Buf h;
        put_hex2(h, uint8_t(b));
        EXPECT_EQ(std::string(h.data(), h.size()), fmt::format("{:02X}", b));
    }
}

// put's short copies: every length up to past the longest fixed-size move, after text of every
// length, so that each copy's two moves land at every alignment.
TEST(PutText, PutCopiesEveryLength) {
    const std::string source = "abcdefghijklmnopqrstuvwxyz0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZ";
    for (size_t before = 0; before < 20; ++before)
        for (size_t n = 0; n <= 40; ++n) {
            Buf out;
            put(out, source.substr(0, before));
            put(out, std::string_view(source).substr(before, n));
            EXPECT_EQ(std::string(out.data(), out.size()), source.substr(0, before + n)) << before << " " << n;
        }
}
