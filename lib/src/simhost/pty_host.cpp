// The device end of a pseudo terminal, and the loop that serves a simulated bus on it
// (sim.hpp: PtyHost, serve_pty), for arm-bus-sim.
#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <thread>

#include "arm/simhost/pty_host.hpp"
#include "arm/simhost/pty_latency.hpp"
#include "arm/transport/fd_io.hpp"
#include "simhost/line_rate.hpp"
#include "simhost/pacing.hpp"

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

// Pins the calling thread to `cpu` (-1: leaves it where the scheduler puts it). Where pinning
// is refused (a cpuset without that CPU) the thread also stays where the scheduler puts it, so
// that placement is measured as the unpinned one.
void pin_this_thread(int cpu) {
    if (cpu < 0) return;
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    pthread_setaffinity_np(pthread_self(), sizeof set, &set);
}

}  // namespace

// Both ends are threads of this process. (A client is another process, and a hop between
// processes, which also switches address spaces, measured longer here: 8-10 µs at the shortest
// against 5-6 µs; credited whole, that handed replies over up to 8 µs early, so the shorter
// measure is the one taken.) Each hop includes waking a sleeping reader: the cost the latency
// credit stands for. (Real-time priority would not take other load out of the measure: a pty hands
// the bytes to the reader through a kernel worker of normal priority, which then waits behind
// the real-time writer as well; tried on this VM, SCHED_FIFO hops measured 21 µs, normal ones
// 5-7 µs.)
bool measure_pty_hops(int round_trips, int cpu_master, int cpu_slave, HopPattern pattern,
                      std::vector<Nanos>& hops, std::string& error) {
    auto pty = PtyHost::open(error);
    if (!pty) return false;
    const int m = pty->master_fd();
    const bool reply = pattern == HopPattern::reply;
    // The line end: non-blocking for ppoll; for the blocking read, VMIN 0 and VTIME 10 (a read
    // returns with the first byte, or with none after 1 s, so that a lost byte cannot hang it).
    const int flags = O_RDWR | O_NOCTTY | O_CLOEXEC | (reply ? 0 : O_NONBLOCK);
    const int s = ::open(pty->path().c_str(), flags);
    if (s < 0) {
        error = fmt::format("{}: cannot open: {}", pty->path(), std::strerror(errno));
        return false;
    }
    if (reply) {
        termios t{};
        tcgetattr(s, &t);
        t.c_cc[VMIN] = 0;
        t.c_cc[VTIME] = 10;
        tcsetattr(s, TCSANOW, &t);
    }
    std::atomic<Nanos> written{0};  // steady_now() just before the last write [ns]
    std::atomic<bool> failed{false};
    std::vector<Nanos> hops_m, hops_s;
    // Writes first if `starts` (each write paced first if `pace`); then, per round trip, waits
    // for the other end's byte (1 s at most: ppoll, or a blocking read if `blocking`), stamps
    // the hop, and answers.
    const auto run = [&](int fd, int cpu, bool starts, bool blocking, bool pace,
                         std::vector<Nanos>& out) {
        pin_this_thread(cpu);
        const std::uint8_t byte = 0x55;
        std::uint8_t got[16];
        const auto send = [&] {
            if (pace) {
                // As serve_pty before a delivery: a timed sleep, then the clock watched.
                constexpr timespec kSleep{0, 100'000};
                nanosleep(&kSleep, nullptr);
                const Nanos until = detail::steady_now() + 50'000;
                while (detail::steady_now() < until) detail::cpu_relax();
            }
            written.store(detail::steady_now());
            if (::write(fd, &byte, 1) != 1) failed = true;
        };
        if (starts) send();
        for (int i = 0; i < round_trips && !failed; ++i) {
            if (!blocking) {
                pollfd p{fd, POLLIN, 0};
                const timespec limit{1, 0};
                if (ppoll(&p, 1, &limit, nullptr) != 1) {
                    failed = true;
                    break;
                }
            }
            const Nanos woke = detail::steady_now();
            if (::read(fd, got, sizeof got) < 1) {
                failed = true;
                break;
            }
            // A blocking read's hop ends when the read returns: the moment such a client holds
            // the byte.
            const Nanos t = blocking ? detail::steady_now() : woke;
            out.push_back(t - written.load());
            // The starter's last read ends the exchange.
            if (!starts || i + 1 < round_trips) send();
        }
    };
    std::thread a(run, m, cpu_master, true, false, reply, std::ref(hops_m));
    std::thread b(run, s, cpu_slave, false, reply, false, std::ref(hops_s));
    a.join();
    b.join();
    ::close(s);
    if (failed) {
        error = fmt::format("{}: the latency self-test got no answer", pty->path());
        return false;
    }
    hops.insert(hops.end(), hops_m.begin(), hops_m.end());
    hops.insert(hops.end(), hops_s.begin(), hops_s.end());
    return true;
}

PtyLatency measure_pty_latency(int round_trips, std::string& error) {
    // Placements: both threads on one core, for each CPU id below the online count (at most
    // kMaxCpus; ids numbered from 0, as on the machines this runs on), whether
    // or not this process is pinned (a client that shares the simulator's core; a hop is fastest
    // there, unless other tasks keep that core busy, which lengthens every hop measured on it:
    // on this project's shared 2-core VM a loaded core's shortest hop measured 15-20 µs, an idle
    // one's 5 µs, and an idle one is what a later client may find); on two cores (a client beside
    // it); and where the scheduler puts them. All of them in kRounds rounds kPause apart, so that
    // a burst of load elsewhere cannot inflate them all. The credit is the shortest hop of all.
    constexpr int kRounds = 3, kMaxCpus = 4;
    constexpr timespec kPause{0, 5'000'000};
    std::vector<int> cpus;
    const long online = sysconf(_SC_NPROCESSORS_ONLN);
    for (int c = 0; c < std::min<long>(online, kMaxCpus); ++c) cpus.push_back(c);
    std::vector<std::pair<int, int>> placements;
    for (int c : cpus) placements.emplace_back(c, c);
    if (cpus.size() > 1) placements.emplace_back(cpus[0], cpus[1]);
    placements.emplace_back(-1, -1);
    std::vector<Nanos> hops;
    for (int round = 0; round < kRounds; ++round) {
        if (round > 0) nanosleep(&kPause, nullptr);
        for (const auto& [cm, cs] : placements)
            for (HopPattern pattern : {HopPattern::ping_pong, HopPattern::reply})
                if (!measure_pty_hops(round_trips, cm, cs, pattern, hops, error)) return {};
    }
    std::sort(hops.begin(), hops.end());
    PtyLatency r;
    r.hops = static_cast<int>(hops.size());
    if (!hops.empty()) {
        r.shortest = std::max<Nanos>(hops.front(), 0);
        r.credit = detail::credit_from_shortest_hop(r.shortest);
        r.median = hops[hops.size() / 2];
    }
    return r;
}

// How far a paced bus may be simulated ahead of the wall clock: enough for a request on the
// wire and an RX-64's default 500 µs return delay, short against motion (0.76° at full speed).
constexpr Nanos kLookahead = 2'000'000;

namespace {

// The state of serve_pty's loop between its turns; serve_once is one turn: deliver what is
// due, simulate ahead, wait for the next delivery or the client's bytes, and read those.
class PtyServer {
public:
    PtyServer(Bus& bus, PtyHost& pty, const ServeOptions& options, const sigset_t& during)
        : bus_(bus),
          pty_(pty),
          options_(options),
          during_(during),
          start_(detail::steady_now()),
          paced_(bus.byte_time() > 0),
          credit_(paced_ ? options.latency_credit : 0),
          fd_(pty.master_fd()),
          next_tick_(options.on_tick && options.tick_period > 0 ? 0 : kNever) {}

    //! One turn of the loop; false (and `error` set) when serving failed.
    bool serve_once() {
        bus_.run_until(clock());
        tick();
        if (!deliver_due_bytes()) return false;
        if (paced_) simulate_ahead();
        choose();
        Wake wake;
        if (!plan_wake(wake)) return true;  // spun up to a delivery: deliver it next turn
        return wait_and_read(wake);
    }

    std::string error;

private:
    struct Wake {
        Nanos at = kNever;              // clock() time to wake at, or kNever
        bool for_delivery = false;      // ... for a paced delivery (its lateness is learnt)
    };

    Nanos clock() const { return detail::steady_now() - start_; }

    // options.on_tick once its time has come, at the bus's time (paced, the bus may have run a
    // little ahead of the clock: the devices' state is that of bus_.now()).
    void tick() {
        if (next_tick_ == kNever || clock() < next_tick_) return;
        options_.on_tick(bus_.now());
        while (next_tick_ <= clock()) next_tick_ += options_.tick_period;
    }

    // Picks the way (early or whole) for the transmission now pending, once.
    void choose() {
        if (paced_ && !chosen_ && bus_.next_host_burst_end() != kNever) {
            early_ = chooser_.pick();
            chosen_ = true;
            piece_sent_ = false;
        }
    }

    // No byte goes to the host before its stop bit has ended on the simulated line. Unpaced,
    // every byte arrives at once; paced, a transmission (a reply, or the echo of a host
    // write) goes whole once its last byte is due, or, the early way, in two writes: what has
    // arrived when its first byte is due, and the rest when the last one is.
    bool deliver_due_bytes() {
        out_.clear();
        choose();
        // With the latency credit, "due" is h before the byte's time on the line: the host
        // holds it no sooner than that time.
        const Nanos now = clock();
        const Nanos end = bus_.next_host_burst_end();
        const bool completes = credit_.write_time(end) <= now;
        if (completes) {
            bus_.take_host_rx(now + credit_.h(), out_);
        } else if (chosen_ && early_ && !piece_sent_ && credit_.write_time(bus_.next_host_rx()) <= now) {
            bus_.take_host_rx(now + credit_.h(), out_);
            piece_sent_ = true;
        }
        if (!out_.empty()) {
            IoResult w = detail::fd_write(fd_, out_, pty_.path());
            if (options_.log) options_.log->record(false, out_, unix_ns());
            if (w.status != IoStatus::ok) {
                error = w.message;
                return false;
            }
        }
        if (completes && chosen_) {
            chosen_ = false;
            // A reply with nothing after it: the client's next bytes answer it.
            if (bus_.next_host_rx() == kNever) {
                turnaround_from_ = end;
                turnaround_early_ = early_;
            }
        }
        return true;
    }

    // Paced: simulate ahead (at most kLookahead) until the next byte for the host is
    // scheduled, so that the loop wakes for replies, when their bytes are due, and not once
    // per byte the devices hear; a late wake-up then delays only the delivery.
    void simulate_ahead() {
        const Nanos horizon = clock() + kLookahead;
        while (bus_.next_host_rx() == kNever) {
            const Nanos e = bus_.next_event();
            if (e == kNever || e > horizon) break;
            bus_.run_until(e);
        }
    }

    // When to wake next; false after watching the clock up to a delivery within the margin.
    bool plan_wake(Wake& wake) {
        const Nanos deliver = credit_.write_time(bus_.next_host_burst_end());
        wake.at = deliver != kNever ? deliver : bus_.next_event();
        if (!paced_ || deliver == kNever) return true;
        // Within the margin of a delivery: watch the clock (at most kMaxSpin) rather than
        // sleep past it. Host bytes arriving meanwhile are read right after, stamped later
        // than they came: later on the simulated line, never earlier.
        if (deliver - clock() <= lateness_.margin()) {
            while (clock() < deliver) detail::cpu_relax();
            return false;
        }
        wake.at = deliver - lateness_.margin();
        wake.for_delivery = true;
        // The early piece needs no precision: it only wakes the client's core ahead.
        if (early_ && !piece_sent_ && credit_.write_time(bus_.next_host_rx()) < wake.at) {
            wake.at = credit_.write_time(bus_.next_host_rx());
            wake.for_delivery = false;
        }
        return true;
    }

    // Waits (ppoll, signals let through) until `wake` or the client's bytes, and passes those
    // to the bus; false (and `error` set) when polling or reading failed.
    bool wait_and_read(const Wake& planned) {
        // A tick due before the planned wake-up wakes the loop instead (not for a delivery).
        const Wake wake = next_tick_ < planned.at ? Wake{next_tick_, false} : planned;
        timespec ts{};
        timespec* tsp = nullptr;
        if (wake.at != kNever) {
            const Nanos left = std::max<Nanos>(wake.at - clock(), 0);
            ts = {static_cast<time_t>(left / 1'000'000'000), static_cast<long>(left % 1'000'000'000)};
            tsp = &ts;
        }
        pollfd p{fd_, POLLIN, 0};
        const Nanos waiting_since = clock();
        const int n = ppoll(&p, 1, tsp, &during_);
        if (n < 0) {
            if (errno == EINTR) return true;
            error = fmt::format("{}: poll failed: {}", pty_.path(), std::strerror(errno));
            return false;
        }
        if (n == 0 && wake.for_delivery) lateness_.observe(clock() - wake.at);
        if (n == 0 || !(p.revents & POLLIN)) return true;
        return read_client_bytes(waiting_since);
    }

    // The bytes were there when ppoll returned: their time on the simulated line starts
    // then (still after the client wrote them), not a read system call later; with the
    // latency credit, one pty hop before then, but not before this wait began.
    bool read_client_bytes(Nanos waiting_since) {
        const Nanos t = clock();
        const ssize_t got = ::read(fd_, buf_, sizeof buf_);
        if (got > 0) {
            if (turnaround_from_ != kNever) {
                chooser_.observe(turnaround_early_, t - turnaround_from_);
                turnaround_from_ = kNever;
            }
            const auto bytes = std::span(buf_, static_cast<size_t>(got));
            if (options_.log) options_.log->record(true, bytes, unix_ns());
            // Only the bytes that woke ppoll surely took a whole hop; a later write may have
            // joined them before the read. So the first byte may not end on the line before
            // the read returned: then no byte of this read ends before it was written.
            const Nanos start =
                std::max(credit_.request_start(t, waiting_since), clock() - bus_.byte_time());
            // The bytes go on the line at the rate the client set: only servos at that rate
            // hear them (a rate that cannot be read leaves the bus's own).
            if (const int rate = detail::pty_line_rate(fd_); rate > 0) bus_.set_host_rate(rate);
            bus_.host_send(bytes, start);
        } else if (got < 0 && errno != EAGAIN && errno != EINTR && errno != EIO) {
            error = fmt::format("{}: read failed: {}", pty_.path(), std::strerror(errno));
            return false;
        }
        return true;
    }

    Bus& bus_;
    PtyHost& pty_;
    const ServeOptions& options_;
    const sigset_t during_;  // the signal mask while waiting: SIGINT and SIGTERM let through
    const Nanos start_;
    const bool paced_;
    const detail::LatencyCredit credit_;
    const int fd_;
    detail::WakeLateness lateness_;
    detail::DeliveryChooser chooser_;
    bool chosen_ = false;      // a way is picked for the transmission now pending (paced)
    bool early_ = false;       // ... and it is the early one
    bool piece_sent_ = false;  // ... whose early piece went out
    Nanos turnaround_from_ = kNever;  // due time of the last reply, until the client answers it
    bool turnaround_early_ = false;
    std::vector<std::uint8_t> out_;
    std::uint8_t buf_[4096];
    Nanos next_tick_;  // clock() time of the next on_tick, kNever when there is none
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
    PtyServer server(bus, pty, options, during);
    while (!(options.stop && *options.stop) && server.serve_once()) {
    }
    sigprocmask(SIG_SETMASK, &old, nullptr);
    return server.error;
}

}  // namespace arm::sim
