// The RX-64 control table against the ROBOTIS e-manual (emanual.robotis.com/docs/en/dxl/rx/rx-64):
// addresses, sizes, access and initial values checked one by one from that page's two tables.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "arm/protocol/control_table.hpp"
#include "arm/registry/registry.hpp"

using namespace arm::dxl;

TEST(ControlTable, EmanualRows) {
    struct Row {
        int address, size;
        const char* name;
        bool rw;
        int initial;  // -1 = "-" in the e-manual
    };
    // Transcribed from the e-manual's "Control Table of EEPROM Area" and "... RAM Area".
    const Row rows[] = {
        {0, 2, "Model Number", false, 64},     {2, 1, "Firmware Version", false, -1},
        {3, 1, "ID", true, 1},                 {4, 1, "Baud Rate", true, 34},
        {5, 1, "Return Delay Time", true, 250}, {6, 2, "CW Angle Limit", true, 0},
        {8, 2, "CCW Angle Limit", true, 1023}, {11, 1, "Temperature Limit", true, 80},
        {12, 1, "Min Voltage Limit", true, 60}, {13, 1, "Max Voltage Limit", true, 190},
        {14, 2, "Max Torque", true, 1023},     {16, 1, "Status Return Level", true, 2},
        {17, 1, "Alarm LED", true, 36},        {18, 1, "Shutdown", true, 36},
        {24, 1, "Torque Enable", true, 0},     {25, 1, "LED", true, 0},
        {26, 1, "CW Compliance Margin", true, 1}, {27, 1, "CCW Compliance Margin", true, 1},
        {28, 1, "CW Compliance Slope", true, 32}, {29, 1, "CCW Compliance Slope", true, 32},
        {30, 2, "Goal Position", true, -1},    {32, 2, "Moving Speed", true, -1},
        {34, 2, "Torque Limit", true, 1023},   {36, 2, "Present Position", false, -1},
        {38, 2, "Present Speed", false, -1},   {40, 2, "Present Load", false, -1},
        {42, 1, "Present Voltage", false, -1}, {43, 1, "Present Temperature", false, -1},
        {44, 1, "Registered Instruction", false, 0}, {46, 1, "Moving", false, 0},
        {47, 1, "Lock", true, 0},              {48, 2, "Punch", true, 32},
    };
    EXPECT_EQ(rx64_control_table().size(), std::size(rows));
    for (const auto& row : rows) {
        const Register* r = find_register(row.name);
        ASSERT_NE(r, nullptr) << row.name;
        EXPECT_EQ(r->address, row.address) << row.name;
        EXPECT_EQ(r->size, row.size) << row.name;
        EXPECT_EQ(r->access == Access::read_write, row.rw) << row.name;
        EXPECT_EQ(r->area, row.address < 24 ? Area::eeprom : Area::ram) << row.name;
        if (row.initial >= 0) {
            ASSERT_TRUE(r->default_value.has_value()) << row.name;
            EXPECT_EQ(*r->default_value, row.initial) << row.name;
        } else {
            EXPECT_FALSE(r->default_value.has_value()) << row.name;
        }
    }
}

// The ranges, from the e-manual's register descriptions as read for this test (the RX-64 page's
// includes, _includes/en/dxl/control_table_*.md, and the page's Specifications table), not from
// data/servos/RX-64.toml: the encoder checks a write against exactly these.
TEST(ControlTable, EmanualRanges) {
    struct Range {
        const char* name;
        int min, max;
    };
    const Range ranges[] = {
        {"id", 0, 253},                  // ID include: 0 ~ 253 (0xFD); 254 is broadcast
        {"baud_rate", 1, 255},           // 1 = 1 Mbps, the Specifications' fastest; 0 (2 M) is MX only
        {"return_delay_time", 0, 254},   // 0 ~ 254, 2 us
        {"cw_angle_limit", 0, 1023},     // as Goal Position
        {"temperature_limit", 0, 100},   // 0 ~ 100, about 1 degC
        {"max_torque", 0, 1023},         // 0 ~ 1,023 (0x3FF)
        {"alarm_led", 0, 127},           // bit 7 is 0
        {"cw_compliance_slope", 0, 254}, // seven steps over 0 ~ 254
        {"goal_position", 0, 1023},      // 0 ~ 1,023 (0x3FF)
        {"moving_speed", 0, 2047},       // joint mode 0 ~ 1,023; wheel mode 0 ~ 2,047 (0x7FF)
    };
    for (const auto& r : ranges) {
        const Register& reg = *find_register(r.name);
        EXPECT_FALSE(check_write_value(reg, r.min)) << r.name;
        EXPECT_FALSE(check_write_value(reg, r.max)) << r.name;
        EXPECT_TRUE(check_write_value(reg, r.min - 1)) << r.name;
        EXPECT_TRUE(check_write_value(reg, r.max + 1)) << r.name;
    }
    EXPECT_TRUE(check_write_value(*find_register("temperature_limit"), 120)) << "issue 12's example";
}

