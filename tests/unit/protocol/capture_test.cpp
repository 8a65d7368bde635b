// Capture formats: hex text, socat -x / -x -v dumps (the socat texts below were produced by
// socat 1.7.4 on this machine: `socat -x -v -u OPEN:in.bin STDOUT`), interceptty lines.
#include <gtest/gtest.h>

#include "arm/protocol/capture.hpp"
#include "arm/protocol/dxl.hpp"

using namespace arm;
using capture::Format;
using capture::Line;

namespace {

std::string decode(Format f, std::string_view input, size_t chunk, bool json = false,
                   long* bad = nullptr) {
    text::Options o;
    o.json = json;
    long errors = 0;
    capture::Decoder d(f, stream::Protocols::both, o, false,
                       [&](long, const std::string&) { ++errors; });
    fmt::memory_buffer out;
    auto bytes = std::span(reinterpret_cast<const uint8_t*>(input.data()), input.size());
    for (size_t i = 0; i < bytes.size(); i += chunk)
        d.feed(bytes.subspan(i, std::min(chunk, bytes.size() - i)), out);
    d.finish(out);
    if (bad) *bad = errors;
    return std::string(out.data(), out.size());
}

// Real socat output: ping 1 (FF FF 01 02 01 FB) followed by "Hello\r\n", one block.
constexpr std::string_view kSocatXV =
    "> 2026/12/13 08:58:07.000125038  length=13 from=0 to=12\n"
    " ff ff 01 02 01 fb 48 65 6c 6c 6f 0d 0a           ......Hello..\n"
    "--\n";
constexpr std::string_view kSocatX =
    "> 2026/12/13 08:58:07.000197239  length=13 from=0 to=12\n"
    " ff ff 01 02 01 fb 48 65 6c 6c 6f 0d 0a\n";

}  // namespace

TEST(Capture, HexLines) {
    Line l;
    capture::parse_hex_line("FF ff 0x01 02,01\tFB  # ping", l);
    ASSERT_EQ(l.type, Line::Type::data);
    EXPECT_EQ(l.bytes, dxl::ping(1));
    capture::parse_hex_line("FFFF010201FB", l);
    EXPECT_EQ(l.bytes, dxl::ping(1));
    capture::parse_hex_line("   # only a comment", l);
    EXPECT_EQ(l.type, Line::Type::skip);
    capture::parse_hex_line("FF GG", l);
    EXPECT_EQ(l.type, Line::Type::error);
    EXPECT_NE(l.error.find("GG"), std::string::npos);
    capture::parse_hex_line("FFF", l);
    EXPECT_EQ(l.type, Line::Type::error);
}

TEST(Capture, TimedHexLines) {
    Line l;
    capture::parse_hex_line("FF FF 01 02 01 FB t=1500", l);
    ASSERT_EQ(l.type, Line::Type::data);
    EXPECT_EQ(l.bytes, dxl::ping(1));
    EXPECT_EQ(l.t_ms, 1500.0);
    capture::parse_hex_line("FF FF 01 02 01 FB t=soon", l);
    EXPECT_EQ(l.type, Line::Type::error);
    // The time is printed before the packet that starts its line, as a socat timestamp is; the
    // untimed PING of id 2 (at offset 6) gets none, whatever the chunking.
    for (size_t chunk : {1, 7, 100}) {
        const std::string out = decode(Format::hex, "FF FF 01 02 01 FB t=20\nFF FF 02 02 01 FA\n", chunk);
        EXPECT_EQ(out.substr(0, 8), "t=20 @0 ") << out;
        EXPECT_NE(out.find("\n@6 "), std::string::npos) << out;
    }
}

TEST(Capture, SocatLines) {
    Line l;
    capture::parse_socat_line("< 2026/12/13 08:58:07.000125038  length=13 from=0 to=12", l);
    ASSERT_EQ(l.type, Line::Type::header);
    EXPECT_EQ(l.direction, text::Direction::from_device);
    EXPECT_EQ(l.timestamp, "2026/12/13 08:58:07.000125038");
    // The ASCII column of -v ("de ad" would look like hex) is not read.
    capture::parse_socat_line(" 01 02                                            de ad", l);
    EXPECT_EQ(l.bytes, (std::vector<uint8_t>{1, 2}));
    capture::parse_socat_line("--", l);
    EXPECT_EQ(l.type, Line::Type::skip);
    // -x without -v puts the whole chunk on one line (socat 1.7.4 here, a 40-byte read).
    const std::string one_line =
        " a0 4b 49 44 b1 46 b2 7a 8b ec e5 fd 63 00 87 bc 4a 16 b8 82 a0 09 38 79 35 64 ff 92 c9 4a"
        " 44 3c 82 08 c1 f1 89 c9 88 c9";
    capture::parse_socat_line(one_line, l);
    ASSERT_EQ(l.bytes.size(), 40u);
    EXPECT_EQ(l.bytes[16], 0x4a);
    EXPECT_EQ(l.bytes[39], 0xc9);
    // The same bytes as -x -v prints them: rows of 16 with the ASCII column after them.
    capture::parse_socat_line(" 4a 16 b8 82 a0 09 38 79 35 64 ff 92 c9 4a 44 3c  J.....8y5d...JD<", l);
    ASSERT_EQ(l.bytes.size(), 16u);
    EXPECT_EQ(l.bytes[15], 0x3c);
}

