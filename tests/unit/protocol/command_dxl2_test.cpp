// Raw commands encoded for Protocol 2.0 (and 1.0) servos of the registry without an arm
// (motion::encode_raw), held against independent bytes:
// - DynamixelSDK's captured packets (tests/vectors/dxl2-sdk-instructions.txt), looked up by the
//   SDK call each record stands for;
// - the ROBOTIS e-manual's worked examples (docs/en/dxl/protocol2.md; MX-28's Bulk Read for 1.0);
// - hand-worked Protocol 1.0 checksums (shown in the comments).
// Register addresses are the XM430-W350's (e-manual docs/en/dxl/x/xm430-w350.md): torque_enable
// 64 (1 byte), position_p_gain 84 (2), goal_position 116 (4), present_pwm 124 (2),
// present_current 126 (2), present_position 132 (4), present_input_voltage 144 (2),
// present_temperature 146 (1), temperature_limit 31 (1), max_voltage_limit 32 (2).
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

#include "arm/protocol/command.hpp"
#include "arm/registry/registry.hpp"

using namespace arm;
using motion::Command;

namespace {

motion::Bytes hex(std::string_view text) {
    motion::Bytes out;
    std::istringstream in{std::string(text)};
    std::string byte;
    while (in >> byte) out.push_back(static_cast<uint8_t>(std::stoul(byte, nullptr, 16)));
    return out;
}

// The SDK's bytes by call, from the vectors file.
const std::map<std::string, motion::Bytes>& sdk() {
    static const std::map<std::string, motion::Bytes> calls = [] {
        const char* src = std::getenv("ARM_SRC");
        std::ifstream in(std::string(src ? src : ARM_SOURCE_DIR) +
                         "/tests/vectors/dxl2-sdk-instructions.txt");
        std::map<std::string, motion::Bytes> m;
        std::string line;
        while (std::getline(in, line)) {
            const auto bar = line.find(" | ");
            if (line.empty() || line[0] == '#' || bar == std::string::npos) continue;
            m[line.substr(0, bar)] = hex(line.substr(bar + 3));
        }
        return m;
    }();
    return calls;
}

const registry::ServoModel& servo(std::string_view name) {
    const auto* s = registry::find_servo(name);
    EXPECT_NE(s, nullptr) << name;
    return *s;
}

struct Encoded {
    motion::Bytes bytes;
    std::string error;
};

Encoded encode(std::string_view record, Protocol protocol = Protocol::dynamixel2,
               std::string_view servo_name = "XM430-W350") {
    Command c;
    Encoded r;
    if (auto e = motion::parse_command(record, false, c)) {
        r.error = "parse: " + *e;
        return r;
    }
    const registry::ServoModel* s = servo_name.empty() ? nullptr : &servo(servo_name);
    if (auto e = motion::encode_raw(protocol, s, c, r.bytes)) r.error = *e;
    return r;
}

motion::Bytes encode_ok(std::string_view record) {
    auto r = encode(record);
    EXPECT_EQ(r.error, "") << record;
    return r.bytes;
}

std::string encode_err(std::string_view record, Protocol protocol = Protocol::dynamixel2,
                       std::string_view servo_name = "XM430-W350") {
    auto r = encode(record, protocol, servo_name);
    EXPECT_NE(r.error, "") << record;
    EXPECT_TRUE(r.bytes.empty()) << record;
    return r.error;
}

}  // namespace