// The compile-time names (generated from data/servos/RX-64.toml by cmake/Rx64Registers.cmake)
// and the registry's reading of the same file agree.
TEST(ControlTable, GeneratedConstantsAreTheTable) {
    const std::pair<const char*, int> named[] = {
        {"id", addr::id}, {"baud_rate", addr::baud_rate}, {"goal_position", addr::goal_position},
        {"moving_speed", addr::moving_speed}, {"present_position", addr::present_position},
        {"moving", addr::moving}, {"lock", addr::lock}, {"punch", addr::punch},
        {"torque_enable", addr::torque_enable}, {"status_return_level", addr::status_return_level},
    };
    for (const auto& [name, address] : named) EXPECT_EQ(find_register(name)->address, address) << name;
    const auto table = rx64_control_table();
    EXPECT_EQ(table.back().address + table.back().size, int(kRx64TableSize));
    EXPECT_EQ(*find_register("model_number")->default_value, kRx64ModelNumber);
    for (const auto& r : table) EXPECT_EQ(r.area == Area::eeprom, r.address < addr::ram_start) << r.name;
    EXPECT_EQ(units::position_max, find_register("goal_position")->max);
    // The 1.0 baud formula's clock is the file's baud_clock, as the registry reads it too.
    EXPECT_EQ(units::baud_clock, arm::registry::find_servo("RX-64")->baud_clock);
    EXPECT_EQ(format_unit(*find_register("baud_rate"), 34), "57142 bit/s");  // 2,000,000 / 35
}

TEST(ControlTable, Lookup) {
    EXPECT_EQ(resolve_register("goal_position")->address, 30);
    EXPECT_EQ(resolve_register("30")->name, "goal_position");
    EXPECT_EQ(resolve_register("0x20")->name, "moving_speed");
    EXPECT_EQ(resolve_register("31"), nullptr);  // high byte of goal_position
    EXPECT_EQ(register_covering(31)->name, "goal_position");
    EXPECT_EQ(register_covering(10), nullptr);   // reserved
    EXPECT_EQ(resolve_register("bogus"), nullptr);
}

TEST(ControlTable, WriteChecks) {
    const Register& goal = *find_register("goal_position");
    EXPECT_FALSE(check_write_value(goal, 1023));
    EXPECT_TRUE(check_write_value(goal, 1024));
    EXPECT_TRUE(check_write_value(goal, -1));
    EXPECT_TRUE(check_write_value(*find_register("present_position"), 0));
    EXPECT_TRUE(check_write_value(*find_register("punch"), 31));
    const TableImage factory = known_image(rx64_default_memory(1));  // goal_position 0
    const uint8_t ok[] = {0x00, 0x02, 0x64, 0x00};  // goal 512, speed 100
    EXPECT_FALSE(check_write(30, ok, factory));
    // One byte of goal_position: checked on the value it leaves with the other byte as it is.
    const uint8_t half[] = {0x03};
    EXPECT_FALSE(check_write(30, half, factory));  // 0x0003
    EXPECT_FALSE(check_write(31, half, factory));  // 0x0300 = 768
    const uint8_t four[] = {0x04};
    EXPECT_TRUE(check_write(31, four, factory));   // 0x0400 = 1024: out of range
    TableImage unknown = factory;
    unknown[30].reset();
    EXPECT_TRUE(check_write(31, half, unknown)) << "the low byte is unknown: the value cannot be checked";
    const uint8_t big[] = {0x00, 0x04};
    EXPECT_TRUE(check_write(30, big, factory));   // 1024
    const uint8_t ro[] = {0x00, 0x00};
    EXPECT_TRUE(check_write(36, ro, factory));    // present_position is read-only
    EXPECT_TRUE(check_write(37, half, factory));  // its high byte too
    EXPECT_TRUE(check_write(10, half, factory));  // reserved
    EXPECT_TRUE(check_write(49, ok, factory));    // past the table
}

