// arm-monitor: a live view of every servo on a port (position, velocity, current or load,
// voltage, temperature, moving, error bits by name) at --rate, as a table on a terminal and as
// plain lines otherwise, with a CSV or JSON Lines log. The reading and the views are
// arm::monitor's (lib/include/arm/monitor/); this finds the servos, keeps the pace and prints.
#include <fmt/ranges.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <csignal>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "arm/base/number_range.hpp"
#include "arm/base/rate_schedule.hpp"
#include "arm/connect/connect.hpp"
#include "arm/monitor/monitor.hpp"
#include "arm/protocol/dxl2.hpp"
#include "arm/transport/latency_timer.hpp"
#include "arm/transport/scan.hpp"
#include "arm/transport/timed_pacer.hpp"
#include "cli.hpp"

namespace {

constexpr const char* kTool = "arm-monitor";
constexpr arm::NumberRange kRateHz{0.1, 1000, "Hz"};
constexpr arm::NumberRange kDurationS{0, 1e6, "s"};
// The X series' default rate is 57,600 bit/s, but arms are commonly run at 1 Mbit/s.
constexpr int kDefaultBaud = 1'000'000;

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int sig) { g_stop = sig; }

struct Options {
    std::string port, protocol = "both", log, log_format;
    int baud = kDefaultBaud, retries = 2;
    std::vector<int> ids;
    double rate_hz = 10, duration_s = 0, latency_ms = 20;
    long count = 0;
    bool plain = false, echo = false, quiet = false;
};

// The keyboard of the live view: no line buffering or echo while it runs, so that 'q' quits.
class Keyboard {
public:
    explicit Keyboard(bool use) {
        if (!use || tcgetattr(STDIN_FILENO, &saved_) != 0) return;
        termios raw = saved_;
        raw.c_lflag &= ~static_cast<tcflag_t>(ICANON | ECHO);
        raw.c_cc[VMIN] = 0;
        raw.c_cc[VTIME] = 0;
        active_ = tcsetattr(STDIN_FILENO, TCSANOW, &raw) == 0;
    }
    ~Keyboard() {
        if (active_) tcsetattr(STDIN_FILENO, TCSANOW, &saved_);
    }
    Keyboard(const Keyboard&) = delete;
    Keyboard& operator=(const Keyboard&) = delete;
    //! 'q' (or Q) was typed since the last call.
    bool quit_typed() {
        if (!active_) return false;
        char c = 0;
        while (read(STDIN_FILENO, &c, 1) == 1)
            if (c == 'q' || c == 'Q') return true;
        return false;
    }

private:
    termios saved_{};
    bool active_ = false;
};

int terminal_width() {
    winsize ws{};
    if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0) return ws.ws_col;
    return 80;
}

// The screen redrawn in place: home, each line then clear-to-end, then clear what is below.
void draw(const std::string& table) {
    std::string screen = "\x1b[H";
    size_t start = 0;
    while (start < table.size()) {
        const size_t end = table.find('\n', start);
        screen += table.substr(start, end - start) + "\x1b[K\n";
        if (end == std::string::npos) break;
        start = end + 1;
    }
    screen += "q quits\x1b[K\n\x1b[J";
    std::fwrite(screen.data(), 1, screen.size(), stdout);
}

// The servos of --id, each identified by a PING on `port`; nullopt when the port failed.
std::optional<std::vector<arm::setup::Servo>> identify_servos(const Options& opt, arm::Transport& port,
                                                              const arm::setup::LinkOptions& link) {
    std::vector<arm::setup::Servo> servos;
    const int protocol = opt.protocol == "both" ? 0 : std::stoi(opt.protocol);
    for (int id : opt.ids) {
        arm::setup::Servo s;
        const arm::setup::Outcome o = arm::setup::identify(port, opt.baud, id, protocol, link, s);
        if (!o.ok()) fmt::print(stderr, "{}: {}\n", kTool, arm::printable_text(o.message));
        if (o.status == arm::setup::Status::io_error) return std::nullopt;
        if (o.ok()) servos.push_back(s);
    }
    return servos;
}

// Every servo a scan of the line at --baud finds; nullopt when the port failed.
std::optional<std::vector<arm::setup::Servo>> scan_servos(const Options& opt, const arm::scan::OpenAt& open) {
    arm::scan::Options so;
    so.rates = {opt.baud};
    so.protocol1 = opt.protocol != "2";
    so.protocol2 = opt.protocol != "1";
    so.echo = opt.echo;
    so.reply_margin = static_cast<arm::Nanos>(opt.latency_ms * 1e6);
    std::string error;
    const auto progress = [&](std::string_view line) {
        if (!opt.quiet) fmt::print(stderr, "{}: {}\n", kTool, line);
    };
    const std::vector<arm::scan::Found> found = arm::scan::scan(open, so, progress, error);
    if (!error.empty()) {
        fmt::print(stderr, "{}: {}\n", kTool, error);
        return std::nullopt;
    }
    for (const arm::scan::Found& f : found)
        if (f.model.empty())
            fmt::print(stderr, "{}: id {} (Protocol {}.0, model number {}) is a model the registry does not know: not watched\n",
                       kTool, f.id, f.protocol, f.model_number);
    return arm::monitor::servos_of(found);
}

