// The exit status of a servo set-up's outcome (tools/common/servo_cli.hpp), which arm-servo and
// arm-record share, against docs/cli.md's "Exit statuses": "arm-servo ... exits 1 when it
// refuses a command before sending anything", 3 I/O, 4 no reply after the retries, 5 a device's
// error status. arm-record mapped a refusal to 2 before; one function now gives 1 to both.
#include <gtest/gtest.h>

#include "servo_cli.hpp"

namespace {

TEST(ServoExit, EachStatusHasTheExitOfDocsCli) {
    using arm::setup::Status;
    EXPECT_EQ(armcli::exit_of(Status::ok), 0);
    EXPECT_EQ(armcli::exit_of(Status::refused), 1);
    EXPECT_EQ(armcli::exit_of(Status::io_error), 3);
    EXPECT_EQ(armcli::exit_of(Status::no_reply), 4);
    EXPECT_EQ(armcli::exit_of(Status::device_error), 5);
}

}  // namespace
