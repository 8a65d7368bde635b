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

namespace {

// The longest a paced delivery watches the clock instead of sleeping [ns]. Timer wake-ups later
// than this are preemption, not timer latency, and spinning longer would take a shared core
// from the host it serves.
constexpr Nanos kMaxSpin = 100'000;

// How late a timed ppoll wakes, learnt from the wake-ups themselves. Even with 1 ns timer slack
// a 90 µs ppoll wakes 25-30 µs late on this project's 2-core VM (KVM's timer emulation; 75 µs
// with the default 50 µs slack), about three byte times at 1 Mbit/s. So the pacer sleeps until
// margin() before a delivery is due and watches the clock for the rest. Mean and mean deviation
// are smoothed as TCP smooths round-trip times (gains 1/8 and 1/4); the margin is mean + 4 dev,
// which covers about 90-95 % of the wake-ups measured here.
class WakeLateness {
public:
    void observe(Nanos late) {
        late = std::clamp<Nanos>(late, 0, kMaxSpin);
        const Nanos err = late - mean_;
        mean_ += err / 8;
        dev_ += (std::abs(err) - dev_) / 4;
    }
    Nanos margin() const { return std::min<Nanos>(mean_ + 4 * dev_, kMaxSpin); }

private:
    Nanos mean_ = 0, dev_ = 0;  // [ns]
};

}  // namespace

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
    WakeLateness lateness;
    const int fd = pty.master_fd();
    std::vector<std::uint8_t> out;
    std::uint8_t buf[4096];
    std::string error;
    while (!(options.stop && *options.stop)) {
        bus.run_until(clock());
        // A transmission (a reply, or the echo of a host write) goes to the host in one write
        // once its last stop bit has ended: never a byte before its time, and one wake-up of the
        // host per reply rather than one per byte. Unpaced, every byte arrives at once.
        out.clear();
        if (const Nanos now = clock(); bus.next_host_burst_end() <= now) bus.take_host_rx(now, out);
        if (!out.empty()) {
            IoResult w = detail::fd_write(fd, out, pty.path());
            if (options.log) options.log->record(false, out, unix_ns());
            if (w.status != IoStatus::ok) {
                error = w.message;
                break;
            }
        }
        // Paced: simulate ahead (at most kLookahead) until the next byte for the host is
        // scheduled, so that the loop wakes once per reply, when its last byte is due, and
        // not once per byte the devices hear; a late wake-up then delays only the delivery.
        if (paced) {
            const Nanos horizon = clock() + kLookahead;
            while (bus.next_host_rx() == kNever) {
                const Nanos e = bus.next_event();
                if (e == kNever || e > horizon) break;
                bus.run_until(e);
            }
        }
        const Nanos deliver = bus.next_host_burst_end();
        Nanos wake = deliver != kNever ? deliver : bus.next_event();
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
        if (n == 0 && paced && deliver != kNever) lateness.observe(clock() - wake);
        if (n == 0 || !(p.revents & POLLIN)) continue;
        // The bytes were there when ppoll returned: their time on the simulated line starts
        // then (still after the client wrote them), not a read system call later.
        const Nanos t = clock();
        const ssize_t got = ::read(fd, buf, sizeof buf);
        if (got > 0) {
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
