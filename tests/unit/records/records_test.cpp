// The record lexer (records.hpp): lines, comments, tokens, numbers, key=value, hex lines.
#include <gtest/gtest.h>

#include <cstdio>

#include "arm/records/records.hpp"

using namespace arm::records;

TEST(Records, StripCommentAndBlanks) {
    EXPECT_EQ(strip_comment("  1 2 3  # three numbers"), "1 2 3");
    EXPECT_EQ(strip_comment("# only a comment"), "");
    EXPECT_EQ(strip_comment("\t4\r"), "4");
}

TEST(Records, TokensAtSpacesTabsAndCommas) {
    std::vector<std::string_view> t;
    EXPECT_EQ(split_tokens("a, b\t c,,d", t), 4u);
    EXPECT_EQ(t, (std::vector<std::string_view>{"a", "b", "c", "d"}));
    EXPECT_EQ(split_tokens("", t), 0u);
}

TEST(Records, NumbersAreWholeFiniteTokens) {
    double v = 0;
    EXPECT_TRUE(parse_number("+2.5", v));
    EXPECT_EQ(v, 2.5);
    EXPECT_TRUE(parse_number("3e2", v));
    EXPECT_EQ(v, 300);
    EXPECT_FALSE(parse_number("1x", v));
    EXPECT_FALSE(parse_number("nan", v));
    EXPECT_FALSE(parse_number("1e400", v));  // overflows to infinity
    std::vector<double> values;
    EXPECT_EQ(parse_numbers("1 y 3", values), "'y' is not a number");
}

TEST(Records, KeyValueNeedsAKey) {
    std::string_view k, v;
    EXPECT_TRUE(split_key_value("speed=30", k, v));
    EXPECT_EQ(k, "speed");
    EXPECT_EQ(v, "30");
    EXPECT_FALSE(split_key_value("=30", k, v));
    EXPECT_FALSE(split_key_value("speed", k, v));
}

TEST(Records, ArgumentsAreOneRecordUnlessEachIsQuotedWithBlanks) {
    using V = std::vector<std::string>;
    EXPECT_EQ(argument_records(V{"10", "20", "30"}), V{"10 20 30"});
    EXPECT_EQ(argument_records(V{"ping 1"}), V{"ping 1"});
    EXPECT_EQ(argument_records(V{"ping 1", "read 1 present_position 2"}),
              (V{"ping 1", "read 1 present_position 2"}));
    // One quoted word beside plain ones is still one record (a name with a blank, say).
    EXPECT_EQ(argument_records(V{"joint", "1 90"}), V{"joint 1 90"});
    EXPECT_TRUE(argument_records(V{}).empty());
}

TEST(Records, LineReaderNumbersLinesAndDropsCarriageReturns) {
    std::FILE* f = std::tmpfile();
    ASSERT_NE(f, nullptr);
    std::fputs("one\r\ntwo\nthree", f);
    std::rewind(f);
    LineReader r(f);
    std::string_view line;
    std::vector<std::string> lines;
    while (r.next(line)) lines.emplace_back(line);
    EXPECT_EQ(lines, (std::vector<std::string>{"one", "two", "three"}));
    EXPECT_EQ(r.line_number(), 3);
    EXPECT_FALSE(r.failed());
    std::fclose(f);
}

TEST(HexLine, PairsWithOrWithout0xAndRuns) {
    std::vector<uint8_t> out;
    EXPECT_FALSE(append_hex_line("ff ff 0x01,0X02 FB03 # ping", out));
    EXPECT_EQ(out, (std::vector<uint8_t>{0xFF, 0xFF, 0x01, 0x02, 0xFB, 0x03}));
}

TEST(HexLine, TheBadTokenAsWrittenAndItsDigits) {
    std::vector<uint8_t> out;
    auto bad = append_hex_line("ff 0x0g 01", out);
    ASSERT_TRUE(bad);
    EXPECT_EQ(bad->token, "0x0g");
    EXPECT_EQ(bad->digits, "0g");
    EXPECT_EQ(out, (std::vector<uint8_t>{0xFF}));  // the bytes before it
    EXPECT_TRUE(append_hex_line("fff", out));       // odd: not whole bytes
    EXPECT_TRUE(append_hex_line("0x", out));        // a prefix without digits
}

