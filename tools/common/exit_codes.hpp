// Exit statuses of every armkit tool (docs/cli.md, "Exit statuses"), and which of them each tool
// can return: one table (exit_codes.cpp), from which --help's footer is written; the man page's
// EXIT STATUS lists the same ones (tests/cli/man-pages_test.sh).
#pragma once

#include <span>
#include <string>
#include <string_view>

namespace armcli {

enum Exit : int {
    kExitOk = 0,            //!< every record done
    kExitBadRecord = 1,     //!< one or more records rejected
    kExitUsage = 2,         //!< bad option, unreadable or invalid model file
    kExitIo = 3,            //!< port cannot be opened, write failed, device gone
    kExitNoReply = 4,       //!< no reply from the device after the retries
    kExitDeviceError = 5,   //!< the device replied with an error status
    kExitHangup = 129,      //!< stopped by SIGHUP (arm-record: a dropped terminal or ssh session)
    kExitInterrupted = 130, //!< stopped by SIGINT (the shell's 128 + signal number)
    kExitQuit = 131,        //!< stopped by SIGQUIT
    kExitTerminated = 143,  //!< stopped by SIGTERM
};

//! The statuses `tool` can return, in increasing order; empty for a name that is no armkit tool.
std::span<const Exit> tool_exit_statuses(std::string_view tool);

//! "Exit status: 0 success; 1 a record rejected; ...": the statuses of tool_exit_statuses.
std::string exit_status_footer(std::string_view tool);

}  // namespace armcli