TEST(RawDxl2, RecordsGiveTheSdkBytes) {
    const std::pair<const char*, const char*> cases[] = {
        {"ping 1", "ping(id 1)"},
        {"ping 7", "ping(id 7)"},
        {"ping all", "broadcastPing"},
        {"read 1 present_position", "readTx(id 1, addr 132, len 4)"},
        {"read 3 present_current", "readTx(id 3, addr 126, len 2)"},
        {"read 3 0x7E", "readTx(id 3, addr 126, len 2)"},  // an address where a register starts
        {"write 1 torque_enable 1", "write1ByteTxOnly(id 1, addr 64, 1)"},
        {"torque 1 on", "write1ByteTxOnly(id 1, addr 64, 1)"},
        {"write 2 84 800", "write2ByteTxOnly(id 2, addr 84, 800)"},
        {"write 1 goal_position 2048", "write4ByteTxOnly(id 1, addr 116, 2048)"},
        {"write 254 goal_position 0", "write4ByteTxOnly(id 254, addr 116, 0)"},
        {"reg-write 3 goal_position 1000", "regWriteTxOnly(id 3, addr 116, 4 bytes 1000)"},
        {"action", "action(id 254)"},
        {"reboot 1", "reboot(id 1)"},
        {"factory-reset 1", "factoryReset(id 1, 0xFF)"},
        {"factory-reset 1 all", "factoryReset(id 1, 0xFF)"},
        {"reset 1", "factoryReset(id 1, 0xFF)"},  // 1.0's word: everything, as 1.0's RESET
        {"factory-reset 2 except-id", "factoryReset(id 2, 0x01)"},
        {"factory-reset 3 except-id-and-baud", "factoryReset(id 3, 0x02)"},
        {"clear 1", "clearMultiTurn(id 1)"},
        {"sync-read present_position 1 2 3", "GroupSyncRead(addr 132, len 4, ids 1 2 3).txPacket"},
        {"sync-write goal_position 1=1000 2=2000 3=3000",
         "GroupSyncWrite(addr 116, len 4, 1=1000 2=2000 3=3000).txPacket"},
        {"bulk-read 1:present_position 2:present_current", "GroupBulkRead(1:132/4, 2:126/2).txPacket"},
        {"bulk-read 1:132:4 2:present_current:2", "GroupBulkRead(1:132/4, 2:126/2).txPacket"},
        {"bulk-write 1:goal_position=100 2:goal_position=200",
         "GroupBulkWrite(1:116=100, 2:116=200).txPacket"},
    };
    for (auto [record, call] : cases) {
        ASSERT_TRUE(sdk().count(call)) << call;
        EXPECT_EQ(encode_ok(record), sdk().at(call)) << record;
    }
}

// e-manual protocol2.md's worked examples for what the SDK file does not hold.
TEST(RawDxl2, RecordsGiveTheManualsExamples) {
    // Fast Sync Read of present_position (132, 4) from ids 3, 7, 4.
    EXPECT_EQ(encode_ok("fast-sync-read present_position 3 7 4"),
              hex("FF FF FD 00 FE 0A 00 8A 84 00 04 00 03 07 04 20 F2"));
    // Fast Bulk Read: id 3 132/4, id 7 124/2, id 4 146/1 (the e-manual prints the fast sync
    // read's CRC under this one; DA 2D is the CRC of its own bytes, dxl2_test.cpp).
    EXPECT_EQ(encode_ok("fast-bulk-read 3:present_position 7:present_pwm 4:present_temperature"),
              hex("FF FF FD 00 FE 12 00 9A 03 84 00 04 00 07 7C 00 02 00 04 92 00 01 00 DA 2D"));
    // Bulk Read: id 1 144/2, id 2 146/1.
    EXPECT_EQ(encode_ok("bulk-read 1:present_input_voltage 2:present_temperature"),
              hex("FF FF FD 00 FE 0D 00 92 01 90 00 02 00 02 92 00 01 00 1A 05"));
    // Bulk Write: id 1 address 32 (2 bytes) = 160, id 2 address 31 (1 byte) = 80.
    EXPECT_EQ(encode_ok("bulk-write 1:max_voltage_limit=160 2:temperature_limit=80"),
              hex("FF FF FD 00 FE 10 00 93 01 20 00 02 00 A0 00 02 1F 00 01 00 50 B7 68"));
    // Control Table Backup, store and restore (restore's CRC: dxl2_test.cpp).
    EXPECT_EQ(encode_ok("backup 1 store"), hex("FF FF FD 00 01 08 00 20 01 43 54 52 4C 16 F5"));
    EXPECT_EQ(encode_ok("backup 1 restore"), hex("FF FF FD 00 01 08 00 20 02 43 54 52 4C 9E F5"));
    // Factory reset except id, id 1.
    EXPECT_EQ(encode_ok("factory-reset 1 except-id"), hex("FF FF FD 00 01 04 00 06 01 A1 E6"));
    // Sync Read of 132/4 from ids 1, 2.
    EXPECT_EQ(encode_ok("sync-read 132 1 2"), hex("FF FF FD 00 FE 09 00 82 84 00 04 00 01 02 CE FA"));
}

