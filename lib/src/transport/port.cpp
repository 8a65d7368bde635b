// Port-name dispatch: which backend opens a name (transport.hpp, PortKind).
#include <fmt/format.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>

#include <cstdlib>
#include <memory>

#include "arm/model.hpp"
#include "arm/transport.hpp"

namespace arm {

std::string_view to_string(IoStatus s) {
    switch (s) {
        case IoStatus::ok: return "ok";
        case IoStatus::timeout: return "timeout";
        case IoStatus::gone: return "device gone";
        case IoStatus::error: return "error";
    }
    return "?";
}

std::string_view to_string(PortKind k) {
    switch (k) {
        case PortKind::serial: return "serial";
        case PortKind::pty: return "pty";
        case PortKind::sim: return "sim";
    }
    return "?";
}

bool is_pty_path(const std::string& path) {
    std::unique_ptr<char, decltype(&std::free)> real(realpath(path.c_str(), nullptr), &std::free);
    const std::string resolved = real ? real.get() : path;
    if (resolved == "/dev/ptmx" || resolved.starts_with("/dev/pts/")) return true;
    struct stat st {};
    if (stat(resolved.c_str(), &st) != 0 || !S_ISCHR(st.st_mode)) return false;
    const unsigned maj = major(st.st_rdev);
    // Unix98 pty slaves use majors 136..143; legacy BSD pty slaves (/dev/ttyp*) major 3.
    return (maj >= 136 && maj <= 143) || maj == 3;
}

PortKind port_kind(std::string_view name) {
    if (name == "sim" || name.starts_with("sim:")) return PortKind::sim;
    return is_pty_path(std::string(name)) ? PortKind::pty : PortKind::serial;
}

OpenResult open_port(const std::string& name, int baud, const Model& model,
                     const SimPortOptions& sim_options) {
    switch (port_kind(name)) {
        case PortKind::sim: {
            if (name == "sim") return open_sim(model, baud, sim_options);
            try {
                Model m = resolve_model(std::string_view(name).substr(4));
                return open_sim(m, baud, sim_options);
            } catch (const ModelError& e) {
                OpenResult r;
                r.error = fmt::format("{}: {}", name, e.what());
                return r;
            }
        }
        case PortKind::pty: return open_termios(name, baud > 0 ? baud : model.serial.baud);
        case PortKind::serial: return open_libserialport(name, baud > 0 ? baud : model.serial.baud);
    }
    return {};
}

}  // namespace arm
