// arm_sdk_check PTY: ROBOTIS DynamixelSDK, the Protocol 2.0 client most arms use, drives the
// simulated servos of `arm-bus-sim --servos XM430-W350:1-3,XL430-W250:4,XL330-M288:5` (at
// 1 Mbit/s, the simulator's default) as it would drive real ones, and every answer is held to the
// ROBOTIS e-manual. scripts/sdk-check builds this against the SDK named at configure time
// (-DARM_DYNAMIXEL_SDK_DIR, cmake/ArmDynamixelSdk.cmake) and runs it on a paced and an unpaced
// simulator. One line per check, "ok NAME" or "FAIL NAME: what differs"; exit 1 when any fails.
//
// The expected values are transcribed here by hand from the e-manual pages (ROBOTIS-GIT/emanual),
// not read from data/servos/, which is what the simulator itself reads: a wrong transcription
// there shows here as a difference.
#include <dynamixel_sdk.h>

#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <thread>
#include <vector>

namespace {

// ---- the e-manual's facts ------------------------------------------------------------------

// Addresses and sizes, the same on every X-series page (docs/en/dxl/x/xm430-w350.md,
// xl430-w250.md, xl330-m288.md, "Control Table of EEPROM Area" and "... of RAM Area").
struct Reg {
    const char* name;
    uint16_t address;
    uint16_t size;  // [bytes]
};
constexpr Reg kModelNumber{"model_number", 0, 2};
constexpr Reg kId{"id", 7, 1};
constexpr Reg kBaudRate{"baud_rate", 8, 1};
constexpr Reg kReturnDelay{"return_delay_time", 9, 1};
constexpr Reg kOperatingMode{"operating_mode", 11, 1};
constexpr Reg kSecondaryId{"secondary_id", 12, 1};
constexpr Reg kProtocolType{"protocol_type", 13, 1};
constexpr Reg kHomingOffset{"homing_offset", 20, 4};
constexpr Reg kMovingThreshold{"moving_threshold", 24, 4};
constexpr Reg kTemperatureLimit{"temperature_limit", 31, 1};
constexpr Reg kMaxVoltage{"max_voltage_limit", 32, 2};
constexpr Reg kMinVoltage{"min_voltage_limit", 34, 2};
constexpr Reg kPwmLimit{"pwm_limit", 36, 2};
constexpr Reg kVelocityLimit{"velocity_limit", 44, 4};
constexpr Reg kMaxPosition{"max_position_limit", 48, 4};
constexpr Reg kMinPosition{"min_position_limit", 52, 4};
constexpr Reg kShutdown{"shutdown", 63, 1};
constexpr Reg kTorqueEnable{"torque_enable", 64, 1};
constexpr Reg kLed{"led", 65, 1};
constexpr Reg kStatusReturnLevel{"status_return_level", 68, 1};
constexpr Reg kRegistered{"registered_instruction", 69, 1};
constexpr Reg kHardwareError{"hardware_error_status", 70, 1};
constexpr Reg kVelocityIGain{"velocity_i_gain", 76, 2};
constexpr Reg kVelocityPGain{"velocity_p_gain", 78, 2};
constexpr Reg kPositionDGain{"position_d_gain", 80, 2};
constexpr Reg kPositionPGain{"position_p_gain", 84, 2};
constexpr Reg kProfileVelocity{"profile_velocity", 112, 4};
constexpr Reg kGoalPosition{"goal_position", 116, 4};
constexpr Reg kMoving{"moving", 122, 1};
constexpr Reg kPresentPosition{"present_position", 132, 4};
constexpr Reg kPresentVoltage{"present_input_voltage", 144, 2};
constexpr Reg kPresentTemperature{"present_temperature", 146, 1};

struct Default {
    Reg reg;
    uint32_t value;
};

// One model's page: its model number and the initial values of the registers above (the
// "Initial Value" column; the pages give none for the measured registers).
struct ModelPage {
    const char* name;
    uint16_t model_number;
    std::vector<Default> defaults;
};

// docs/en/dxl/x/xm430-w350.md at emanual commit 07fe860b (the version data/servos/ cites).
const ModelPage kXm430{"XM430-W350", 1020,
                       {{kReturnDelay, 250}, {kOperatingMode, 3}, {kSecondaryId, 255}, {kProtocolType, 2},
                        {kHomingOffset, 0}, {kMovingThreshold, 10}, {kTemperatureLimit, 80}, {kMaxVoltage, 160},
                        {kMinVoltage, 95}, {kPwmLimit, 885}, {kVelocityLimit, 350}, {kMaxPosition, 4095},
                        {kMinPosition, 0}, {kShutdown, 52}, {kTorqueEnable, 0}, {kLed, 0}, {kStatusReturnLevel, 2},
                        {kRegistered, 0}, {kHardwareError, 0}, {kVelocityIGain, 1920}, {kVelocityPGain, 100},
                        {kPositionDGain, 0}, {kPositionPGain, 800}, {kProfileVelocity, 0}, {kMoving, 0}}};
// docs/en/dxl/x/xl430-w250.md at emanual commit 00a4b781.
const ModelPage kXl430{"XL430-W250", 1060,
                       {{kReturnDelay, 250}, {kOperatingMode, 3}, {kSecondaryId, 255}, {kProtocolType, 2},
                        {kHomingOffset, 0}, {kMovingThreshold, 10}, {kTemperatureLimit, 72}, {kMaxVoltage, 140},
                        {kMinVoltage, 60}, {kPwmLimit, 885}, {kVelocityLimit, 265}, {kMaxPosition, 4095},
                        {kMinPosition, 0}, {kShutdown, 52}, {kTorqueEnable, 0}, {kLed, 0}, {kStatusReturnLevel, 2},
                        {kRegistered, 0}, {kHardwareError, 0}, {kVelocityIGain, 1000}, {kVelocityPGain, 100},
                        {kPositionDGain, 4000}, {kPositionPGain, 640}, {kProfileVelocity, 0}, {kMoving, 0}}};
// docs/en/dxl/x/xl330-m288.md at emanual commit 028a13d2.
const ModelPage kXl330{"XL330-M288", 1200,
                       {{kReturnDelay, 250}, {kOperatingMode, 3}, {kSecondaryId, 255}, {kProtocolType, 2},
                        {kHomingOffset, 0}, {kMovingThreshold, 10}, {kTemperatureLimit, 70}, {kMaxVoltage, 70},
                        {kMinVoltage, 35}, {kPwmLimit, 885}, {kVelocityLimit, 445}, {kMaxPosition, 4095},
                        {kMinPosition, 0}, {kShutdown, 53}, {kTorqueEnable, 0}, {kLed, 0}, {kStatusReturnLevel, 2},
                        {kRegistered, 0}, {kHardwareError, 0}, {kVelocityIGain, 1600}, {kVelocityPGain, 180},
                        {kPositionDGain, 0}, {kPositionPGain, 400}, {kProfileVelocity, 0}, {kMoving, 0}}};

// The bus scripts/sdk-check starts: id -> the model's page.
const std::map<uint8_t, const ModelPage*> kBus = {{1, &kXm430}, {2, &kXm430}, {3, &kXm430}, {4, &kXl430}, {5, &kXl330}};

// Baud Rate values (control_table_baudrate_2.md, included by all three pages): 1 = 57,600 bps
// (the initial value), 3 = 1 Mbps.
constexpr uint8_t kBaud57600 = 1, kBaud1M = 3;
// Error numbers of the status packet (docs/en/dxl/protocol2.md, "Error"): 6 data limit (a
// value outside the limit of its register), 7 access (EEPROM written while torque is on).
constexpr uint8_t kDataLimitError = 6, kAccessError = 7;
// FACTORY_RESET's options (protocol2.md, "Factory Reset"): 0xFF all, 0x01 all but the ID.
constexpr uint8_t kResetAll = 0xFF, kResetAllButId = 0x01, kResetAllButIdAndBaud = 0x02;

// ---- reporting -------------------------------------------------------------------------------

class Report {
public:
    void check(bool ok, const std::string& name, const std::string& what = "") {
        std::printf("%s %s%s%s\n", ok ? "ok  " : "FAIL", name.c_str(), ok || what.empty() ? "" : ": ", ok ? "" : what.c_str());
        failures_ += ok ? 0 : 1;
        ++checks_;
    }
    void equal(int64_t got, int64_t want, const std::string& name) {
        check(got == want, name, "got " + std::to_string(got) + ", want " + std::to_string(want));
    }
    void retry() { ++retries_; }
    int failures() const { return failures_; }
    int checks() const { return checks_; }
    int retries() const { return retries_; }

private:
    int failures_ = 0, checks_ = 0, retries_ = 0;
};

// ---- the SDK's calls, with their results named -----------------------------------------------

struct Client {
    dynamixel::PortHandler* port;
    dynamixel::PacketHandler* ph;
    Report& report;