TEST(RawDxl2, RefusesWhatTheServoOrProtocolCannotTake) {
    EXPECT_NE(encode_err("write 1 present_position 5").find("read-only"), std::string::npos);
    EXPECT_NE(encode_err("write 1 torque_enable 2").find("outside its range 0..1"), std::string::npos);
    EXPECT_NE(encode_err("read 1 nonsense").find("'nonsense' is not a XM430-W350 register"),
              std::string::npos);
    // 133 is inside present_position, not where a register starts.
    EXPECT_NE(encode_err("read 1 133").find("not a XM430-W350 register"), std::string::npos);
    // The XM430-W350's table ends at indirect_data_56 (661, 1 byte): 662 bytes; 655 + 8 = 663.
    EXPECT_NE(encode_err("read 1 indirect_data_50 8").find("runs past the end of the XM430-W350 table (662 bytes)"),
              std::string::npos);
    EXPECT_EQ(encode("read 1 indirect_data_50 7").error, "");
    EXPECT_NE(encode_err("ping 253").find("not a Protocol 2.0 id"), std::string::npos);
    EXPECT_NE(encode_err("sync-read present_position 1 253").find("not a Protocol 2.0 id"),
              std::string::npos);
    EXPECT_NE(encode_err("factory-reset 254").find("ignore a broadcast factory reset"), std::string::npos);
    EXPECT_NE(encode_err("sync-read present_position 1 2 1").find("id 1 is named twice"), std::string::npos);
    EXPECT_NE(encode_err("bulk-read 4:present_position 4:present_current").find("id 4 is named twice"),
              std::string::npos);
    EXPECT_NE(encode_err("bulk-write 1:goal_position=5 2:present_current=1").find("id 2: present_current"),
              std::string::npos);
    EXPECT_NE(encode_err("sync-write goal_position 1=5000000").find("id 1: goal_position = 5000000"),
              std::string::npos);
    EXPECT_NE(encode_err("joint 1 30").find("name the arm with --model"), std::string::npos);
    EXPECT_NE(encode_err("ping 1", Protocol::dynamixel2, "RX-64").find("RX-64 speaks Protocol 1"),
              std::string::npos);
    EXPECT_NE(encode_err("ping 1", Protocol::dynamixel2, "").find("give --servo"), std::string::npos);
    // 113 entries of 9 bytes (id, address 2, length 2, data 4) are 1017 parameter bytes: with
    // header, id, LEN, instruction and CRC 1027 bytes, above the 1024 of one packet.
    std::string big = "bulk-write";
    for (int id = 0; id < 113; ++id) big += " " + std::to_string(id) + ":goal_position=1";
    EXPECT_NE(encode_err(big).find("longer than 1024 bytes"), std::string::npos);
    big.resize(big.rfind(' '));  // 112 entries: 1018 bytes, one packet
    EXPECT_EQ(encode(big).error, "");
}

TEST(RawDxl1, RegistryServoRecordsAndHandWorkedChecksums) {
    // AX-12A present_position 36 (0x24), 2 bytes (e-manual ax-12a.md): FF FF 01 04 02 24 02 CKS,
    // CKS = ~(01 + 04 + 02 + 24 + 02) = ~0x2D = 0xD2.
    auto r = encode("read 1 present_position", Protocol::dynamixel1, "AX-12A");
    EXPECT_EQ(r.error, "");
    EXPECT_EQ(r.bytes, hex("FF FF 01 04 02 24 02 D2"));
    // AX-12A goal_position 30 (0x1E) = 512 (00 02): ~(01 + 05 + 03 + 1E + 00 + 02) = ~0x29 = 0xD6.
    r = encode("write 1 goal_position 512", Protocol::dynamixel1, "AX-12A");
    EXPECT_EQ(r.bytes, hex("FF FF 01 05 03 1E 00 02 D6"));
    // The MX-28's Bulk Read example (e-manual mx-28.md): goal_position (30) of id 1 and
    // present_position (36) of id 2, 2 bytes each.
    r = encode("bulk-read 1:goal_position 2:present_position", Protocol::dynamixel1, "MX-28");
    EXPECT_EQ(r.error, "");
    EXPECT_EQ(r.bytes, hex("FF FF FE 09 92 00 02 01 1E 02 02 24 1D"));
}