struct Log {
    std::FILE* file = nullptr;
    bool json = false;
    ~Log() {
        if (file) std::fclose(file);
    }
};

void add_options(CLI::App& app, Options& opt) {
    app.add_option("-p,--port", opt.port, "Serial port, pty, or sim[:MODEL] (the simulated bus in this process)")
        ->required()->type_name("PORT");
    app.add_option("-b,--baud", opt.baud, "Line rate [bit/s]")->check(CLI::Range(300, 4500000))->capture_default_str();
    app.add_option("--protocol", opt.protocol, "Which servos: Protocol 1, 2 or both")
        ->check(CLI::IsMember({"1", "2", "both"}))->capture_default_str();
    app.add_option("-i,--id", opt.ids,
                   "Watch only these ids (repeatable, or comma-separated); default: every servo a scan of the line "
                   "finds (a broadcast PING for 2.0, a PING of every id for 1.0)")
        ->delimiter(',')->check(CLI::Range(0, 253))->type_name("ID");
    app.add_option("-r,--rate", opt.rate_hz, "Refreshes a second [Hz]; a refresh is one READ of every servo")
        ->check(armcli::in_range(kRateHz))->type_name("HZ")->capture_default_str();
    app.add_option("-n,--count", opt.count, "Stop after N refreshes (default: run until q, SIGINT or SIGTERM)")
        ->check(CLI::Range(1L, 1'000'000'000L))->type_name("N");
    app.add_option("--duration", opt.duration_s, "Stop after S seconds (0: no limit)")->check(armcli::in_range(kDurationS))->type_name("S");
    app.add_option("--log", opt.log, "Also write every sample to FILE: CSV, or JSON Lines for a name ending in .jsonl or .json")
        ->type_name("FILE");
    app.add_option("--log-format", opt.log_format, "The log's format, whatever its name")
        ->check(CLI::IsMember({"csv", "jsonl"}));
    app.add_flag("--plain", opt.plain,
                 "Plain lines (one per servo and refresh, key=value) even on a terminal; they are what a pipe or "
                 "file gets anyway");
    app.add_flag("-q,--quiet", opt.quiet, "No scan progress or summary on standard error");
    armcli::add_link_options(app, opt.retries, opt.latency_ms, opt.echo);
}

bool open_log(const Options& opt, Log& log) {
    if (opt.log.empty()) return true;
    log.json = opt.log_format.empty() ? opt.log.ends_with(".jsonl") || opt.log.ends_with(".json") : opt.log_format == "jsonl";
    log.file = std::fopen(opt.log.c_str(), "w");
    if (!log.file) {
        fmt::print(stderr, "{}: --log {}: {}\n", kTool, arm::printable_quote(opt.log), std::strerror(errno));
        return false;
    }
    return true;
}

// The samples into the log, flushed; false when the file cannot take them (a full disk).
bool write_log(Log& log, const std::vector<arm::monitor::WatchPlan>& plans, const std::vector<arm::monitor::Sample>& samples) {
    if (!log.file) return true;
    for (size_t i = 0; i < samples.size(); ++i) {
        const std::string line = (log.json ? arm::monitor::json_line(plans[i], samples[i]) : arm::monitor::csv_row(plans[i], samples[i])) + "\n";
        std::fwrite(line.data(), 1, line.size(), log.file);
    }
    return std::fflush(log.file) == 0 && !std::ferror(log.file);
}

}  // namespace

static int run(int argc, char** argv) {
    CLI::App app{
        "Watch every Dynamixel servo on a port: position, velocity, current or load, voltage, temperature, "
        "moving and its error bits by name, one READ per servo at --rate. On a terminal a table redrawn in "
        "place (q quits); otherwise one plain key=value line per servo and refresh. --log writes CSV or JSON "
        "Lines. At the end it says the rate achieved and how many refreshes were missed (a refresh that "
        "took longer than a period skips the ones it overran).",
        kTool};
    armcli::configure_app(app, kTool);
    Options opt;
    add_options(app, opt);
    if (int rc = armcli::parse(app, argc, argv); rc >= 0) return rc;
    if (opt.protocol == "2")
        for (int id : opt.ids)
            if (id > arm::dxl2::kMaxId) {
                fmt::print(stderr, "{}: id {} is no Protocol 2.0 id (0 to {})\n", kTool, id, arm::dxl2::kMaxId);
                return armcli::kExitUsage;
            }
    if (const std::string w = arm::latency_timer_warning(opt.port); !w.empty()) fmt::print(stderr, "{}: {}\n", kTool, w);
    Log log;
    if (!open_log(opt, log)) return armcli::kExitUsage;

    const arm::Model sim_model = *arm::builtin_model("ai-arm");
    const arm::scan::OpenAt open = [&](int baud) { return arm::open_port(opt.port, baud, sim_model); };
    const arm::setup::LinkOptions link{opt.retries, opt.latency_ms, opt.echo};
    // A scan opens the port afresh for its rate (and closes it): the port to watch on is opened
    // after it; with --id the servos are identified on that port.
    std::optional<std::vector<arm::setup::Servo>> servos;
    if (opt.ids.empty()) servos = scan_servos(opt, open);
    arm::OpenResult opened = open(opt.baud);
    if (!opened.transport) {
        fmt::print(stderr, "{}: {}\n", kTool, opened.error);
        return armcli::kExitIo;
    }
    std::unique_ptr<arm::Transport> port = std::move(opened.transport);
    if (!opt.ids.empty()) servos = identify_servos(opt, *port, link);
    if (!servos) return armcli::kExitIo;
    if (servos->empty()) {
        fmt::print(stderr, "{}: no servo answers on {} at {} bit/s ('arm-scan --port {}' looks at every rate)\n", kTool,
                   opt.port, opt.baud, opt.port);
        return armcli::kExitNoReply;
    }

    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    // SIGQUIT and SIGHUP too, so that no way out leaves the terminal without echo (~Keyboard).
    for (int sig : {SIGINT, SIGTERM, SIGQUIT, SIGHUP}) sigaction(sig, &sa, nullptr);
    // A reader that went away (arm-monitor | head) shows as a failed write, checked each refresh.
    signal(SIGPIPE, SIG_IGN);

    arm::monitor::Watcher watcher(*port, *servos, link);
    const auto& plans = watcher.plans();
    const bool screen = !opt.plain && isatty(STDOUT_FILENO);
    Keyboard keyboard(screen && isatty(STDIN_FILENO));
    if (log.file && !log.json) fmt::print(log.file, "{}\n", arm::monitor::csv_header(plans));
    if (screen) fmt::print("\x1b[2J");

    arm::RateSchedule schedule(static_cast<arm::Nanos>(1e9 / opt.rate_hz));
    arm::TimedPacer pacer(*port);
    const arm::Nanos end = opt.duration_s > 0 ? static_cast<arm::Nanos>(opt.duration_s * 1e9) : 0;
    const arm::Nanos start = port->now();
    long no_reply = 0;
    bool quit = false, port_failed = false, output_failed = false;
    const auto stopped = [&] { return g_stop != 0 || (quit = quit || keyboard.quit_typed()); };
    while (!stopped() && (opt.count == 0 || schedule.taken_count() < opt.count)) {
        if (end && schedule.due() >= end) break;
        if (!pacer.wait_until(schedule.due(), stopped)) break;
        const arm::Nanos started = port->now() - start;
        const std::vector<arm::monitor::Sample> samples = watcher.poll_all(started);
        schedule.taken(started, port->now() - start);
        for (const auto& s : samples) {
            no_reply += s.state != arm::monitor::SampleState::ok;
            port_failed = port_failed || s.state == arm::monitor::SampleState::port_failed;
        }
        if (!write_log(log, plans, samples)) {
            fmt::print(stderr, "{}: --log {}: {}\n", kTool, arm::printable_quote(opt.log), std::strerror(errno));
            output_failed = true;
            break;
        }
        if (screen) {
            const arm::Nanos t = port->now() - start;
            const arm::monitor::RunStatus st{opt.port, opt.baud, opt.rate_hz, schedule.achieved_hz(), schedule.taken_count(),
                                             schedule.missed(), t};
            draw(arm::monitor::table_view(st, plans, samples, terminal_width()));
        } else {
            for (size_t i = 0; i < samples.size(); ++i) fmt::print("{}\n", arm::monitor::plain_line(plans[i], samples[i]));
        }
        // glibc drops what a failed write held and lets later writes "succeed": ask each time.
        if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
            output_failed = true;
            break;
        }
        if (port_failed) {
            fmt::print(stderr, "{}: {}\n", kTool, arm::printable_text(samples.back().problem));
            break;
        }
    }
    const arm::Nanos elapsed = port->now() - start;
    if (!opt.quiet)
        fmt::print(stderr, "{}: {} refresh{} of {} servo{} in {:.2f} s: {:.2f} Hz achieved of {:.2f}, {} missed, {} sample{} without a reply\n",
                   kTool, schedule.taken_count(), schedule.taken_count() == 1 ? "" : "es", plans.size(),
                   plans.size() == 1 ? "" : "s", static_cast<double>(elapsed) / 1e9, schedule.achieved_hz(), opt.rate_hz,
                   schedule.missed(), no_reply, no_reply == 1 ? "" : "s");
    if (port_failed || output_failed) return armcli::kExitIo;
    if (g_stop == SIGINT || g_stop == SIGTERM) return 128 + g_stop;
    if (g_stop) return armcli::kExitInterrupted;  // SIGQUIT, SIGHUP: stopped like SIGINT
    return armcli::kExitOk;
}

int main(int argc, char** argv) {
    // fmt throws when a write to a closed pipe or a full disk fails: an I/O error, said, with
    // the terminal restored on the way out (~Keyboard).
    try {
        return run(argc, argv);
    } catch (const std::exception& e) {
        fmt::print(stderr, "{}: {}\n", kTool, arm::printable_text(e.what()));
        return armcli::kExitIo;
    }
}
