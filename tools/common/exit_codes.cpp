#include "exit_codes.hpp"

#include <array>

namespace armcli {

namespace {

// One phrase each for --help's footer; the man pages give each tool's exact cases.
std::string_view meaning(Exit status) {
    switch (status) {
        case kExitOk: return "success";
        case kExitBadRecord: return "a record rejected";
        case kExitUsage: return "usage or model error";
        case kExitIo: return "I/O error";
        case kExitNoReply: return "no reply from a device";
        case kExitDeviceError: return "a device replied with an error";
        case kExitHangup: return "stopped by SIGHUP";
        case kExitInterrupted: return "stopped by SIGINT";
        case kExitQuit: return "stopped by SIGQUIT";
        case kExitTerminated: return "stopped by SIGTERM";
    }
    return "";
}

// Tools that read records and compute: a rejected record, a bad option or model, I/O.
constexpr Exit kComputing[] = {kExitOk, kExitBadRecord, kExitUsage, kExitIo};
// arm-bus-sim reads no records and runs until a signal, after which it exits 0.
constexpr Exit kServing[] = {kExitOk, kExitUsage, kExitIo};
// arm-scan: a servo found, a bad option, a port that cannot be opened, or nobody answered.
constexpr Exit kScanning[] = {kExitOk, kExitUsage, kExitIo, kExitNoReply};
// arm-send, the tool that sends what it reads to devices, and stops on SIGINT or SIGTERM.
constexpr Exit kTalking[] = {kExitOk,      kExitBadRecord,   kExitUsage,       kExitIo,
                             kExitNoReply, kExitDeviceError, kExitInterrupted, kExitTerminated};

// arm-servo: a command refused (unsafe, or not what the servo can do), a bad option, the port,
// no reply, an error status.
constexpr Exit kSettingUp[] = {kExitOk, kExitBadRecord, kExitUsage, kExitIo, kExitNoReply, kExitDeviceError};

// arm-monitor: runs until q, --count, --duration or a signal; no servo found; the port failed.
constexpr Exit kWatching[] = {kExitOk, kExitUsage, kExitIo, kExitNoReply, kExitInterrupted, kExitTerminated};

// arm-record: runs until --samples, --duration or a signal; --teach refused before anything is
// sent (a servo goal_position cannot hold), as arm-servo's refusals; a servo that did not answer
// (a sample without its value, or --teach's torque writes), a servo's error status (--teach); it
// also ends on SIGHUP and SIGQUIT, with the torque back on (a taught arm left by a dropped session).
constexpr Exit kRecording[] = {kExitOk,          kExitBadRecord,   kExitUsage, kExitIo,         kExitNoReply,
                               kExitDeviceError, kExitHangup,      kExitInterrupted, kExitQuit, kExitTerminated};

struct ToolExits {
    std::string_view tool;
    std::span<const Exit> statuses;
};
constexpr std::array<ToolExits, 15> kToolExits{{
    {"arm-bus-sim", kServing},
    {"arm-calib", kComputing},
    {"arm-encoder-sim", kComputing},
    {"arm-fk", kComputing},
    {"arm-grasp", kComputing},
    {"arm-ik", kComputing},
    {"arm-monitor", kWatching},
    {"arm-packet-decode", kComputing},
    {"arm-packet-encode", kComputing},
    {"arm-plot", kComputing},
    {"arm-record", kRecording},
    {"arm-scan", kScanning},
    {"arm-send", kTalking},
    {"arm-servo", kSettingUp},
    {"arm-traj", kComputing},
}};

}  // namespace

std::span<const Exit> tool_exit_statuses(std::string_view tool) {
    for (const ToolExits& row : kToolExits)
        if (row.tool == tool) return row.statuses;
    return {};
}

std::string exit_status_footer(std::string_view tool) {
    std::string footer = "Exit status:";
    const char* separator = " ";
    for (Exit status : tool_exit_statuses(tool)) {
        footer += separator + std::to_string(static_cast<int>(status)) + " ";
        footer += meaning(status);
        separator = "; ";
    }
    return footer + ".";
}

}  // namespace armcli