TEST(RawDxl1, Protocol2CommandsAreNamedAsSuch) {
    for (const char* record : {"fast-sync-read present_position 1 2", "sync-read present_position 1",
                               "fast-bulk-read 1:present_position", "bulk-write 1:goal_position=5",
                               "reboot 1", "clear 1", "backup 1 store"}) {
        const std::string e = encode_err(record, Protocol::dynamixel1, "AX-12A");
        EXPECT_NE(e.find("is a Protocol 2.0 instruction"), std::string::npos) << record << ": " << e;
    }
    EXPECT_NE(encode_err("ping all", Protocol::dynamixel1, "AX-12A").find("broadcast PING"),
              std::string::npos);
    EXPECT_NE(encode_err("factory-reset 1 except-id", Protocol::dynamixel1, "AX-12A").find("resets everything"),
              std::string::npos);
    EXPECT_NE(encode_err("ping 1", Protocol::dynamixel1, "XM430-W350").find("speaks Protocol 2"),
              std::string::npos);
    // The arm's own path (ai-arm, RX-64s) says the same.
    Command c;
    ASSERT_FALSE(motion::parse_command("fast-sync-read present_position 1 2", false, c));
    motion::Bytes out;
    auto e = motion::encode(*builtin_model("ai-arm"), c, out);
    ASSERT_TRUE(e);
    EXPECT_NE(e->find("Protocol 2.0 instruction"), std::string::npos) << *e;
    EXPECT_TRUE(out.empty());
}

TEST(RawDc, WithoutAnArm) {
    // DC joint READ of controller 3 (docs/dc-protocol.md): FF FF 03 02 01 CKS, ~(03+02+01) = F9.
    auto r = encode("read 3", Protocol::dc, "");
    EXPECT_EQ(r.error, "");
    EXPECT_EQ(r.bytes, hex("FF FF 03 02 01 F9"));
    EXPECT_NE(encode_err("sync-read present_position 1", Protocol::dc, "").find("not part of the DC"),
              std::string::npos);
}

TEST(RawParse, NewRecordsRoundTripAndBadOnesAreNamed) {
    for (const char* r : {"ping all", "sync-read present_position 1 2 3", "fast-sync-read 132 4 5",
                          "bulk-read 1:present_position 2:126:2", "fast-bulk-read 3:132",
                          "bulk-write 1:goal_position=100 2:116=-5", "reboot 1", "clear 254",
                          "factory-reset 1 all", "factory-reset 2 except-id",
                          "factory-reset 3 except-id-and-baud", "backup 1 store", "backup 2 restore"}) {
        Command c, back;
        ASSERT_FALSE(motion::parse_command(r, false, c)) << r;
        EXPECT_EQ(motion::to_record(c, false), r);
        ASSERT_FALSE(motion::parse_command(motion::to_record(c, false), false, back));
        EXPECT_EQ(back, c) << r;
    }
    const std::pair<const char*, const char*> bad[] = {
        {"sync-read present_position", "takes REG ID ..."},
        {"bulk-read 1", "'1' is not ID:REG[:LEN]"},
        {"bulk-read 1:present_position:0", "is not ID:REG[:LEN]"},
        {"bulk-write 1:goal_position", "is not ID:REG=VALUE"},
        {"bulk-write 1:=5", "is not ID:REG=VALUE"},
        {"factory-reset 1 everything", "'everything' is not what a factory reset keeps"},
        {"backup 1 save", "'save' is not store or restore"},
        {"backup 254 store", "is not a device id"},
        {"ping 254", "is not a device id"},
        {"reboot", "takes ID"},
    };
    for (auto [record, message] : bad) {
        Command c;
        auto e = motion::parse_command(record, false, c);
        ASSERT_TRUE(e) << record;
        EXPECT_NE(e->find(message), std::string::npos) << record << ": " << *e;
    }
}