TEST(Capture, Interceptty) {
    Line l;
    capture::parse_interceptty_line("< 0x54 (T)", l);
    ASSERT_EQ(l.type, Line::Type::data);
    EXPECT_EQ(l.direction, text::Direction::to_device);
    EXPECT_EQ(l.bytes, std::vector<uint8_t>{0x54});
    capture::parse_interceptty_line(">\t0x4b (K)", l);
    EXPECT_EQ(l.direction, text::Direction::from_device);
    EXPECT_EQ(l.bytes, std::vector<uint8_t>{0x4B});
    capture::parse_interceptty_line("? 0x4b", l);
    EXPECT_EQ(l.type, Line::Type::error);
}

TEST(Capture, Detect) {
    auto d = [](std::string_view s) {
        return capture::detect(std::span(reinterpret_cast<const uint8_t*>(s.data()), s.size()));
    };
    EXPECT_EQ(d(kSocatXV), Format::socat);
    EXPECT_EQ(d("< 0xff\n< 0xff\n> 0x01\n"), Format::interceptty);
    EXPECT_EQ(d("FF FF 01 02 01 FB\nFF FF\n"), Format::hex);
    auto p = dxl::ping(1);
    EXPECT_EQ(capture::detect(p), Format::binary);
}

TEST(Capture, SocatDecodesWithTimestampAndDirection) {
    for (auto input : {kSocatXV, kSocatX}) {
        const std::string out = decode(Format::socat, input, input.size());
        EXPECT_NE(out.find("2026/12/13 08:58:07."), std::string::npos) << out;
        EXPECT_NE(out.find("@0 > dxl ping id=1 checksum=ok"), std::string::npos) << out;
        EXPECT_NE(out.find("junk size=7 bytes=48 65 6C 6C 6F 0D 0A"), std::string::npos) << out;
        // Same output whatever the chunking, and auto-detection finds socat.
        EXPECT_EQ(decode(Format::socat, input, 1), out);
        EXPECT_EQ(decode(Format::auto_detect, input, 3), out);
    }
}

TEST(Capture, InterceptySplitPacketBothDirections) {
    // READ present_position of servo 1, its reply interleaved byte by byte after it.
    std::string in;
    for (uint8_t b : dxl::read(1, 36, 2)) in += fmt::format("< 0x{:02x}\n", b);
    for (uint8_t b : dxl::status(1, 0, dxl::le_bytes(512))) in += fmt::format("> 0x{:02x}\n", b);
    const std::string out = decode(Format::interceptty, in, 5);
    EXPECT_NE(out.find("> dxl read id=1 address=36 (present_position) length=2"), std::string::npos) << out;
    EXPECT_NE(out.find("< dxl status id=1 error=none present_position=512 (150.1 deg)"), std::string::npos) << out;
}

TEST(Capture, BadHexLinesReportedAndSkipped) {
    long bad = 0;
    const std::string out = decode(Format::hex, "FF FF 01 02 01 FB\nzz\nFF FF 02 02 01 FA\n", 4, false, &bad);
    EXPECT_EQ(bad, 1);
    EXPECT_NE(out.find("ping id=1"), std::string::npos);
    EXPECT_NE(out.find("ping id=2"), std::string::npos);
}

TEST(Capture, JsonLinesHaveSameContent) {
    const std::string out = decode(Format::hex, "FF FF 01 02 01 FB 00\n", 100, true);
    EXPECT_NE(out.find("{\"offset\":0,\"direction\":\"to_device\",\"protocol\":\"dxl\",\"type\":\"instruction\",\"instruction\":\"ping\",\"id\":1,\"checksum\":\"ok\"}"), std::string::npos) << out;
    EXPECT_NE(out.find("\"type\":\"junk\",\"size\":1"), std::string::npos) << out;
}

#include <random>

#include "arm/protocol/dc.hpp"