    std::string comm(int result) const { return ph->getTxRxResult(result); }

    // A register read with the SDK's sized read; -1 when the transaction failed. A read that
    // timed out is tried once more, and said so: on a loaded machine the client or the simulator
    // can be descheduled for longer than the SDK's fixed 35 ms (seen once in seven runs at load
    // average 10); a servo that does not answer fails the second time too.
    int64_t read(uint8_t id, const Reg& r, uint8_t* error = nullptr) {
        int rc = COMM_TX_FAIL;
        int64_t value = read_once(id, r, error, rc);
        if (rc == COMM_RX_TIMEOUT) {
            std::printf("note read %s of id %d: no reply within the SDK's timeout; once more\n", r.name, id);
            report.retry();
            value = read_once(id, r, error, rc);
        }
        if (rc != COMM_SUCCESS) {
            report.check(false, "read " + std::string(r.name) + " of id " + std::to_string(id), comm(rc));
            return -1;
        }
        return value;
    }

    // One sized read: the value (signed for 4 bytes), its status's error byte, the SDK's result.
    int64_t read_once(uint8_t id, const Reg& r, uint8_t* error, int& rc) {
        uint8_t err = 0;
        rc = COMM_TX_FAIL;
        int64_t value = -1;
        if (r.size == 1) {
            uint8_t v = 0;
            rc = ph->read1ByteTxRx(port, id, r.address, &v, &err);
            value = v;
        } else if (r.size == 2) {
            uint16_t v = 0;
            rc = ph->read2ByteTxRx(port, id, r.address, &v, &err);
            value = v;
        } else {
            uint32_t v = 0;
            rc = ph->read4ByteTxRx(port, id, r.address, &v, &err);
            value = static_cast<int32_t>(v);  // the 4-byte registers that can be negative are signed
        }
        if (error) *error = err;
        return value;
    }

