// A terminal's line rate as a number (termios2_rate.hpp).
#include "transport/termios2_rate.hpp"

#include <asm/termbits.h>
#include <sys/ioctl.h>

namespace arm::detail {

bool set_line_rate(int fd, int baud) {
    struct termios2 t {};
    if (ioctl(fd, TCGETS2, &t) != 0) return false;
    t.c_cflag &= ~static_cast<tcflag_t>(CBAUD);
    t.c_cflag |= BOTHER;
    t.c_ispeed = t.c_ospeed = static_cast<speed_t>(baud);
    return ioctl(fd, TCSETS2, &t) == 0;
}

}  // namespace arm::detail