TEST(HexText, ErrorsNameTheLineAndTheToken) {
    HexTextReader r;
    std::vector<uint8_t> out;
    std::string error;
    EXPECT_TRUE(r.feed("ff ff 01 02 ", out, error));  // a line split across two pieces
    EXPECT_TRUE(out.empty());
    EXPECT_TRUE(r.feed("01 fb\nff", out, error));
    EXPECT_EQ(out, (std::vector<uint8_t>{0xFF, 0xFF, 0x01, 0x02, 0x01, 0xFB}));
    EXPECT_FALSE(r.feed(" zz\n", out, error));
    EXPECT_EQ(error, "line 2: 'zz' is not hex bytes (expected pairs of hex digits)");
}

TEST(HexText, LastLineWithoutNewlineAtFinish) {
    HexTextReader r;
    std::vector<uint8_t> out;
    std::string error;
    EXPECT_TRUE(r.feed("# header\r\n01 02", out, error));
    EXPECT_TRUE(out.empty());
    EXPECT_TRUE(r.finish(out, error));
    EXPECT_EQ(out, (std::vector<uint8_t>{0x01, 0x02}));
}

TEST(TimeField, ATrailingTimeIsSplitOff) {
    TimeField f = split_time_field("FF FF 01 02 01 FB t=40  # a ping at 40 ms");
    EXPECT_EQ(f.rest, "FF FF 01 02 01 FB");
    ASSERT_TRUE(f.t_ms);
    EXPECT_EQ(*f.t_ms, 40.0);
    EXPECT_TRUE(f.error.empty());
    f = split_time_field("FF FF 01 02 01 FB");  // untimed: all of it is bytes
    EXPECT_EQ(f.rest, "FF FF 01 02 01 FB");
    EXPECT_FALSE(f.t_ms);
    f = split_time_field("FF t=-1");  // the range of t= (record_ranges.hpp): [0, 1e12] ms
    EXPECT_EQ(f.error, "t: -1 is outside [0, 1e+12] ms");
    f = split_time_field("FF t=nan");
    EXPECT_NE(f.error.find("'nan' is not a number"), std::string::npos) << f.error;
    f = split_time_field("t=5 FF");  // only the last field is a time
    EXPECT_FALSE(f.t_ms);
    EXPECT_EQ(f.rest, "t=5 FF");
}

TEST(TimeField, WrittenInTheFewestDigitsThatReadBack) {
    EXPECT_EQ(time_field(40), "t=40");
    EXPECT_EQ(time_field(33.333), "t=33.333");
    const double third = 100.0 / 3;
    EXPECT_EQ(split_time_field(time_field(third)).t_ms, third);
}

TEST(HexText, ATimedLineGivesItsTimeToThePacketThatStartsIt) {
    HexTextReader r;
    std::vector<uint8_t> out;
    std::string error;
    // PINGs of ids 1, 2, 3 (6 bytes each); the second is untimed.
    ASSERT_TRUE(r.feed("ff ff 01 02 01 fb t=20\nff ff 02 02 01 fa\nff ff 03 02 ", out, error)) << error;
    ASSERT_TRUE(r.feed("01 f9 t=40\n", out, error)) << error;
    EXPECT_EQ(out.size(), 18u);
    EXPECT_EQ(r.time_at(0), 20.0);
    EXPECT_EQ(r.time_at(6), std::nullopt);
    EXPECT_EQ(r.time_at(12), 40.0);
    EXPECT_EQ(r.time_at(12), std::nullopt);  // taken
    EXPECT_FALSE(r.feed("ff t=x\n", out, error));
    EXPECT_EQ(error, "line 4: t: 'x' is not a number in [0, 1e+12] ms");
}

TEST(HexText, ATimeWithoutBytesIsRefusedNotGivenToTheNextPacket) {
    HexTextReader r;
    std::vector<uint8_t> out;
    std::string error;
    // Before, the next line's untimed packet took this line's time.
    EXPECT_FALSE(r.feed("t=5\nff ff 01 02 01 fb\n", out, error));
    EXPECT_EQ(error, "line 1: t= without the packet bytes it times");
    EXPECT_TRUE(out.empty());
}
