// termios backend: pseudo terminals (and the symlinks socat and arm-bus-sim make to them),
// which libserialport cannot open. Raw 8N1, no flow control, exclusive (TIOCEXCL).
#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "arm/transport/fd_io.hpp"
#include "transport/termios2_rate.hpp"

namespace arm {
namespace {

class TermiosTransport final : public Transport {
public:
    TermiosTransport(int fd, std::string name, int baud) : fd_(fd), name_(std::move(name)), baud_(baud) {}
    ~TermiosTransport() override { ::close(fd_); }
    IoResult write(std::span<const std::uint8_t> bytes) override {
        return detail::fd_write(fd_, bytes, name_);
    }
    IoResult read(std::span<std::uint8_t> buf, Nanos timeout_ns) override {
        return detail::fd_read(fd_, buf, timeout_ns, name_);
    }
    IoResult discard_input() override {
        if (tcflush(fd_, TCIFLUSH) != 0) return detail::errno_result(errno, name_, "tcflush");
        return {};
    }
    Nanos now() const override { return detail::steady_now(); }
    void pause(Nanos ns) override { detail::steady_pause(ns); }
    const std::string& name() const override { return name_; }
    int baud() const override { return baud_; }

private:
    int fd_;
    std::string name_;
    int baud_;
};

}  // namespace

OpenResult open_termios(const std::string& path, int baud) {
    OpenResult r;
    int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        r.error = fmt::format("{}: cannot open: {}", path, std::strerror(errno));
        return r;
    }
    // Exclusive: a second arm-send on the same line would interleave transactions. An advisory
    // lock rather than TIOCEXCL: the simulator holds the pty open across clients, so a TIOCEXCL
    // left by a killed client would lock every later one out; the lock dies with its process.
    if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
        r.error = fmt::format("{}: in use by another process: {}", path, std::strerror(errno));
        ::close(fd);
        return r;
    }
    termios t{};
    if (tcgetattr(fd, &t) != 0) {
        r.error = fmt::format("{}: not a terminal: {}", path, std::strerror(errno));
        ::close(fd);
        return r;
    }
    cfmakeraw(&t);  // no echo, no line editing, no CR/LF translation: packets are binary
    t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS | CSIZE);
    t.c_cflag |= CS8 | CLOCAL | CREAD;
    t.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
    // With O_NONBLOCK and VMIN = 1 an empty pty reads EAGAIN (VMIN = 0 would read 0, which
    // looks like end of file); waiting is poll's job.
    t.c_cc[VMIN] = 1;
    t.c_cc[VTIME] = 0;
    if (tcsetattr(fd, TCSANOW, &t) != 0) {
        r.error = fmt::format("{}: cannot set raw 8N1: {}", path, std::strerror(errno));
        ::close(fd);
        return r;
    }
    // A pty carries no signal, but the simulator behind it reads the rate set here to decide
    // which servos hear the client (any rate: 4.5 Mbit/s has no Bxxx constant).
    if (baud > 0 && !detail::set_line_rate(fd, baud)) {
        r.error = fmt::format("{}: cannot set {} bit/s: {}", path, baud, std::strerror(errno));
        ::close(fd);
        return r;
    }
    tcflush(fd, TCIOFLUSH);
    r.transport = std::make_unique<TermiosTransport>(fd, path, baud);
    return r;
}

}  // namespace arm
