// The line rate a client set on the pty (pty_host.cpp reads it for the bus, which lets only the
// servos at that rate hear the client).
#pragma once

namespace arm::detail {

//! The output rate the slave side of the pty is set to [bit/s], read on the master side (the
//! termios of a pty pair are the slave's on both ends), as a number whatever way it was set
//! (a Bxxx constant or an arbitrary rate, termios2); 0 when it cannot be read.
int pty_line_rate(int master_fd);

}  // namespace arm::sim::detail