TEST(ControlTable, TouchedRegistersComposeTheValueAWriteLeaves) {
    TableImage before = known_image(rx64_default_memory(1));
    before[30] = 0x10;  // goal_position 0x0210 = 528
    before[31] = 0x02;
    std::vector<TouchedRegister> t;
    const uint8_t data[] = {0x01, 0x64};  // high byte of goal_position, low byte of moving_speed
    ASSERT_FALSE(touched_registers(31, data, before, t));
    ASSERT_EQ(t.size(), 2u);
    EXPECT_EQ(t[0].reg->name, "goal_position");
    EXPECT_EQ(t[0].value, 0x0110);
    EXPECT_FALSE(t[0].whole);
    EXPECT_EQ(t[1].reg->name, "moving_speed");
    EXPECT_EQ(t[1].value, 0x0064);  // its high byte as before (0)
    // The registers arm-send checks, and the ones it refuses, are marked in the table.
    EXPECT_EQ(find_register("goal_position")->safety, Safety::limited);
    EXPECT_EQ(find_register("ccw_angle_limit")->safety, Safety::limited);
    EXPECT_EQ(find_register("id")->safety, Safety::addressing);
    EXPECT_EQ(find_register("led")->safety, Safety::none);
}

TEST(ControlTable, Units) {
    const Register& goal = *find_register("goal_position");
    EXPECT_EQ(format_unit(goal, 512), "150.1 deg");  // 512 × 300/1023 = 150.15
    EXPECT_EQ(format_unit(*find_register("moving_speed"), 100), "11.1 rpm");
    EXPECT_EQ(format_unit(*find_register("moving_speed"), 0), "full speed");
    EXPECT_EQ(format_unit(*find_register("present_voltage"), 148), "14.8 V");
    EXPECT_EQ(format_unit(*find_register("baud_rate"), 1), "1000000 bit/s");
    EXPECT_EQ(format_unit(*find_register("present_load"), 1024 + 512), "CW 50.0 %");
}

TEST(ControlTable, DefaultMemory) {
    auto m = rx64_default_memory(7);
    EXPECT_EQ(m[0] | (m[1] << 8), 64);
    EXPECT_EQ(m[3], 7);
    EXPECT_EQ(m[4], 34);
    EXPECT_EQ(m[8] | (m[9] << 8), 1023);
    EXPECT_EQ(m[34] | (m[35] << 8), m[14] | (m[15] << 8));  // torque limit = max torque
    EXPECT_EQ(m[48], 32);
    EXPECT_EQ(m[24], 0);
}

// armkit-protocols(7) lists the same table: every register's address, size and name on one row.
TEST(ControlTable, ManPageInStep) {
    const char* src = std::getenv("ARM_SRC");
    std::ifstream in(std::string(src ? src : ARM_SOURCE_DIR) + "/man/armkit-protocols.7");
    ASSERT_TRUE(in) << "man/armkit-protocols.7";
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (const auto& r : rx64_control_table()) {
        const std::string row = std::to_string(r.address) + "\t" + std::to_string(r.size) + "\t" +
                                std::string(r.name) + "\t" +
                                (r.access == Access::read_only ? "R" : "RW") + "\t" +
                                std::to_string(r.min) + ".." + std::to_string(r.max) + "\t";
        EXPECT_NE(text.find(row), std::string::npos) << "man page row for " << r.name;
    }
}
