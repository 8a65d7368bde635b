// Setting a terminal's line rate as a number (Linux termios2, BOTHER): also the rates without a
// Bxxx constant, such as the X series' 4.5 Mbit/s. Its header cannot be included beside
// <termios.h>, hence a file of its own. Internal to part `transport`.
#pragma once

namespace arm::detail {

//! Sets input and output rate of `fd` to `baud` [bit/s]; false when the ioctl fails.
bool set_line_rate(int fd, int baud);

}  // namespace arm::detail
