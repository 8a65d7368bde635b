// libserialport backend: real serial ports (/dev/ttyUSB*, /dev/ttyS*, /dev/ttyACM*, ...).
// The only file in armkit that includes libserialport.h. Waiting is ppoll on the port's file
// descriptor (sp_blocking_read has only millisecond timeouts), reading with sp_nonblocking_read.
#include <fmt/format.h>
#include <libserialport.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "arm/transport/fd_io.hpp"

namespace arm {
namespace {

std::string sp_message(const char* what) {
    char* m = sp_last_error_message();
    std::string s = fmt::format("{}: {}", what, m ? m : "failed");
    sp_free_error_message(m);
    return s;
}

class LibspTransport final : public Transport {
public:
    LibspTransport(sp_port* port, int fd, std::string name, int baud)
        : port_(port), fd_(fd), name_(std::move(name)), baud_(baud) {}
    ~LibspTransport() override {
        sp_close(port_);
        sp_free_port(port_);
    }
    IoResult write(std::span<const std::uint8_t> bytes) override {
        // The descriptor is libserialport's own, opened non-blocking; writing it directly keeps
        // one waiting discipline (poll) for every backend.
        return detail::fd_write(fd_, bytes, name_);
    }
    IoResult read(std::span<std::uint8_t> buf, Nanos timeout_ns) override {
        return detail::fd_read(fd_, buf, timeout_ns, name_);
    }
    IoResult discard_input() override {
        if (sp_flush(port_, SP_BUF_INPUT) != SP_OK) {
            IoResult r = detail::errno_result(errno, name_, "flush");
            return r;
        }
        return {};
    }
    Nanos now() const override { return detail::steady_now(); }
    void pause(Nanos ns) override { detail::steady_pause(ns); }
    const std::string& name() const override { return name_; }
    int baud() const override { return baud_; }

private:
    sp_port* port_;
    int fd_;
    std::string name_;
    int baud_;
};

// Why libserialport does not know `path` as a port: it is not there, or it is there but is no
// serial port (/dev/null, a file, a pty libserialport does not list).
std::string port_lookup_error(const std::string& path) {
    struct stat st {};
    if (stat(path.c_str(), &st) != 0)
        return fmt::format("{}: no such port: {} (arm-send --list-ports lists the serial ports)", path,
                           std::strerror(errno));
    return fmt::format("{}: not a serial port (arm-send --list-ports lists the serial ports; --port sim "
                       "is the simulated bus)",
                       path);
}

}  // namespace

OpenResult open_libserialport(const std::string& path, int baud) {
    OpenResult r;
    sp_port* port = nullptr;
    if (sp_get_port_by_name(path.c_str(), &port) != SP_OK) {
        r.error = port_lookup_error(path);
        return r;
    }
    if (sp_open(port, SP_MODE_READ_WRITE) != SP_OK) {
        r.error = fmt::format("{}: {}", path, sp_message("cannot open"));
        sp_free_port(port);
        return r;
    }
    auto fail = [&](const char* what) {
        r.error = fmt::format("{}: {}", path, sp_message(what));
        sp_close(port);
        sp_free_port(port);
        return std::move(r);
    };
    if (sp_set_baudrate(port, baud) != SP_OK) return fail("cannot set the baud rate");
    if (sp_set_bits(port, 8) != SP_OK || sp_set_parity(port, SP_PARITY_NONE) != SP_OK ||
        sp_set_stopbits(port, 1) != SP_OK)
        return fail("cannot set 8N1");
    if (sp_set_flowcontrol(port, SP_FLOWCONTROL_NONE) != SP_OK) return fail("cannot disable flow control");
    int fd = -1;
    if (sp_get_port_handle(port, &fd) != SP_OK || fd < 0) return fail("no file descriptor");
    // Exclusive: a second process on the same bus would interleave transactions.
    if (ioctl(fd, TIOCEXCL) != 0) {
        r.error = fmt::format("{}: cannot get exclusive access: {}", path, std::strerror(errno));
        sp_close(port);
        sp_free_port(port);
        return r;
    }
    sp_flush(port, SP_BUF_BOTH);
    r.transport = std::make_unique<LibspTransport>(port, fd, path, baud);
    return r;
}

std::vector<PortInfo> list_serial_ports(std::string& error) {
    std::vector<PortInfo> out;
    sp_port** list = nullptr;
    if (sp_list_ports(&list) != SP_OK) {
        error = sp_message("cannot list ports");
        return out;
    }
    auto str = [](const char* s) { return std::string(s ? s : ""); };
    for (int i = 0; list[i]; ++i) {
        sp_port* p = list[i];
        PortInfo info;
        info.name = str(sp_get_port_name(p));
        info.description = str(sp_get_port_description(p));
        switch (sp_get_port_transport(p)) {
            case SP_TRANSPORT_USB: {
                info.transport = "usb";
                int vid = -1, pid = -1;
                if (sp_get_port_usb_vid_pid(p, &vid, &pid) == SP_OK) {
                    info.usb_vid = vid;
                    info.usb_pid = pid;
                }
                info.manufacturer = str(sp_get_port_usb_manufacturer(p));
                info.product = str(sp_get_port_usb_product(p));
                info.serial = str(sp_get_port_usb_serial(p));
                break;
            }
            case SP_TRANSPORT_BLUETOOTH: info.transport = "bluetooth"; break;
            default: info.transport = "native"; break;
        }
        out.push_back(std::move(info));
    }
    sp_free_port_list(list);
    return out;
}

}  // namespace arm
