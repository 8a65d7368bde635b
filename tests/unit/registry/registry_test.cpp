// The servo registry (registry.hpp): every file of data/servos/ built in and parsed; facts
// checked against the ROBOTIS e-manual as read by hand (not against the files; the RX-64 file,
// which the Protocol 1.0 codec reads, is checked row by row in tests/unit/protocol); values and
// units worked by hand; bad files refused with a message naming the register and the problem; each
// file parsed only when its model is first asked for.
#include "arm/registry/registry.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <set>


namespace arm::registry {
namespace {

std::string source_dir() {
    const char* src = std::getenv("ARM_SRC");
    return src ? src : ARM_SOURCE_DIR;
}

TEST(Registry, EveryFileOfDataServosIsBuiltInAndParses) {
    std::set<std::string> on_disk;
    for (const auto& entry : std::filesystem::directory_iterator(source_dir() + "/data/servos"))
        if (entry.path().extension() == ".toml" && entry.path().filename() != "units.toml")
            on_disk.insert(entry.path().stem().string());
    ASSERT_GE(on_disk.size(), 17u);  // the issue's list: 15 models, the 3 MX in two firmwares
    std::set<std::string> built_in;
    for (const auto& m : servo_models()) {
        std::string stem = m.name;
        if (const auto at = stem.find("(2.0)"); at != std::string::npos) stem.replace(at, 5, "-2.0");
        built_in.insert(stem);
    }
    EXPECT_EQ(built_in, on_disk);
}

TEST(Registry, ModelNumbersAreUnique) {
    std::set<uint16_t> numbers;
    for (const auto& m : servo_models()) EXPECT_TRUE(numbers.insert(m.model_number).second) << m.name;
}

// Read from the e-manual's pages (docs/en/dxl/x/xm430-w350.md, rx/rx-64.md, x/xl320.md,
// mx/mx-28-2.md) by hand.
TEST(Registry, FactsOfTheEmanual) {
    const ServoModel* xm = find_servo("XM430-W350");
    ASSERT_TRUE(xm);
    EXPECT_EQ(xm->model_number, 1020);
    EXPECT_EQ(xm->protocol, 2);
    EXPECT_EQ(xm->eeprom_lock, EepromLock::torque_enable);
    const Register* goal = xm->find("goal_position");
    ASSERT_TRUE(goal);
    EXPECT_EQ(goal->address, 116);
    EXPECT_EQ(goal->size, 4);
    EXPECT_EQ(xm->find("Present Position")->address, 132);
    EXPECT_EQ(xm->find("torque_enable")->address, 64);
    EXPECT_EQ(xm->find("present_current")->address, 126);
    EXPECT_EQ(xm->find("present_current")->size, 2);
    EXPECT_EQ(xm->find("id")->area, Area::eeprom);
    EXPECT_FALSE(xm->find("present_position")->writable());

    const ServoModel* rx = find_servo("rx-64");
    ASSERT_TRUE(rx);
    EXPECT_EQ(rx->model_number, 64);
    EXPECT_EQ(rx->protocol, 1);
    EXPECT_EQ(rx->eeprom_lock, EepromLock::lock);
    EXPECT_EQ(rx->find("goal_position")->address, 30);
    EXPECT_EQ(rx->find("goal_position")->size, 2);

    ASSERT_TRUE(find_servo("XL-320"));
    EXPECT_EQ(find_servo("XL-320")->model_number, 350);
    // The MX-28 in its Protocol 2.0 firmware, by either spelling; model number 30 (1.0: 29).
    ASSERT_TRUE(find_servo("MX-28(2.0)"));
    EXPECT_EQ(find_servo("MX-28-2.0"), find_servo("MX-28(2.0)"));
    EXPECT_EQ(find_servo("MX-28(2.0)")->model_number, 30);
    EXPECT_EQ(find_servo("MX-28")->model_number, 29);
    EXPECT_EQ(servo_by_number(1020), xm);
    EXPECT_EQ(find_servo("XM430-W999"), nullptr);
}

// A model is parsed when it is first asked for, not with the others: in a process of its own
// (a fresh registry), asking for the RX-64 parses its file and no other, and asking again parses
// nothing more.
TEST(RegistryDeathTest, ParsesAModelOnlyWhenAskedFor) {
    GTEST_FLAG_SET(death_test_style, "threadsafe");  // re-runs this test alone: nothing parsed yet
    EXPECT_EXIT(
        {
            const bool none_before = parsed_model_count() == 0;
            const bool found = find_servo("RX-64") != nullptr && find_servo("rx-64") != nullptr;
            std::exit(none_before && found && parsed_model_count() == 1 ? 0 : 1);
        },
        testing::ExitedWithCode(0), "");
}

TEST(Registry, ValuesAndUnitsByHand) {
    const ServoModel& xm = *find_servo("XM430-W350");
    const Register& current = *xm.find("present_current");
    // 100 x 2.69 mA; two's complement: FF FF is -1.
    EXPECT_DOUBLE_EQ(*physical_value(xm, current, 100), 269.0);
    const uint8_t minus_one[] = {0xFF, 0xFF};
    EXPECT_EQ(decode_value(current, minus_one), -1);
    const Register& position = *xm.find("present_position");
    const uint8_t p2048[] = {0x00, 0x08, 0x00, 0x00};
    EXPECT_EQ(decode_value(position, p2048), 2048);
    EXPECT_NEAR(*physical_value(xm, position, 2048), 180.224, 1e-9);  // 0.088 deg per tick
    EXPECT_FALSE(decode_value(position, minus_one));                 // 2 bytes for a 4-byte register
    const Register& goal = *xm.find("goal_position");
    EXPECT_EQ(encode_value(goal, 2048), (std::vector<uint8_t>{0x00, 0x08, 0x00, 0x00}));
    EXPECT_FALSE(encode_value(goal, goal.max + 1));
    const ServoModel& rx = *find_servo("RX-64");
    // Return delay 250 x 2 us; present speed bit 10 = clockwise, negative.
    EXPECT_DOUBLE_EQ(*physical_value(rx, *rx.find("return_delay_time"), 250), 500.0);
    const Register& speed = *rx.find("present_speed");
    EXPECT_EQ(signed_number(speed, 0x400 | 90), -90);
    EXPECT_NEAR(*physical_value(rx, speed, 0x400 | 90), -90 * 0.111, 1e-12);
    EXPECT_FALSE(physical_value(rx, *rx.find("id"), 3));  // unit none: no physical value
}

constexpr std::string_view kGoodModel = R"(
name = "TEST-1"
model_number = 9999
protocol = 2
source = "hand-made"
eeprom_lock = "torque_enable"
conversion.position_deg_per_tick = 0.088
registers = [
  { name = "id", address = 7, size = 1, access = "RW", area = "eeprom", default = 1, min = 0, max = 252, unit = "none" },
  { name = "goal_position", address = 116, size = 4, access = "RW", area = "ram", min = 0, max = 4095, unit = "position" },
]
)";

std::string error_of(std::string text) {
    try {
        parse_servo_toml(text, "test.toml", units());
    } catch (const RegistryError& e) {
        return e.what();
    }
    return "";
}

std::string with(std::string_view from, std::string_view to) {
    std::string t(kGoodModel);
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
}

TEST(Registry, RefusesBadFilesNamingTheProblem) {
    EXPECT_EQ(error_of(std::string(kGoodModel)), "");
    EXPECT_NE(error_of(with("address = 116", "address = 7")).find("overlaps id"), std::string::npos);
    EXPECT_NE(error_of(with("default = 1,", "default = 300,")).find("register id: default 300 is outside 0..252"),
              std::string::npos);
    EXPECT_NE(error_of(with("unit = \"position\"", "unit = \"furlongs\"")).find("unknown unit 'furlongs'"),
              std::string::npos);
    EXPECT_NE(error_of(with("conversion.position_deg_per_tick = 0.088", "")).find("no conversion.position_deg_per_tick"),
              std::string::npos);
    EXPECT_NE(error_of(with("size = 4", "size = 3")).find("size 3"), std::string::npos);
    EXPECT_NE(error_of(with("max = 252", "max = 256")).find("does not fit 1 bytes"), std::string::npos);
    EXPECT_NE(error_of(with("access = \"RW\", area = \"ram\"", "access = \"W\", area = \"ram\"")).find("access 'W'"),
              std::string::npos);
    EXPECT_NE(error_of(with("protocol = 2", "protocol = 3")).find("protocol 3"), std::string::npos);
    EXPECT_NE(error_of(with("model_number = 9999", "")).find("missing 'model_number'"), std::string::npos);
    EXPECT_NE(error_of(with("registers = [", "registers = [[")).find("test.toml: line"), std::string::npos);
}

}  // namespace
}  // namespace arm::registry
