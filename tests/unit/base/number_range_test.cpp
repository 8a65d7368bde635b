// Number ranges and the checked conversion (base/number_range.hpp, base/checked_int.hpp): NaN and
// the infinities lie in no range, open ends exclude exactly their value, messages name the value
// and the range; the conversion refuses exactly the values its type cannot hold.
#include "arm/base/number_range.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "arm/base/checked_int.hpp"

namespace arm {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(NumberRange, NonFiniteValuesLieInNoRange) {
    const NumberRange everything{-std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
    EXPECT_TRUE(everything.contains(0));
    EXPECT_TRUE(everything.contains(std::numeric_limits<double>::max()));
    for (double v : {kNan, -kNan, kInf, -kInf}) EXPECT_FALSE(everything.contains(v)) << v;
}

TEST(NumberRange, OpenEndsExcludeExactlyTheirValue) {
    const NumberRange r = above(0, 10, "s");  // (0, 10]
    EXPECT_FALSE(r.contains(0));
    EXPECT_TRUE(r.contains(std::numeric_limits<double>::denorm_min()));
    EXPECT_TRUE(r.contains(10));
    EXPECT_FALSE(r.contains(std::nextafter(10.0, 11.0)));
    const NumberRange closed{0, 10, "s"};
    EXPECT_TRUE(closed.contains(0));
    EXPECT_FALSE(closed.contains(-std::numeric_limits<double>::denorm_min()));
}

TEST(NumberRange, PrintsAsAnIntervalWithItsUnit) {
    EXPECT_EQ((NumberRange{0, 500, "mm"}.str()), "[0, 500] mm");
    EXPECT_EQ(above(0, 1e6, "s").str(), "(0, 1e+06] s");
    EXPECT_EQ((NumberRange{0, 1, {}}.str()), "[0, 1]");
    EXPECT_EQ((NumberRange{0.01, 1e5, "Hz"}.str()), "[0.01, 1e+05] Hz");
}

TEST(NumberRange, ParsesOnlyWholeFiniteDecimals) {
    double v = 7;
    for (const char* bad : {"", "nan", "NaN", "-nan", "inf", "-inf", "infinity", "1x", "0x10", "1e400",
                            "--1", "+", " 1", "1 "}) {
        EXPECT_FALSE(parse_finite(bad, v)) << '"' << bad << '"';
        EXPECT_EQ(v, 7) << "a refused text leaves the value alone: " << bad;
    }
    ASSERT_TRUE(parse_finite("+3", v));
    EXPECT_EQ(v, 3);
    ASSERT_TRUE(parse_finite("-2.5e-3", v));
    EXPECT_EQ(v, -0.0025);
}

TEST(NumberRange, MessagesNameTheValueAndTheRange) {
    const NumberRange mm{0, 500, "mm"};
    double v = 1;
    EXPECT_EQ(parse_in_range("--clearance", "nan", mm, v), "--clearance: 'nan' is not a number in [0, 500] mm");
    EXPECT_EQ(parse_in_range("--clearance", "600", mm, v), "--clearance: 600 is outside [0, 500] mm");
    EXPECT_EQ(parse_in_range("", "-1", mm, v), "-1 is outside [0, 500] mm") << "no name: CLI11 adds it";
    EXPECT_EQ(v, 1);
    EXPECT_EQ(parse_in_range("--clearance", "250", mm, v), std::nullopt);
    EXPECT_EQ(v, 250);
    EXPECT_EQ(range_error("f", kNan, mm), "f: nan is not a finite number in [0, 500] mm");
    EXPECT_EQ(range_error("f", 1e308, mm), "f: 1e+308 is outside [0, 500] mm");
    EXPECT_EQ(range_error("f", 500, mm), std::nullopt);
}

TEST(NumberRange, QuotedTextIsPrintableAndShort) {
    EXPECT_EQ(printable_quote("x"), "'x'");
    EXPECT_EQ(printable_quote(std::string_view("\x01\xff\n", 3)), "'\\x01\\xFF\\x0A'");
    EXPECT_EQ(printable_quote(std::string(50, 'a')), "'" + std::string(40, 'a') + "...'");
}

// Whole messages: control bytes and malformed UTF-8 escaped, well-formed letters kept (the byte
// sequences are those of Unicode 15 table 3-7: CE B8 is U+03B8, C2 85 the C1 control U+0085,
// C0 80 an overlong NUL, ED A0 80 a surrogate, F4 90 80 80 beyond U+10FFFF).
TEST(NumberRange, PrintableTextEscapesWhatATerminalWouldObey) {
    EXPECT_EQ(printable_text("joint \xCE\xB8" "2: 10 deg"), "joint \xCE\xB8" "2: 10 deg");
    EXPECT_EQ(printable_text(std::string_view("a\0b\tc\x1B[31m\x7F", 11)), "a\\x00b\\x09c\\x1B[31m\\x7F");
    EXPECT_EQ(printable_text("\xC2\x85"), "\\xC2\\x85");
    EXPECT_EQ(printable_text("\xC0\x80"), "\\xC0\\x80");
    EXPECT_EQ(printable_text("\xED\xA0\x80"), "\\xED\\xA0\\x80");
    EXPECT_EQ(printable_text("\xF4\x90\x80\x80"), "\\xF4\\x90\\x80\\x80");
    EXPECT_EQ(printable_text("\xF0\x9F\x98\x80"), "\xF0\x9F\x98\x80");  // U+1F600, kept
    EXPECT_EQ(printable_text("\xCE"), "\\xCE");  // cut short at the end
    const std::string long_text(100000, 'y');
    EXPECT_EQ(printable_text(long_text), long_text);  // whole: a message is not cut
}

TEST(CheckedRound, RefusesExactlyWhatTheTypeCannotHold) {
    EXPECT_EQ(checked_round<int>(2.5), 3);
    EXPECT_EQ(checked_round<int>(-2.5), -3);
    EXPECT_EQ(checked_round<int>(2147483647.0), 2147483647);
    EXPECT_EQ(checked_round<int>(2147483647.4), 2147483647);
    EXPECT_EQ(checked_round<int>(2147483647.5), std::nullopt);  // rounds to 2^31
    EXPECT_EQ(checked_round<int>(-2147483648.0), std::numeric_limits<int>::min());
    EXPECT_EQ(checked_round<int>(-2147483649.0), std::nullopt);
    // 2^63 is the first double past int64's maximum; the double below it fits.
    EXPECT_EQ(checked_round<std::int64_t>(9223372036854775808.0), std::nullopt);
    EXPECT_EQ(checked_round<std::int64_t>(std::nextafter(9223372036854775808.0, 0.0)),
              std::int64_t{9223372036854774784});
    EXPECT_EQ(checked_round<std::uint64_t>(-0.4), 0u);
    EXPECT_EQ(checked_round<std::uint64_t>(-0.6), std::nullopt);
    for (double v : {kNan, kInf, -kInf, 1e300}) EXPECT_EQ(checked_round<std::int64_t>(v), std::nullopt) << v;
}

TEST(CheckedRound, ClampedRoundSaturatesAndSendsNanLow) {
    EXPECT_EQ(clamped_round<std::int64_t>(1e300, 0, 1000), 1000);
    EXPECT_EQ(clamped_round<std::int64_t>(-1e300, 0, 1000), 0);
    EXPECT_EQ(clamped_round<std::int64_t>(kNan, 0, 1000), 0);
    EXPECT_EQ(clamped_round<std::int64_t>(12.5, 0, 1000), 13);
    EXPECT_EQ(clamped_round<std::int64_t>(1e300, 0, std::numeric_limits<std::int64_t>::max()),
              std::numeric_limits<std::int64_t>::max());
}

}  // namespace
}  // namespace arm
