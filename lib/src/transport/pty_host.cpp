// The device end of a pseudo terminal, and the loop that serves a simulated bus on it
// (sim.hpp: PtyHost, serve_pty), for arm-bus-sim.
#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <ctime>

#include "arm/sim.hpp"
#include "transport/fd_io.hpp"
#include "transport/pacing.hpp"

namespace arm::sim {

std::unique_ptr<PtyHost> PtyHost::open(std::string& error) {
    std::unique_ptr<PtyHost> p(new PtyHost);
    p->master_ = posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
    if (p->master_ < 0 || grantpt(p->master_) != 0 || unlockpt(p->master_) != 0) {
        error = fmt::format("cannot create a pseudo terminal: {}", std::strerror(errno));
        return nullptr;
    }
    char name[128];
    if (ptsname_r(p->master_, name, sizeof name) != 0) {
        error = fmt::format("cannot name the pseudo terminal: {}", std::strerror(errno));
        return nullptr;
    }
    p->path_ = name;
    // Holding a slave descriptor keeps the pty up between clients (without it the master reads
    // EIO once the last client closes).
    p->slave_ = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC);
    if (p->slave_ < 0) {
        error = fmt::format("{}: cannot open: {}", name, std::strerror(errno));
        return nullptr;
    }
    termios t{};
    if (tcgetattr(p->slave_, &t) == 0) {
        // Raw from the start, so that even a client that sets nothing sees binary bytes and no
        // echo (a fresh pty echoes and translates CR/LF).
        cfmakeraw(&t);
        t.c_cflag |= CLOCAL | CREAD;
        tcsetattr(p->slave_, TCSANOW, &t);
    }
    const int fl = fcntl(p->master_, F_GETFL);
    fcntl(p->master_, F_SETFL, fl | O_NONBLOCK);
    return p;
}

PtyHost::~PtyHost() {
    if (!link_.empty()) ::unlink(link_.c_str());
    if (slave_ >= 0) ::close(slave_);
    if (master_ >= 0) ::close(master_);
}

bool PtyHost::make_link(const std::string& link, std::string& error) {
    struct stat st {};
    if (lstat(link.c_str(), &st) == 0) {
        if (!S_ISLNK(st.st_mode)) {
            error = fmt::format("{}: exists and is not a symlink (not replaced)", link);
            return false;
        }
        ::unlink(link.c_str());
    }
    if (symlink(path_.c_str(), link.c_str()) != 0) {
        error = fmt::format("{}: cannot make the link: {}", link, std::strerror(errno));
        return false;
    }
    link_ = link;
    return true;
}