// The printer's fast text path writes the same characters as the general one, for random
// traffic of every packet kind with conversations (READ + reply), junk and bad checksums.
TEST(Capture, FastTextPathSameAsGeneral) {
    std::mt19937 rng(31);
    std::uniform_int_distribution<int> byte(0, 255);
    std::vector<uint8_t> s;
    for (int k = 0; k < 3000; ++k) {
        const uint8_t id = uint8_t(byte(rng) % 12 + 1);
        std::vector<uint8_t> p;
        switch (byte(rng) % 9) {
            case 0: {
                std::vector<dxl::SyncWriteEntry> e;
                const uint8_t l = uint8_t(1 + byte(rng) % 4);
                for (int i = 0; i <= byte(rng) % 7; ++i) {
                    std::vector<uint8_t> d(l);
                    for (auto& x : d) x = uint8_t(byte(rng));
                    e.push_back({uint8_t(byte(rng) % 254), d});
                }
                p = dxl::sync_write(uint8_t(byte(rng) % 52), l, e);
                break;
            }
            case 1: {
                const uint8_t a = uint8_t(byte(rng) % 50), l = uint8_t(1 + byte(rng) % 6);
                p = dxl::read(id, a, l);
                std::vector<uint8_t> d(l);
                for (auto& x : d) x = uint8_t(byte(rng));
                auto r = dxl::status(id, uint8_t(byte(rng) & 0x7F), d);
                p.insert(p.end(), r.begin(), r.end());
                break;
            }
            case 2: p = dxl::status(id, uint8_t(byte(rng) & 0x7F), {}); break;
            case 3: p = dc::joint_write(id, uint8_t(byte(rng) % 2), uint8_t(byte(rng) % 128), uint16_t(byte(rng) * 2)); break;
            case 4: p = dc::joint_read(id); break;
            case 5: p = dc::status({id, uint8_t(byte(rng) & 0x7F), uint16_t(byte(rng) * 2)}); break;
            case 6: {
                dc::ArmPacket a;
                a.arm = 1;
                a.count = uint8_t(1 + byte(rng) % 6);
                for (int i = 0; i < a.count; ++i)
                    a.joints[i] = {uint8_t(i + 1), byte(rng) % 2 ? dc::Instr::write : dc::Instr::read, 1,
                                   uint8_t(byte(rng) % 128), uint16_t(byte(rng) * 2)};
                p = dc::arm_packet(a);
                break;
            }
            case 7: p = dxl::write(id, 30, dxl::le_bytes(uint16_t(byte(rng) * 4))); break;
            default: p = {uint8_t(byte(rng)), 0xFF, 0xFF, uint8_t(byte(rng))}; break;
        }
        s.insert(s.end(), p.begin(), p.end());
    }
    auto run = [&](bool fast) {
        text::Options o;
        o.fast = fast;
        capture::Decoder d(Format::binary, stream::Protocols::both, o);
        fmt::memory_buffer out;
        for (size_t i = 0; i < s.size(); i += 777)
            d.feed(std::span(s).subspan(i, std::min<size_t>(777, s.size() - i)), out);
        d.finish(out);
        d.stats(out);
        return std::string(out.data(), out.size());
    };
    const std::string general = run(false), fast = run(true);
    EXPECT_GT(general.size(), 100000u);
    EXPECT_EQ(fast, general);
}

// ---- interceptty's other forms (geoffmeyers/interceptty: interceptty.c dumpbuff(), the -T, -e and
// -f options, and interceptty-nicedump). The packet throughout is Dynamixel PING id 1,
// FF FF 01 02 01 FB (checksum ~(01+02+01) = FB), and its reply FF FF 01 02 00 FC.

namespace {

std::vector<uint8_t> line_bytes(std::string_view text, text::Direction* dir = nullptr) {
    Line l;
    capture::parse_interceptty_line(text, l);
    EXPECT_EQ(l.type, Line::Type::data) << text << ": " << l.error;
    if (dir) *dir = l.direction;
    return l.bytes;
}

const std::vector<uint8_t> kPing{0xFF, 0xFF, 0x01, 0x02, 0x01, 0xFB};

}  // namespace

TEST(Capture, IntercepttyPerByteWithCharacterNames) {
    // After 0.6 every byte has its "(c)": a control's name, a byte above 127 as itself.
    text::Direction d{};
    EXPECT_EQ(line_bytes("< 0xff (\xff)", &d), std::vector<uint8_t>{0xFF});
    EXPECT_EQ(d, text::Direction::to_device);
    EXPECT_EQ(line_bytes("> \t0x0a ([LF])", &d), std::vector<uint8_t>{0x0A});
    EXPECT_EQ(d, text::Direction::from_device);
    EXPECT_EQ(line_bytes("< 0x20 ( )"), std::vector<uint8_t>{0x20});
}

