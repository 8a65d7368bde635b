// The pty's line rate through termios2 (line_rate.hpp). Linux's struct termios2 carries the rate
// as a number, also for rates that have no Bxxx constant (libserialport sets 57,142 bit/s so);
// its header cannot be included beside <termios.h>, hence this file of its own.
#include "simhost/line_rate.hpp"

#include <asm/termbits.h>
#include <sys/ioctl.h>

namespace arm::detail {

int pty_line_rate(int master_fd) {
    struct termios2 t {};
    if (ioctl(master_fd, TCGETS2, &t) != 0) return 0;
    return static_cast<int>(t.c_ospeed);
}

}  // namespace arm::sim::detail