namespace {

std::int64_t unix_ns() {
    timespec ts{};
    clock_gettime(CLOCK_REALTIME, &ts);
    return std::int64_t(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace

// How far a paced bus may be simulated ahead of the wall clock: enough for a request on the
// wire and an RX-64's default 500 µs return delay, short against motion (0.76° at full speed).
constexpr Nanos kLookahead = 2'000'000;

std::string serve_pty(Bus& bus, PtyHost& pty, const ServeOptions& options) {
    // Pacing at 1 Mbit/s schedules bytes 10 µs apart; the default 50 µs timer slack would blur it.
    prctl(PR_SET_TIMERSLACK, 1UL, 0, 0, 0);
    // Signals are taken only inside ppoll, so that a SIGTERM between the check of *stop and the
    // wait cannot be lost.
    sigset_t block{}, old{}, during{};
    sigemptyset(&block);
    sigaddset(&block, SIGINT);
    sigaddset(&block, SIGTERM);
    sigprocmask(SIG_BLOCK, &block, &old);
    during = old;
    sigdelset(&during, SIGINT);
    sigdelset(&during, SIGTERM);

    const Nanos start = detail::steady_now();
    const auto clock = [&] { return detail::steady_now() - start; };
    const bool paced = bus.byte_time() > 0;
    detail::WakeLateness lateness;
    detail::DeliveryChooser chooser;
    bool chosen = false;      // a way is picked for the transmission now pending (paced)
    bool early = false;       // ... and it is the early one
    bool piece_sent = false;  // ... whose early piece went out
    Nanos turnaround_from = kNever;  // due time of the last reply, until the client answers it
    bool turnaround_early = false;
    const auto choose = [&] {
        if (paced && !chosen && bus.next_host_burst_end() != kNever) {
            early = chooser.pick();
            chosen = true;
            piece_sent = false;
        }
    };
    const int fd = pty.master_fd();
    std::vector<std::uint8_t> out;
    std::uint8_t buf[4096];
    std::string error;
    while (!(options.stop && *options.stop)) {
        bus.run_until(clock());
        // No byte goes to the host before its stop bit has ended on the simulated line. Unpaced,
        // every byte arrives at once; paced, a transmission (a reply, or the echo of a host
        // write) goes whole once its last byte is due, or, the early way, in two writes: what has
        // arrived when its first byte is due, and the rest when the last one is.
        out.clear();
        choose();
        const Nanos now = clock();
        const Nanos end = bus.next_host_burst_end();
        const bool completes = end <= now;
        if (completes) {
            bus.take_host_rx(now, out);
        } else if (chosen && early && !piece_sent && bus.next_host_rx() <= now) {
            bus.take_host_rx(now, out);
            piece_sent = true;
        }
        if (!out.empty()) {
            IoResult w = detail::fd_write(fd, out, pty.path());
            if (options.log) options.log->record(false, out, unix_ns());
            if (w.status != IoStatus::ok) {
                error = w.message;
                break;
            }
        }
        if (completes && chosen) {
            chosen = false;
            // A reply with nothing after it: the client's next bytes answer it.
            if (bus.next_host_rx() == kNever) {
                turnaround_from = end;
                turnaround_early = early;
            }
        }
        // Paced: simulate ahead (at most kLookahead) until the next byte for the host is
        // scheduled, so that the loop wakes for replies, when their bytes are due, and not once
        // per byte the devices hear; a late wake-up then delays only the delivery.
        if (paced) {
            const Nanos horizon = clock() + kLookahead;
            while (bus.next_host_rx() == kNever) {
                const Nanos e = bus.next_event();
                if (e == kNever || e > horizon) break;
                bus.run_until(e);
            }
        }
        choose();
        const Nanos deliver = bus.next_host_burst_end();
        Nanos wake = deliver != kNever ? deliver : bus.next_event();
        bool wake_for_delivery = false;
        if (paced && deliver != kNever) {
            // Within the margin of a delivery: watch the clock (at most kMaxSpin) rather than
            // sleep past it. Host bytes arriving meanwhile are read right after, stamped later
            // than they came: later on the simulated line, never earlier.
            if (deliver - clock() <= lateness.margin()) {
                while (clock() < deliver) {
#if defined(__x86_64__) || defined(__i386__)
                    __builtin_ia32_pause();
#endif
                }
                continue;
            }
            wake = deliver - lateness.margin();
            wake_for_delivery = true;
            // The early piece needs no precision: it only wakes the client's core ahead.
            if (early && !piece_sent && bus.next_host_rx() < wake) {
                wake = bus.next_host_rx();
                wake_for_delivery = false;
            }
        }
        timespec ts{};
        timespec* tsp = nullptr;
        if (wake != kNever) {
            const Nanos left = std::max<Nanos>(wake - clock(), 0);
            ts = {static_cast<time_t>(left / 1'000'000'000), static_cast<long>(left % 1'000'000'000)};
            tsp = &ts;
        }
        pollfd p{fd, POLLIN, 0};
        const int n = ppoll(&p, 1, tsp, &during);
        if (n < 0) {
            if (errno == EINTR) continue;
            error = fmt::format("{}: poll failed: {}", pty.path(), std::strerror(errno));
            break;
        }
        if (n == 0 && wake_for_delivery) lateness.observe(clock() - wake);
        if (n == 0 || !(p.revents & POLLIN)) continue;
        // The bytes were there when ppoll returned: their time on the simulated line starts
        // then (still after the client wrote them), not a read system call later.
        const Nanos t = clock();
        const ssize_t got = ::read(fd, buf, sizeof buf);
        if (got > 0) {
            if (turnaround_from != kNever) {
                chooser.observe(turnaround_early, t - turnaround_from);
                turnaround_from = kNever;
            }
            if (options.log) options.log->record(true, std::span(buf, static_cast<size_t>(got)), unix_ns());
            bus.host_send(std::span(buf, static_cast<size_t>(got)), t);
        } else if (got < 0 && errno != EAGAIN && errno != EINTR && errno != EIO) {
            error = fmt::format("{}: read failed: {}", pty.path(), std::strerror(errno));
            break;
        }
    }
    sigprocmask(SIG_SETMASK, &old, nullptr);
    return error;
}

}  // namespace arm::sim