TEST(Capture, IntercepttyTimestamps) {
    // -T: "[seconds mod 1e8:microseconds]   " on a read's first line, spaces on its others.
    EXPECT_EQ(line_bytes("[65432100:000123]   < 0xff (\xff)"), std::vector<uint8_t>{0xFF});
    EXPECT_EQ(line_bytes("                    < 0x01 ([SOH])"), std::vector<uint8_t>{0x01});
}

TEST(Capture, IntercepttyLinesOfBytes) {
    // -e EOL: one line per EOL-ended run, "HH(c)" items separated by ':'.
    EXPECT_EQ(line_bytes("< ff(\xff):ff(\xff):01([SOH]):02([STX]):01([SOH]):fb(\xfb)"), kPing);
    EXPECT_EQ(line_bytes("< ff:ff:01:02:01:fb"), kPing);  // -e with -f hex
    // '[' ':' '(' ')' '|' as data bytes do not confuse the items.
    EXPECT_EQ(line_bytes("> \t5b([):3a(:):28(():29()):7c(|)"),
              (std::vector<uint8_t>{0x5B, 0x3A, 0x28, 0x29, 0x7C}));
    Line l;
    capture::parse_interceptty_line("# Using '[LF]' as end of line char", l);
    EXPECT_EQ(l.type, Line::Type::skip);
    capture::parse_interceptty_line("< ff(\xff):f", l);
    EXPECT_EQ(l.type, Line::Type::error);
}

TEST(Capture, IntercepttyNicedump) {
    // printf "%-s %-30s | %-10s\n": direction, " HH" per byte (10 at most), the ASCII column.
    EXPECT_EQ(line_bytes(fmt::format("{} {:<30} | {:<10}", "<", " ff ff 01 02 01 fb", "")), kPing);
    EXPECT_EQ(line_bytes(fmt::format("{} {:<30} | {:<10}", ">", " 7c 20 7c", "| |")),  // "| |" bytes
              (std::vector<uint8_t>{0x7C, 0x20, 0x7C}));
    EXPECT_EQ(line_bytes(">  41 42 43 44 45 46 47 48 49 4a | ABCDEFGHIJ"),
              (std::vector<uint8_t>{0x41, 0x42, 0x43, 0x44, 0x45, 0x46, 0x47, 0x48, 0x49, 0x4A}));
}

TEST(Capture, DetectsIntercepttyWithBytesAbove127) {
    const std::string modern = "< 0xff (\xff)\n< 0xff (\xff)\n< 0x01 ([SOH])\n< 0x02 ([STX])\n"
                               "< 0x01 ([SOH])\n< 0xfb (\xfb)\n> \t0xff (\xff)\n> \t0xff (\xff)\n"
                               "> \t0x01 ([SOH])\n> \t0x02 ([STX])\n> \t0x00 ([NUL])\n> \t0xfc (\xfc)\n";
    auto d = [](std::string_view s) {
        return capture::detect(std::span(reinterpret_cast<const uint8_t*>(s.data()), s.size()));
    };
    EXPECT_EQ(d(modern), Format::interceptty);
    EXPECT_EQ(d("# Using '[LF]' as end of line char\n< ff(\xff):ff(\xff):01([SOH]):02([STX]):01([SOH]):fb(\xfb)\n"),
              Format::interceptty);
    EXPECT_EQ(d("<  ff ff 01 02 01 fb                |       \n"), Format::interceptty);
    const std::string out = decode(Format::auto_detect, modern, 7);
    EXPECT_NE(out.find("@0 > dxl ping id=1 checksum=ok"), std::string::npos) << out;
    EXPECT_NE(out.find("@0 < dxl status id=1 error=none checksum=ok"), std::string::npos) << out;
}

TEST(Capture, SocatDiagnosticsAreNotData) {
    // socat -d -d -x -v ... 2> log: socat's own messages share the file with the dump (socat
    // 1.7.4 here, `socat -d -d -x -v -u OPEN:ping.bin STDOUT`).
    const std::string log =
        "2026/12/17 11:08:53 socat[17399] N opening regular file \"p.bin\" for reading\n"
        "2026/12/17 11:08:53 socat[17399] N starting data transfer loop with FDs [5,5] and [1,1]\n"
        "> 2026/12/17 11:08:53.000066812  length=6 from=0 to=5\n"
        " ff ff 01 02 01 fb                                ......\n"
        "--\n"
        "2026/12/17 11:08:53 socat[17399] N socket 1 (fd 5) is at EOF\n"
        "2026/12/17 11:08:53 socat[17399] N exiting with status 0\n";
    long bad = 0;
    const std::string out = decode(Format::auto_detect, log, 9, false, &bad);
    EXPECT_EQ(out, "2026/12/17 11:08:53.000066812 @0 > dxl ping id=1 checksum=ok\n");
    EXPECT_EQ(bad, 0);
}