    // A register write with the SDK's sized write; returns the status's error byte, or -1 when
    // the transaction failed.
    int write(uint8_t id, const Reg& r, uint32_t value) {
        uint8_t err = 0;
        int rc = COMM_TX_FAIL;
        if (r.size == 1) rc = ph->write1ByteTxRx(port, id, r.address, static_cast<uint8_t>(value), &err);
        else if (r.size == 2) rc = ph->write2ByteTxRx(port, id, r.address, static_cast<uint16_t>(value), &err);
        else rc = ph->write4ByteTxRx(port, id, r.address, value, &err);
        if (rc != COMM_SUCCESS) {
            report.check(false, "write " + std::string(r.name) + " of id " + std::to_string(id), comm(rc));
            return -1;
        }
        return err;
    }

    // A write that must succeed with no error bits.
    void write_ok(uint8_t id, const Reg& r, uint32_t value) {
        const int err = write(id, r, value);
        if (err != 0 && err != -1)
            report.check(false, "write " + std::string(r.name) + " of id " + std::to_string(id),
                         std::string("error byte: ") + ph->getRxPacketError(static_cast<uint8_t>(err)));
    }

    bool ping(uint8_t id, uint16_t* model = nullptr) {
        uint8_t err = 0;
        uint16_t m = 0;
        const int rc = ph->ping(port, id, &m, &err);
        if (model) *model = m;
        return rc == COMM_SUCCESS && err == 0;
    }
};

std::string id_text(uint8_t id) { return "id " + std::to_string(id); }

// Waits for every servo of the bus to report Moving = 0 (at most 5 s: the longest move here,
// 1,000 ticks at the XL430's 265 x 0.229 rpm, takes 0.24 s).
void wait_until_still(Client& c) {
    for (int tries = 0; tries < 100; ++tries) {
        bool moving = false;
        for (const auto& [id, page] : kBus) moving = moving || c.read(id, kMoving) != 0;
        if (!moving) return;
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    c.report.check(false, "servos come to rest within 5 s");
}

// ---- the checks, one instruction or group class each -----------------------------------------

void check_broadcast_ping(Client& c) {
    std::vector<uint8_t> ids;
    const int rc = c.ph->broadcastPing(c.port, ids);
    c.report.check(rc == COMM_SUCCESS, "broadcastPing succeeds", c.comm(rc));
    std::vector<uint8_t> want;
    for (const auto& [id, page] : kBus) want.push_back(id);
    std::string got;
    for (uint8_t id : ids) got += std::to_string(id) + " ";
    // The servos answer in ID order (protocol2.md, "Ping": each after its ID's share of the wait).
    c.report.check(ids == want, "broadcastPing finds ids 1-5 in order", "found " + got);
}

void check_ping_and_defaults(Client& c) {
    for (const auto& [id, page] : kBus) {
        uint16_t model = 0;
        c.report.check(c.ping(id, &model), "ping " + id_text(id));
        c.report.equal(model, page->model_number, "ping " + id_text(id) + " model number (" + page->name + ")");
        c.report.equal(c.read(id, kModelNumber), page->model_number, "read model_number of " + id_text(id));
        c.report.equal(c.read(id, kId), id, "read id of " + id_text(id));
        c.report.equal(c.read(id, kBaudRate), kBaud1M, "read baud_rate of " + id_text(id) + " (1 Mbps)");
        for (const Default& d : page->defaults)
            c.report.equal(c.read(id, d.reg), d.value,
                           "initial " + std::string(d.reg.name) + " of " + id_text(id) + " (" + page->name + ")");
    }
}

void check_write_rules(Client& c) {
    const uint8_t id = 2;
    c.write_ok(id, kLed, 1);
    c.report.equal(c.read(id, kLed), 1, "write led 1, read back");
    c.write_ok(id, kMovingThreshold, 20);
    c.report.equal(c.read(id, kMovingThreshold), 20, "write moving_threshold (EEPROM, torque off), read back");
    c.write_ok(id, kTorqueEnable, 1);
    // "Data in the EEPROM Area can only be written when the value of Torque Enable(64) is
    // cleared to '0'" (xm430-w350.md): the access error, and the value stays.
    c.report.equal(c.write(id, kMovingThreshold, 30), kAccessError, "EEPROM write with torque on: access error");
    c.report.equal(c.read(id, kMovingThreshold), 20, "refused EEPROM write leaves the value");
    // Goal Position's range is Min ~ Max Position Limit in position mode: beyond it, data limit.
    c.report.equal(c.write(id, kGoalPosition, 5000), kDataLimitError, "goal_position 5000 > max_position_limit: data limit error");
    c.write_ok(id, kTorqueEnable, 0);
    // REG_WRITE then ACTION (protocol2.md): the value waits, Registered Instruction says so.
    uint8_t err = 0;
    uint8_t data[4] = {0x2C, 0x01, 0, 0};  // 300
    int rc = c.ph->regWriteTxRx(c.port, id, kGoalPosition.address, 4, data, &err);
    c.report.check(rc == COMM_SUCCESS && err == 0, "regWriteTxRx goal_position 300", c.comm(rc));
    c.report.equal(c.read(id, kRegistered), 1, "registered_instruction after REG_WRITE");
    rc = c.ph->action(c.port, id);
    c.report.check(rc == COMM_SUCCESS, "action", c.comm(rc));
    // A servo answers ACTION with a status (protocol2.md's Action example: FF FF FD 00 01 04 00
    // 55 00 A1 0C), which the SDK's action() does not wait for: read it here, as a program using
    // the SDK must, or the next read takes it for its own reply.
    uint8_t status[32] = {};
    c.port->setPacketTimeout(uint16_t{11});  // the status's 11 bytes, as txRxPacket would set it
    rc = c.ph->rxPacket(c.port, status);
    c.report.check(rc == COMM_SUCCESS && status[4] == id && status[7] == 0x55 && status[8] == 0,
                   "ACTION answered by a status of id 2 without error", c.comm(rc));
    c.report.equal(c.read(id, kGoalPosition), 300, "goal_position after ACTION");
    c.report.equal(c.read(id, kRegistered), 0, "registered_instruction after ACTION");
}

// Goal positions the group writes use: a different one per servo, inside 0 ~ 4,095.
std::map<uint8_t, uint32_t> goals(uint32_t base) {
    std::map<uint8_t, uint32_t> g;
    for (const auto& [id, page] : kBus) g[id] = base + 111u * id;
    return g;
}

void sync_write_goals(Client& c, const std::map<uint8_t, uint32_t>& goal) {
    dynamixel::GroupSyncWrite w(c.port, c.ph, kGoalPosition.address, kGoalPosition.size);
    for (const auto& [id, value] : goal) {
        uint8_t b[4] = {DXL_LOBYTE(DXL_LOWORD(value)), DXL_HIBYTE(DXL_LOWORD(value)), DXL_LOBYTE(DXL_HIWORD(value)),
                        DXL_HIBYTE(DXL_HIWORD(value))};
        c.report.check(w.addParam(id, b), "GroupSyncWrite addParam " + id_text(id));
    }
    const int rc = w.txPacket();
    c.report.check(rc == COMM_SUCCESS, "GroupSyncWrite txPacket", c.comm(rc));
}

// GroupSyncRead or GroupFastSyncRead of one register from every servo: the values by id.
template <class Group>
std::map<uint8_t, int64_t> group_sync_read(Client& c, const Reg& r, const std::string& what) {
    Group g(c.port, c.ph, r.address, r.size);
    for (const auto& [id, page] : kBus) g.addParam(id);
    const int rc = g.txRxPacket();
    c.report.check(rc == COMM_SUCCESS, what + " of " + r.name, c.comm(rc));
    std::map<uint8_t, int64_t> out;
    for (const auto& [id, page] : kBus) {
        uint8_t err = 0xFF;
        c.report.check(g.isAvailable(id, r.address, r.size), what + " has " + id_text(id));
        c.report.check(g.getError(id, &err) && err == 0, what + " error byte of " + id_text(id) + " is 0");
        out[id] = g.getData(id, r.address, r.size);
    }
    return out;
}

void check_sync_groups(Client& c) {
    for (const auto& [id, page] : kBus) c.write_ok(id, kTorqueEnable, 1);
    const auto goal = goals(1000);
    sync_write_goals(c, goal);
    wait_until_still(c);
    const auto sr_goal = group_sync_read<dynamixel::GroupSyncRead>(c, kGoalPosition, "GroupSyncRead");
    const auto sr_pos = group_sync_read<dynamixel::GroupSyncRead>(c, kPresentPosition, "GroupSyncRead");
    const auto fr_goal = group_sync_read<dynamixel::GroupFastSyncRead>(c, kGoalPosition, "GroupFastSyncRead");
    const auto fr_pos = group_sync_read<dynamixel::GroupFastSyncRead>(c, kPresentPosition, "GroupFastSyncRead");
    for (const auto& [id, value] : goal) {
        const std::string who = " of " + id_text(id);
        c.report.equal(c.read(id, kGoalPosition), value, "READ goal_position after SYNC_WRITE" + who);
        c.report.equal(sr_goal.at(id), value, "SYNC_READ goal_position" + who);
        c.report.equal(fr_goal.at(id), value, "FAST_SYNC_READ goal_position" + who);
        // Unloaded (docs/simulator.md), the shaft ends on its goal; a real one within a tick or two.
        c.report.check(std::abs(sr_pos.at(id) - value) <= 1, "SYNC_READ present_position reached the goal" + who,
                       std::to_string(sr_pos.at(id)));
        c.report.equal(fr_pos.at(id), sr_pos.at(id), "FAST_SYNC_READ present_position = SYNC_READ's" + who);
    }
}

// One entry per servo, different registers and lengths: what BULK_READ is for.
const std::map<uint8_t, Reg> kBulkEntries = {
    {1, kPresentPosition}, {2, kPresentTemperature}, {3, kGoalPosition}, {4, kPresentVoltage}, {5, kVelocityLimit}};

template <class Group>
std::map<uint8_t, int64_t> group_bulk_read(Client& c, const std::string& what) {
    Group g(c.port, c.ph);
    for (const auto& [id, r] : kBulkEntries) g.addParam(id, r.address, r.size);
    const int rc = g.txRxPacket();
    c.report.check(rc == COMM_SUCCESS, what, c.comm(rc));
    std::map<uint8_t, int64_t> out;
    for (const auto& [id, r] : kBulkEntries) {
        c.report.check(g.isAvailable(id, r.address, r.size), what + " has " + id_text(id));
        out[id] = g.getData(id, r.address, r.size);
    }
    return out;
}

void check_bulk_groups(Client& c) {
    const auto bulk = group_bulk_read<dynamixel::GroupBulkRead>(c, "GroupBulkRead");
    const auto fast = group_bulk_read<dynamixel::GroupFastBulkRead>(c, "GroupFastBulkRead");
    for (const auto& [id, r] : kBulkEntries) {
        const std::string what = std::string(r.name) + " of " + id_text(id);
        // The peer of each: the same register by a plain READ (the servos are at rest).
        c.report.equal(bulk.at(id), c.read(id, r), "BULK_READ " + what + " = READ's");
        c.report.equal(fast.at(id), bulk.at(id), "FAST_BULK_READ " + what + " = BULK_READ's");
    }
    // GroupBulkWrite: one LED and one goal in one packet.
    dynamixel::GroupBulkWrite w(c.port, c.ph);
    uint8_t led = 1, goal[4] = {0xE8, 0x03, 0, 0};  // 1000
    w.addParam(1, kLed.address, 1, &led);
    w.addParam(3, kGoalPosition.address, 4, goal);
    const int rc = w.txPacket();
    c.report.check(rc == COMM_SUCCESS, "GroupBulkWrite txPacket", c.comm(rc));
    c.report.equal(c.read(1, kLed), 1, "BULK_WRITE led of id 1");
    c.report.equal(c.read(3, kGoalPosition), 1000, "BULK_WRITE goal_position of id 3");
    wait_until_still(c);
}

void check_reboot(Client& c) {
    const uint8_t id = 2;  // torque on, LED on, moving_threshold 20 (EEPROM) from before
    c.write_ok(id, kLed, 1);
    const int64_t before = c.read(id, kPresentPosition);
    uint8_t err = 0;
    const int rc = c.ph->reboot(c.port, id, &err);
    c.report.check(rc == COMM_SUCCESS && err == 0, "reboot id 2", c.comm(rc));
    // Reboot: the RAM area back to its initial values, the EEPROM area kept, the shaft in place.
    c.report.equal(c.read(id, kTorqueEnable), 0, "after reboot: torque_enable 0");
    c.report.equal(c.read(id, kLed), 0, "after reboot: led 0");
    c.report.equal(c.read(id, kMovingThreshold), 20, "after reboot: moving_threshold (EEPROM) kept");
    c.report.equal(c.read(id, kPresentPosition), before, "after reboot: present_position kept");
}

// Factory reset to the initial baud rate: the servo then answers at 57,600 bps only. The SDK
// follows it there, sets it back to 1 Mbps and comes back.
void follow_to_57600_and_back(Client& c, uint8_t id, const std::string& what) {
    c.report.check(!c.ping(id), what + ": no answer at 1 Mbps");
    c.port->setBaudRate(57600);
    c.report.check(c.ping(id), what + ": answers at 57,600 bps");
    c.report.equal(c.read(id, kBaudRate), kBaud57600, what + ": baud_rate 1");
    c.report.equal(c.read(id, kId), id, what + ": id kept");
    c.write_ok(id, kBaudRate, kBaud1M);
    c.port->setBaudRate(1000000);
    c.report.check(c.ping(id), what + ": answers at 1 Mbps again");
}

void check_factory_reset(Client& c) {
    uint8_t err = 0;
    // 0x02: all but ID and baud rate. Id 3's return delay was 250; make it 0, then reset.
    c.write_ok(3, kTorqueEnable, 0);
    c.write_ok(3, kReturnDelay, 0);
    int rc = c.ph->factoryReset(c.port, 3, kResetAllButIdAndBaud, &err);
    c.report.check(rc == COMM_SUCCESS && err == 0, "factoryReset id 3 option 0x02", c.comm(rc));
    c.report.equal(c.read(3, kReturnDelay), 250, "factoryReset 0x02: return_delay_time back to 250");
    c.report.equal(c.read(3, kBaudRate), kBaud1M, "factoryReset 0x02: baud_rate kept");
    // 0x01: all but ID, so the baud rate goes back to 57,600 bps.
    c.write_ok(5, kTorqueEnable, 0);
    rc = c.ph->factoryReset(c.port, 5, kResetAllButId, &err);
    c.report.check(rc == COMM_SUCCESS && err == 0, "factoryReset id 5 option 0x01", c.comm(rc));
    follow_to_57600_and_back(c, 5, "factoryReset 0x01");
    // 0xFF: everything, the ID too (to 1: id 1 keeps its ID).
    c.write_ok(1, kTorqueEnable, 0);
    rc = c.ph->factoryReset(c.port, 1, kResetAll, &err);
    c.report.check(rc == COMM_SUCCESS && err == 0, "factoryReset id 1 option 0xFF", c.comm(rc));
    follow_to_57600_and_back(c, 1, "factoryReset 0xFF");
    c.report.equal(c.read(1, kLed), 0, "factoryReset 0xFF: led 0");
}

// Status Return Level 1: PING and READ answered, WRITE not (control_table_status_return_lv.md).
void check_status_return_level(Client& c) {
    const uint8_t id = 4;
    c.write_ok(id, kStatusReturnLevel, 1);
    c.report.equal(c.read(id, kStatusReturnLevel), 1, "status_return_level 1: READ answered");
    uint8_t err = 0;
    const int rc = c.ph->write1ByteTxRx(c.port, id, kLed.address, 1, &err);
    c.report.equal(rc, COMM_RX_TIMEOUT, "status_return_level 1: WRITE not answered (SDK times out)");
    c.report.equal(c.read(id, kLed), 1, "status_return_level 1: the unanswered WRITE was carried out");
    c.ph->write1ByteTxOnly(c.port, id, kStatusReturnLevel.address, 2);
    c.report.check(c.ping(id), "status_return_level back to 2");
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: arm_sdk_check PTY  (arm-bus-sim --servos XM430-W350:1-3,XL430-W250:4,XL330-M288:5)\n");
        return 2;
    }
    dynamixel::PortHandler* port = dynamixel::PortHandler::getPortHandler(argv[1]);
    dynamixel::PacketHandler* ph = dynamixel::PacketHandler::getPacketHandler(2.0);
    if (!port->openPort() || !port->setBaudRate(1000000)) {
        std::fprintf(stderr, "arm_sdk_check: cannot open %s at 1 Mbps\n", argv[1]);
        return 3;
    }
    Report report;
    Client c{port, ph, report};
    check_broadcast_ping(c);
    check_ping_and_defaults(c);
    check_write_rules(c);
    check_sync_groups(c);
    check_bulk_groups(c);
    check_reboot(c);
    check_factory_reset(c);
    check_status_return_level(c);
    port->closePort();
    std::printf("%d checks, %d failed (%d reads tried twice)\n", report.checks(), report.failures(), report.retries());
    return report.failures() == 0 ? 0 : 1;
}
