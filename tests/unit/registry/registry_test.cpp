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

// Return Delay Time, e-manual (control_table_return_delay_time.md): 2 us per unit, 0 ~ 254, so
// 250 (the default) is 500 us and the longest any servo waits is 254 x 2 = 508 us.
TEST(Registry, ReturnDelaysOfTheEmanual) {
    EXPECT_DOUBLE_EQ(*return_delay_us(*find_servo("XM430-W350"), 250), 500.0);
    EXPECT_DOUBLE_EQ(*return_delay_us(*find_servo("AX-12A"), 1), 2.0);
    EXPECT_DOUBLE_EQ(longest_return_delay_us(), 508.0);
}

// Baud rates as the e-manual's tables give them, worked by hand: the X-series include
// (control_table_baudrate_2.md) lists 0 ~ 7 up to 4.5M except on the XL330 (0 ~ 6); the XL-320's
// page its own four; Protocol 1.0 servos run at 2,000,000 / (value + 1), integer division, with
// the MX's 250 ~ 252 listed above 2 Mbps.
TEST(Registry, BaudRatesOfTheEmanual) {
    const ServoModel& xm = *find_servo("XM430-W350");
    EXPECT_EQ(xm.baud_of(3), 1'000'000);
    EXPECT_EQ(xm.baud_of(7), 4'500'000);
    EXPECT_EQ(xm.baud_of(1), 57'600);
    EXPECT_FALSE(xm.baud_of(8));  // outside the table, and a 2.0 model has no formula
    EXPECT_EQ(xm.baud_value_for(4'500'000), 7);
    EXPECT_EQ(xm.baud_value_for(57'600), 1);
    EXPECT_FALSE(xm.baud_value_for(250'000));  // nearest are 115,200 and 1M: far more than 3 % off

    const ServoModel& xl330 = *find_servo("XL330-M288");
    EXPECT_FALSE(xl330.baud_of(7));
    EXPECT_EQ(xl330.baud_of(6), 4'000'000);
    EXPECT_FALSE(xl330.baud_value_for(4'500'000));

    const ServoModel& xl320 = *find_servo("XL-320");
    EXPECT_EQ(xl320.baud_of(0), 9'600);
    EXPECT_EQ(xl320.baud_of(3), 1'000'000);

    const ServoModel& rx = *find_servo("RX-64");
    EXPECT_EQ(rx.baud_clock, 2'000'000);
    EXPECT_EQ(rx.baud_of(34), 57'142);           // 2,000,000 / 35 = 57,142.86: integer division
    EXPECT_EQ(rx.baud_of(1), 1'000'000);
    EXPECT_EQ(rx.baud_of(207), 9'615);           // 2,000,000 / 208
    EXPECT_EQ(rx.baud_value_for(57'600), 34);    // 57,600 is 0.8 % above 57,142
    EXPECT_EQ(rx.baud_value_for(9'600), 207);
    EXPECT_EQ(rx.baud_value_for(115'200), 16);   // 117,647: 2.1 % off, within 3 %
    EXPECT_FALSE(rx.baud_of(256));               // not a value of the 1-byte register

    const ServoModel& mx = *find_servo("MX-28");
    EXPECT_EQ(mx.baud_of(250), 2'250'000);  // the list, not 2,000,000 / 251
    EXPECT_EQ(mx.baud_of(252), 3'000'000);
    EXPECT_EQ(mx.baud_value_for(3'000'000), 252);
    EXPECT_EQ(mx.baud_value_for(2'000'000), 0);
}

// Operating modes as each page's include lists them: control_table_opmode_six_2.md (XM430)
// has 0, 1, 3, 4, 5, 16; the XL430's operating_mode_xl.md and the MX-28(2.0)'s
// control_table_mx_opmode_2.md have no current modes (0, 5).
TEST(Registry, OperatingModesOfTheEmanual) {
    const ServoModel& xm = *find_servo("XM430-W350");
    ASSERT_TRUE(xm.mode(4));
    EXPECT_EQ(xm.mode(4)->name, "extended_position");
    EXPECT_EQ(xm.mode(4)->goal, "goal_position");
    EXPECT_FALSE(xm.mode(4)->position_limits);
    ASSERT_TRUE(xm.mode(3));
    EXPECT_EQ(xm.mode(3)->name, "position");
    EXPECT_TRUE(xm.mode(3)->position_limits);
    EXPECT_EQ(xm.mode(0)->goal, "goal_current");
    EXPECT_EQ(xm.mode(5)->name, "current_based_position");
    EXPECT_EQ(xm.mode(16)->goal, "goal_pwm");
    EXPECT_EQ(xm.mode(2), nullptr);
    EXPECT_EQ(xm.operating_modes.size(), 6u);

    const ServoModel& xl430 = *find_servo("XL430-W250");
    EXPECT_EQ(xl430.mode(0), nullptr);
    EXPECT_EQ(xl430.mode(5), nullptr);
    EXPECT_EQ(xl430.mode(1)->goal, "goal_velocity");
    EXPECT_EQ(find_servo("MX-28(2.0)")->mode(0), nullptr);
    EXPECT_EQ(find_servo("MX-64(2.0)")->mode(0)->goal, "goal_current");
    EXPECT_TRUE(find_servo("XL-320")->operating_modes.empty());  // control_mode, not operating_mode
    EXPECT_TRUE(find_servo("RX-64")->operating_modes.empty());
}

// The goal registers' write-time bounds (the pages' "-Velocity Limit(44) ~ Velocity Limit(44)").
TEST(Registry, GoalRegistersBoundedByLimits) {
    const ServoModel& xm = *find_servo("XM430-W350");
    EXPECT_EQ(xm.find("goal_velocity")->limit, "velocity_limit");
    EXPECT_EQ(xm.find("goal_current")->limit, "current_limit");
    EXPECT_EQ(xm.find("goal_pwm")->limit, "pwm_limit");
    const Register& goal = *xm.find("goal_position");
    EXPECT_EQ(goal.limit, "");
    EXPECT_EQ(goal.limit_min, "min_position_limit");
    EXPECT_EQ(goal.limit_max, "max_position_limit");
    EXPECT_EQ(xm.find("profile_velocity")->limit, "");
    // Protocol 1.0: a goal outside the angle limits sets a status bit; the file names no bound.
    const Register& rx_goal = *find_servo("RX-64")->find("goal_position");
    EXPECT_EQ(rx_goal.limit_min, "");
    EXPECT_EQ(rx_goal.limit_max, "");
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

// A model with the keys of baud rates, operating modes and limits, for the refusals below.
constexpr std::string_view kModesModel = R"(
name = "TEST-2"
model_number = 9998
protocol = 2
source = "hand-made"
eeprom_lock = "torque_enable"
conversion.velocity_rpm_per_unit = 0.229
baud_rates = { 0 = 9600, 1 = 57600 }
operating_modes = [
  { value = 1, name = "velocity", goal = "goal_velocity" },
]
registers = [
  { name = "baud_rate", address = 8, size = 1, access = "RW", area = "eeprom", default = 1, min = 0, max = 7, unit = "none" },
  { name = "operating_mode", address = 11, size = 1, access = "RW", area = "eeprom", default = 1, min = 0, max = 16, unit = "none" },
  { name = "velocity_limit", address = 44, size = 4, access = "RW", area = "eeprom", default = 350, min = 0, max = 1023, unit = "velocity" },
  { name = "goal_velocity", address = 104, size = 4, access = "RW", area = "ram", min = -1023, max = 1023, unit = "velocity", encoding = "signed", limit = "velocity_limit" },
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

std::string modes_with(std::string_view from, std::string_view to) {
    std::string t(kModesModel);
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
}

bool says(const std::string& error, std::string_view what) {
    return error.find(what) != std::string::npos;
}

TEST(Registry, RefusesBadBaudModeAndLimitKeys) {
    ASSERT_EQ(error_of(std::string(kModesModel)), "");
    const ServoModel good = parse_servo_toml(kModesModel, "test.toml", units());
    EXPECT_EQ(good.baud_of(1), 57'600);
    EXPECT_EQ(good.mode(1)->goal, "goal_velocity");
    EXPECT_EQ(good.find("goal_velocity")->limit, "velocity_limit");
    const std::string missing_limit = error_of(modes_with("limit = \"velocity_limit\"", "limit = \"speed_limit\""));
    EXPECT_TRUE(says(missing_limit, "register goal_velocity: 'limit' names 'speed_limit'")) << missing_limit;
    EXPECT_TRUE(says(error_of(modes_with("limit = \"velocity_limit\"", "limit_min = \"velocity_limit\"")),
                     "'limit_min' and 'limit_max' go together"));
    EXPECT_TRUE(says(error_of(modes_with("1 = 57600", "8 = 57600")), "baud_rates.8: value 8 is outside baud_rate's range 0..7"));
    EXPECT_TRUE(says(error_of(modes_with("1 = 57600", "1 = \"fast\"")), "baud_rates.1: the rate must be a positive integer"));
    EXPECT_TRUE(says(error_of(modes_with("{ 0 = 9600", "{ x = 9600")), "baud_rates.x: the key is not a baud_rate value"));
    EXPECT_TRUE(says(error_of(modes_with("value = 1,", "value = 17,")), "operating mode 17: value is outside operating_mode's range 0..16"));
    EXPECT_TRUE(says(error_of(modes_with("goal = \"goal_velocity\"", "goal = \"goal_speed\"")), "goal 'goal_speed' is not a register"));
    EXPECT_TRUE(says(error_of(modes_with("name = \"velocity\"", "name = \"wheel\"")), "unknown mode name 'wheel'"));
    EXPECT_TRUE(says(error_of(modes_with("goal = \"goal_velocity\" },", "goal = \"goal_velocity\" },\n  { value = 1, name = \"pwm\", goal = \"goal_velocity\" },")),
                     "operating mode 1: listed twice"));
    EXPECT_TRUE(says(error_of(modes_with("protocol = 2", "protocol = 2\nbaud_clock = -5")), "'baud_clock' must be a positive integer"));
    EXPECT_TRUE(says(error_of(modes_with("protocol = 2", "protocol = 2\nno_load_speed = { rpm = 0, volts = 12 }")),
                     "'no_load_speed' must be { rpm = R, volts = V }, both positive"));
}

// Bit flags as the Shutdown include (control_table_shutdown.md) and the XL-320 page list them: the
// X series' Shutdown default 52 is overheating, electrical shock and overload; bit 3 is the motor
// encoder on an XM430 but unnamed on an XL330; the 1.0 models' Alarm LED default 36 is
// overheating and overload; the XL-320's Shutdown bits are its own (0 overload, 1 overheating).
TEST(Registry, FlagsOfTheEmanual) {
    const auto flags = [](const char* model, const char* reg, int64_t value) {
        return flag_text(*find_servo(model)->find(reg), value);
    };
    EXPECT_EQ(flags("XM430-W350", "shutdown", 52), "overheating|electrical_shock|overload");
    EXPECT_EQ(flags("XM430-W350", "hardware_error_status", 0x08), "motor_encoder");
    EXPECT_EQ(flags("XL330-M288", "hardware_error_status", 0x08), "bit3");
    EXPECT_EQ(flags("AX-12A", "alarm_led", 36), "overheating|overload");
    EXPECT_EQ(flags("RX-64", "shutdown", 0x40), "instruction");
    EXPECT_EQ(flags("XL-320", "shutdown", 3), "overload|overheating");
    EXPECT_EQ(flags("MX-28(2.0)", "hardware_error_status", 0), "none");
}

// No Load Speed, as the pages' specification tables give it: AX-12A 59 rpm at 12 V (ax-12a.md),
// RX-64 64 rpm at 18.5 V (rx-64.md), MX-106 45 rpm at 12 V (the MX data file of the e-manual).
TEST(Registry, NoLoadSpeedsOfTheEmanual) {
    EXPECT_DOUBLE_EQ(find_servo("AX-12A")->no_load_rpm, 59);
    EXPECT_DOUBLE_EQ(find_servo("AX-12A")->no_load_volts, 12);
    EXPECT_DOUBLE_EQ(find_servo("RX-64")->no_load_rpm, 64);
    EXPECT_DOUBLE_EQ(find_servo("RX-64")->no_load_volts, 18.5);
    EXPECT_DOUBLE_EQ(find_servo("MX-106")->no_load_rpm, 45);
}

// The MX series' Protocol 1.0 facts (data/servos/MX-28.toml cites docs/en/dxl/protocol1.md and the
// angle-limit include): BULK_READ answered and the multi-turn mode at both angle limits 4095 with
// goals -28,672 ~ 28,672; the AX and RX have neither, nor has the 2.0 firmware of the MX.
TEST(Registry, BulkReadAndMultiTurnOfTheMx10) {
    for (const char* mx : {"MX-28", "MX-64", "MX-106"}) {
        const ServoModel* m = find_servo(mx);
        ASSERT_NE(m, nullptr) << mx;
        EXPECT_TRUE(m->bulk_read) << mx;
        ASSERT_TRUE(m->multi_turn) << mx;
        EXPECT_EQ(m->multi_turn->angle_limits, 4095) << mx;
        EXPECT_EQ(m->multi_turn->goal_min, -28672) << mx;
        EXPECT_EQ(m->multi_turn->goal_max, 28672) << mx;
    }
    for (const char* other : {"AX-12A", "AX-18A", "RX-24F", "RX-28", "RX-64", "MX-28(2.0)"}) {
        EXPECT_FALSE(find_servo(other)->bulk_read) << other;
        EXPECT_FALSE(find_servo(other)->multi_turn) << other;
    }
    EXPECT_TRUE(says(error_of(modes_with("protocol = 2", "protocol = 2\nbulk_read = true")),
                     "'bulk_read' is for Protocol 1.0 models"));
    EXPECT_TRUE(says(error_of(modes_with("protocol = 2", "protocol = 2\nbulk_read = 1")), "'bulk_read' must be true or false"));
    EXPECT_TRUE(says(error_of(modes_with("protocol = 2", "protocol = 2\nmulti_turn = { angle_limits = 4095, goal_min = 0, goal_max = 1 }")),
                     "'multi_turn' but no register cw_angle_limit"));
    EXPECT_TRUE(says(error_of(modes_with("protocol = 2", "protocol = 2\nmulti_turn = { angle_limits = 4095 }")),
                     "'multi_turn' must be { angle_limits = L, goal_min = A, goal_max = B }"));
}

TEST(Registry, RefusesBadFilesNamingTheProblem) {
    EXPECT_EQ(error_of(std::string(kGoodModel)), "");
    EXPECT_NE(error_of(with("address = 116", "address = 7")).find("overlaps id"), std::string::npos);
    const auto with_flags = [](std::string_view flags) {
        return with("max = 252, unit = \"none\" }", std::string("max = 252, unit = \"none\", flags = ") + std::string(flags) + " }");
    };
    EXPECT_EQ(error_of(with_flags("{ 0 = \"a\", 7 = \"b\" }")), "");
    EXPECT_NE(error_of(with_flags("{ 8 = \"overload\" }")).find("flags.8: not a bit of a 1-byte register"), std::string::npos);
    EXPECT_NE(error_of(with_flags("{ 1 = \"Overload\" }")).find("flags.1: the name must be snake_case"), std::string::npos);
    EXPECT_NE(error_of(with_flags("{ 1 = \"a\", 2 = \"a\" }")).find("flags: 'a' names bits 1 and 2"), std::string::npos);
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
