// arm-send: sends packets (from arm-packet-encode) to a bus one transaction at a time and prints
// each transaction: the request and its replies decoded as arm-packet-decode prints them, and the
// round-trip time. Refuses packets that would move a joint outside the model's limits.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <set>
#include <type_traits>

#include "arm/connect/open_port.hpp"
#include "arm/kinematics/fk.hpp"
#include "arm/protocol/command.hpp"
#include "arm/protocol/framer.hpp"
#include "arm/protocol/packet_text.hpp"
#include "arm/protocol/reply_errors.hpp"
#include "arm/protocol/request_checks.hpp"
#include "arm/protocol/request_guard.hpp"
#include "arm/protocol/timed_stream.hpp"
#include "arm/records/hex_line.hpp"
#include "arm/registry/registry.hpp"
#include "arm/records/time_field.hpp"
#include "arm/base/latency_stats.hpp"
#include "arm/transport/bus_master.hpp"
#include "arm/transport/fd_io.hpp"
#include "arm/transport/latency_timer.hpp"
#include "arm/transport/port.hpp"
#include "arm/transport/timed_pacer.hpp"
#include "arm/sim/servo_bus.hpp"
#include "arm/simhost/sim_port.hpp"
#include "cli.hpp"
#include "dxl2_session.hpp"
#include "packet_lines.hpp"
#include "servo_cli.hpp"

namespace {

// The ranges of the options (docs/cli.md "Numbers"). --rate's floor keeps the period between
// packets (1 / rate) within the nanosecond clock.
constexpr arm::NumberRange kToleranceDeg = arm::above(0, 360, "deg");
constexpr arm::NumberRange kSettleTimeoutS = arm::above(0, 86400, "s");
constexpr arm::NumberRange kRateHz{0.01, 1e5, "Hz"};

volatile sig_atomic_t g_stop = 0;
extern "C" void on_signal(int sig) { g_stop = sig; }

constexpr const char* kTool = "arm-send";

struct Options {
    armcli::ModelOptions model;
    armcli::ServoOptions servo;  //!< --protocol dxl2 and --servo: 2.0 servos without an arm
    std::string servos;          //!< --servos MODEL:IDS,...: each id's model
    std::string port;
    int baud = 0;
    std::string input = "bin";
    std::string clock = "first";  //!< what a timed packet's t= counts from: first, monotonic
    bool json = false, quiet = false, sequential = false, unsafe = false, dry_run = false;
    bool torque_off = false, echo = false, list_ports = false, keep_going = false, read_back = false;
    double rate = 0, latency_ms = 20, tolerance_deg = 1.0, settle_timeout_s = 30;
    int retries = 2;
};

// Reads the input as a stream of packets: raw bytes, or hex text ("ff ff 01 ...", '#' comments),
// whose lines may end in t=MS (a timed packet stream, docs/cli.md "Timed packets").
class PacketInput {
public:
    PacketInput(bool hex, arm::stream::Protocols protocols) : hex_(hex), framer_(protocols) {}
    //! Next framer event and, for a packet that starts a timed line, its time; false at the end
    //! of input (or on a signal).
    bool next(arm::stream::Event& ev, std::optional<double>& t_ms, std::string& error) {
        for (;;) {
            if (fed_ && framer_.next(ev)) {
                t_ms = hex_ ? hex_text_.time_at(ev.offset) : std::nullopt;
                return true;
            }
            if (finished_) return false;
            if (!refill(error)) {
                framer_.finish();
                finished_ = true;
            }
        }
    }

private:
    // Reads what standard input has now (read(2), not stdio: a pipeline partner that writes one
    // packet at a time must get its transaction at once, not when a buffer fills).
    bool read_stdin(std::string& error, bool& eof) {
        std::uint8_t buf[4096];
        for (;;) {
            if (g_stop) return false;
            const ssize_t n = ::read(STDIN_FILENO, buf, sizeof buf);
            if (n == 0) {
                eof = true;
                return true;
            }
            if (n < 0) {
                if (errno == EINTR) continue;  // a signal: g_stop decides
                error = fmt::format("cannot read standard input: {}", std::strerror(errno));
                return false;
            }
            raw_.assign(buf, buf + n);
            return true;
        }
    }

    bool refill(std::string& error) {
        chunk_.clear();
        while (chunk_.empty()) {
            bool eof = false;
            if (!read_stdin(error, eof)) return false;
            if (!hex_) {
                if (eof) return false;
                chunk_ = raw_;
                break;
            }
            const std::string_view text(reinterpret_cast<const char*>(raw_.data()), raw_.size());
            if (!hex_text_.feed(text, chunk_, error)) return false;
            raw_.clear();
            if (eof && (!hex_text_.finish(chunk_, error) || chunk_.empty())) return false;
        }
        framer_.feed(chunk_);
        fed_ = true;
        return true;
    }

    bool hex_;
    arm::stream::Framer framer_;
    arm::records::HexTextReader hex_text_;
    std::vector<std::uint8_t> chunk_, raw_;
    bool fed_ = false, finished_ = false;
};

using armsend::hex_of;
using armsend::strip_origin;

class Session {
public:
    Session(const Options& opt, const arm::Model& model, arm::Transport* tr)
        : opt_(opt), model_(model), transport_(tr) {
        out_.set_line_buffered(true);
        if (tr) {
            arm::BusMasterOptions bo;
            bo.timing = arm::model_timing(model, tr->baud(), opt.latency_ms);
            bo.retries = opt.retries;
            bo.echo = opt.echo;
            bo.protocol = model.protocol;
            master_.emplace(*tr, bo);
            pacer_.emplace(*tr);
        }
    }

    // One packet, with its time when it starts a timed line; returns the exit status it calls
    // for (0 = go on).
    int packet(std::span<const std::uint8_t> bytes, std::optional<double> t_ms) {
        ++count_;
        const std::string desc = strip_origin(arm::text::describe_packet(
            bytes, arm::text::Direction::to_device, text_options(false), protocols()));
        auto targets = arm::motion::targets_of_packet(model_, bytes);
        if (!targets.ok()) return bad(fmt::format("{} ({}): {}", desc, hex_of(bytes), targets.error));
        if (t_ms && opt_.rate > 0) {
            error(fmt::format("packet {}: {} with --rate: a timed stream sets its own pace (leave out "
                              "--rate, or the times)",
                              count_, arm::records::time_field(*t_ms)));
            return armcli::kExitUsage;
        }
        if (!opt_.unsafe) {
            if (auto v = guard_.check(bytes); !v.empty())
                return bad(fmt::format("{}: {} (refused; --unsafe sends it)", desc, v));
        }
        if (auto e = timed_.admit(t_ms, targets.targets.moves())) return bad(fmt::format("{}: {}", desc, *e));
        if (!master_) return dry_run(bytes, t_ms);
        if (!wait_for_slot(t_ms)) {
            --count_;  // stopped by a signal before this packet went out
            return 0;
        }
        return transact(bytes, t_ms, targets.targets, desc);
    }

    // --keep-going: what became of the packets (docs/cli.md "Bad records: go on, or stop").
    void keep_going_summary() const {
        armsend::print_keep_going_summary(kTool, sent_, no_reply_, rejected_, error_replies_);
    }
    //! The exit status of the first packet that failed (--keep-going goes on past it), or 0.
    int first_failure() const { return first_failure_; }

    // Bytes that hold no packet. A packet whose checksum is wrong says so, with the checksum it
    // has and the one its bytes add up to (as arm-packet-decode prints it).
    int junk(const arm::stream::Event& ev) {
        ++count_;
        const std::string bytes = fmt::format("{}{}", hex_of(ev.bytes), ev.size > ev.bytes.size() ? " ..." : "");
        if (ev.reject == arm::stream::Reject::bad_checksum)
            return bad(fmt::format("the {} packet at offset {} has a bad checksum: checksum {:02X}, expected {:02X} "
                                   "({}; {} byte{} skipped)",
                                   arm::to_string(model_.protocol), ev.reject_offset, ev.reject_checksum,
                                   ev.reject_expected, bytes, ev.size, ev.size == 1 ? "" : "s"));
        return bad(fmt::format("{} byte{} at offset {} are not a packet of the {} protocol ({}{})", ev.size,
                               ev.size == 1 ? "" : "s", ev.offset, arm::to_string(model_.protocol), bytes,
                               ev.reject == arm::stream::Reject::none
                                   ? ""
                                   : fmt::format("; the candidate at offset {}: {}", ev.reject_offset,
                                                 arm::stream::to_string(ev.reject))));
    }

    // After the last packet: --read-back prints the joints reached and the tool position.
    int read_back() {
        if (!master_) return 0;
        if (!opt_.sequential) {
            // Wait for the motion the packets started (or, for a run that sent none, any motion
            // in progress) to end before reading where the arm ended up.
            const bool any = std::any_of(goals_.begin(), goals_.end(), [](const auto& g) { return g.has_value(); });
            if (any) {
                if (int s = settle_goals(goals_, "read-back", false).status) return s;
            } else {
                const auto s = arm::wait_until_stopped(*master_, model_, static_cast<arm::Nanos>(opt_.settle_timeout_s * 1e9),
                                                       20'000'000);
                if (s.status == arm::SettleResult::Status::bus_error) return bus_failure(s.transaction, "read-back");
                if (s.status == arm::SettleResult::Status::timeout) {
                    error(fmt::format("{}: read-back: joint {} still moving after {:g} s", port(), s.joint + 1,
                                      opt_.settle_timeout_s));
                    return armcli::kExitIo;
                }
            }
        }
        const int n = arm::joint_count(model_);
        arm::JointVector q(n);
        for (int j = 0; j < n; ++j) {
            arm::JointReadResult r = read_joint(*master_, model_, j);
            if (!r.ok()) return bus_failure(r.transaction, fmt::format("read-back of joint {}", j + 1));
            q[j] = r.reading.angle;
        }
        const Eigen::Vector3d p = arm::fk_position(model_, q);
        auto it = std::back_inserter(out_.buf());
        if (opt_.json) {
            fmt::format_to(it, "{{\"port\":");
            armcli::append_json_string(out_.buf(), port());
            fmt::format_to(it, ",\"joints\":[");
            for (int j = 0; j < n; ++j) {
                if (j) out_.buf().push_back(',');
                armcli::append_number(out_.buf(), arm::rad_to_deg(q[j]), 3);
            }
            fmt::format_to(it, "],\"position\":[");
            for (int i = 0; i < 3; ++i) {
                if (i) out_.buf().push_back(',');
                armcli::append_number(out_.buf(), p[i], 3);
            }
            fmt::format_to(it, "]}}\n");
        } else {
            fmt::format_to(it, "joints");
            for (int j = 0; j < n; ++j) {
                out_.buf().push_back(' ');
                armcli::append_number(out_.buf(), arm::rad_to_deg(q[j]), 3);
            }
            fmt::format_to(it, "\nposition");
            for (int i = 0; i < 3; ++i) {
                out_.buf().push_back(' ');
                armcli::append_number(out_.buf(), p[i], 3);
            }
            out_.buf().push_back('\n');
        }
        return flush();
    }

    // --torque-off-on-exit: torque off on every device addressed.
    void torque_off() {
        if (!master_) return;
        for (int id : addressed_) {
            arm::motion::Command c;
            c.kind = arm::motion::Kind::torque;
            c.id = id;
            c.on = false;
            arm::motion::Bytes bytes;
            if (auto e = arm::motion::encode(model_, c, bytes)) {
                error(fmt::format("torque off id {}: {}", id, *e));
                continue;
            }
            arm::TransactionResult r = master_->send(bytes);
            if (r.status != arm::TransactionStatus::ok)
                error(fmt::format("torque off id {}: {}", id, r.message));
            else if (!opt_.quiet)
                print_transaction(bytes, r);
        }
        flush();
    }

    // At the end of a run that retried or rejected a reply (a clean run needs none): what the
    // bus met, summed over every transaction (the packets', the settle polls', the read-back's).
    void summary() {
        if (!master_ || opt_.quiet) return;
        armsend::print_latency_line(kTool, latency_);
        armsend::append_bus_summary(out_.buf(), master_->totals(), opt_.json);
        flush();
    }

    long count() const { return count_; }

private:
    arm::text::Options text_options(bool json) const {
        arm::text::Options o;
        o.json = json;
        o.model = &model_;
        return o;
    }
    std::string port() const { return transport_ ? transport_->name() : opt_.port; }

    // How a transaction ended, for the request guard: a status with error bits or a missing one
    // leaves open whether the servo took the packet.
    arm::motion::SendOutcome outcome(const arm::TransactionResult& r) const {
        if (r.status != arm::TransactionStatus::ok) return arm::motion::SendOutcome::failed;
        for (const arm::Reply& rep : r.replies)
            if (rep.error) return arm::motion::SendOutcome::failed;
        return r.replies.empty() ? arm::motion::SendOutcome::unconfirmed : arm::motion::SendOutcome::confirmed;
    }

    // A packet as arm-packet-decode prints it. The printers keep the conversation, so that a
    // READ's reply is annotated with the registers it asked for; the capture offset and
    // direction arm-packet-decode puts first are left out (the #N > / < prefix says it).
    std::string describe(std::span<const std::uint8_t> b, arm::text::Direction d, bool json) {
        arm::text::Printer& printer = json ? json_printer_ : text_printer_;
        arm::stream::Event ev;
        ev.type = arm::stream::Event::Type::frame;
        ev.size = b.size();
        ev.bytes = b;
        ev.readings = arm::stream::evaluate(b, protocols(), true).readings;
        arm::text::Origin origin;
        origin.direction = d;
        fmt::memory_buffer line;
        printer.event(ev, origin, line);
        std::string s(line.data(), line.size());
        while (!s.empty() && s.back() == '\n') s.pop_back();
        return json ? s : strip_origin(std::move(s));
    }
    arm::stream::Protocols protocols() const {
        return model_.protocol == arm::Protocol::dc ? arm::stream::Protocols::dc : arm::stream::Protocols::dynamixel;
    }

    // The request; a timed packet's time as it came (t_ms in JSON, t=MS after the text).
    void print_request(std::span<const std::uint8_t> bytes, std::optional<double> t_ms) {
        if (opt_.quiet) return;
        auto it = std::back_inserter(out_.buf());
        if (opt_.json) {
            fmt::format_to(it, "{{\"packet\":{},\"port\":", count_);
            armcli::append_json_string(out_.buf(), port());
            if (t_ms) fmt::format_to(it, ",\"t_ms\":{}", arm::shortest_text(*t_ms));
            fmt::format_to(it, ",\"request\":{}", describe(bytes, arm::text::Direction::to_device, true));
        } else {
            fmt::format_to(it, "#{} > {}{}{}\n", count_, describe(bytes, arm::text::Direction::to_device, false),
                           t_ms ? " " : "", t_ms ? arm::records::time_field(*t_ms) : "");
        }
    }

    // The status of a transaction: "ok" only when every reply came and none has error bits;
    // "error:NAMES" names the bits (all replies' together), "no_reply" a reply missing.
    std::string status_text(const arm::TransactionResult& r) const {
        if (r.status != arm::TransactionStatus::ok) return "no_reply";
        const std::uint8_t bits = failing_bits(r);
        return bits ? "error:" + arm::protocol::error_names(model_.protocol, bits) : "ok";
    }

    // "error angle_limit from id 1, " before the round trip of a status with error bits.
    std::string replied_errors(const arm::TransactionResult& r) const {
        std::string s;
        for (const arm::Reply& rep : r.replies)
            if (const std::uint8_t b = arm::protocol::failing_error_bits(model_.protocol, rep.error))
                s += fmt::format("error {} from id {}, ", arm::protocol::error_names(model_.protocol, b), rep.id);
        return s;
    }

    // `open`: leave the JSON object open for what follows (the settle of --sequential).
    void print_transaction(std::span<const std::uint8_t> bytes, const arm::TransactionResult& r,
                           std::optional<double> t_ms = std::nullopt, bool open = false) {
        if (opt_.quiet) return;
        print_request(bytes, t_ms);
        auto it = std::back_inserter(out_.buf());
        const double rtt_ms = static_cast<double>(r.round_trip_ns) * 1e-6;
        if (opt_.json) {
            fmt::format_to(it, ",\"replies\":[");
            for (size_t i = 0; i < r.replies.size(); ++i)
                fmt::format_to(it, "{}{}", i ? "," : "", describe(r.replies[i].bytes, arm::text::Direction::from_device, true));
            fmt::format_to(it, "],\"status\":");
            armcli::append_json_string(out_.buf(), status_text(r));
            fmt::format_to(it, ",\"rtt_ms\":{:.3f},\"attempts\":{},\"corrupt\":{},\"wrong_shape\":{},\"request_corrupt\":{}",
                           rtt_ms, r.attempts, r.corrupt, r.wrong_shape, r.request_corrupt);
            if (!open) fmt::format_to(it, "}}\n");
            return;
        }
        for (const arm::Reply& rep : r.replies)
            fmt::format_to(it, "#{} < {}\n", count_, describe(rep.bytes, arm::text::Direction::from_device, false));
        if (r.status != arm::TransactionStatus::ok) {
            fmt::format_to(it, "#{} = no reply from id {} after {} attempt{}\n", count_, r.missing_id, r.attempts,
                           r.attempts == 1 ? "" : "s");
            return;
        }
        fmt::format_to(it, "#{} = {}rtt {:.3f} ms, {} attempt{}{}{}\n", count_, replied_errors(r), rtt_ms, r.attempts,
                       r.attempts == 1 ? "" : "s",
                       r.corrupt ? fmt::format(", {} corrupt repl{} rejected", r.corrupt, r.corrupt == 1 ? "y" : "ies") : "",
                       r.replies.empty() && r.status == arm::TransactionStatus::ok ? ", no reply expected" : "");
    }

    // A dry run follows the packets as if sent, so that it refuses what the real run would.
    int dry_run(std::span<const std::uint8_t> bytes, std::optional<double> t_ms) {
        guard_.sent(bytes, arm::motion::SendOutcome::unconfirmed);
        print_request(bytes, t_ms);
        if (!opt_.quiet) {
            if (opt_.json) fmt::format_to(std::back_inserter(out_.buf()), ",\"dry_run\":true}}\n");
            else fmt::format_to(std::back_inserter(out_.buf()), "#{} = dry run (not sent)\n", count_);
        }
        return flush();
    }

    // Waits for a timed packet's time (from the first timed packet, on the monotonic clocks) or
    // for --rate's next slot; false when a signal stopped the wait.
    bool wait_for_slot(std::optional<double> t_ms) {
        if (t_ms && opt_.clock == "monotonic") return wait_for_monotonic(*t_ms);
        if (t_ms) return pacer_->wait_until(timed_.due_ns(*t_ms), [] { return g_stop != 0; });
        if (opt_.rate > 0) {
            const arm::Nanos period = static_cast<arm::Nanos>(1e9 / opt_.rate);
            if (count_ > 1) {
                const arm::Nanos wait = next_slot_ - transport_->now();
                if (wait > 0) transport_->pause(wait);
            }
            next_slot_ = std::max(next_slot_, transport_->now()) + period;
            if (count_ == 1) next_slot_ = transport_->now() + period;
        }
        return true;
    }

    // --clock monotonic: t= is a time of CLOCK_MONOTONIC [ms] (arm-record --clock monotonic, the
    // leader's read): a packet whose time has come goes at once, one ahead of it waits for it.
    // The wait is the transport's too (TimedPacer): on --port sim the simulated servos move for
    // the time waited, as they do between packets timed from the first.
    bool wait_for_monotonic(double t_ms) {
        return pacer_->wait_until_steady(static_cast<arm::Nanos>(t_ms * 1e6), [] { return g_stop != 0; });
    }

    int transact(std::span<const std::uint8_t> bytes, std::optional<double> t_ms,
                 const arm::motion::Targets& targets, const std::string& desc) {
        arm::motion::collect_addressed_ids(model_, bytes, addressed_);
        // The latency from the leader's read (t=) to this write's start, on the clock both share.
        if (t_ms && opt_.clock == "monotonic")
            latency_.add(arm::detail::steady_now() - static_cast<arm::Nanos>(*t_ms * 1e6));
        arm::TransactionResult r = master_->send(bytes);
        ++sent_;
        guard_.sent(bytes, outcome(r));
        for (const arm::Reply& rep : r.replies) guard_.read_reply(bytes, rep.bytes);
        if (r.status == arm::TransactionStatus::gone || r.status == arm::TransactionStatus::io_error) {
            error(fmt::format("packet {} ({}): {}", count_, desc, r.message));
            return armcli::kExitIo;
        }
        const std::uint8_t bits = failing_bits(r);
        // --sequential waits for a move the devices took; the JSON object of the transaction
        // stays open until it says whether the move settled.
        const bool settle_here = opt_.sequential && targets.moves() && r.status == arm::TransactionStatus::ok && !bits;
        print_transaction(bytes, r, t_ms, settle_here && opt_.json);
        if (r.status == arm::TransactionStatus::no_reply) {
            error(fmt::format("packet {} ({}): {}", count_, desc, r.message));
            ++no_reply_;
            if (int f = flush()) return f;
            return failed(armcli::kExitNoReply);
        }
        for (const arm::Reply& rep : r.replies) {
            if (const std::uint8_t b = arm::protocol::failing_error_bits(model_.protocol, rep.error))
                error(fmt::format("{}: packet {} ({}): id {} replied with error {:02x} ({})", port(), count_,
                                  desc, rep.id, rep.error, arm::protocol::error_names(model_.protocol, b)));
        }
        if (settle_here) {
            if (!opt_.json)
                if (int f = flush()) return f;  // the request shows while the joints move
            return settle_move(targets, desc);
        }
        if (int f = flush()) return f;
        if (bits) {
            ++error_replies_;
            return failed(armcli::kExitDeviceError);
        }
        if (targets.moves()) {
            for (int j = 0; j < arm::joint_count(model_); ++j)
                if (targets.q[j]) goals_[j] = targets.q[j];
            if (targets.gripper) goals_[arm::kGripperIndex] = targets.gripper;
        }
        return 0;
    }

    // The error bits of a transaction's replies that make it a failure, all replies together.
    std::uint8_t failing_bits(const arm::TransactionResult& r) const {
        std::uint8_t bits = 0;
        for (const arm::Reply& rep : r.replies) bits |= arm::protocol::failing_error_bits(model_.protocol, rep.error);
        return bits;
    }

    // A failed packet: its status is the run's exit status (the first one's, with --keep-going,
    // which goes on).
    int failed(int status) {
        if (!first_failure_) first_failure_ = status;
        return opt_.keep_going ? 0 : status;
    }

    int settle_move(const arm::motion::Targets& t, const std::string& desc) {
        const SettleOutcome s = settle(t, desc);
        if (opt_.json && !opt_.quiet)
            fmt::format_to(std::back_inserter(out_.buf()), ",\"settled\":{}}}\n", s.settled);
        if (int f = flush()) return f;
        return s.status;
    }

    struct SettleOutcome {
        int status = 0;        //!< the exit status the wait calls for
        bool settled = false;  //!< every joint with a goal stopped there
    };

    SettleOutcome settle(const arm::motion::Targets& t, const std::string& desc) {
        arm::SettleGoals goals;
        for (int j = 0; j < arm::kMaxJoints; ++j) goals[j] = t.q[j];
        goals[arm::kGripperIndex] = t.gripper;
        // A DC packet for the other arm on the same link (arm=left with --model dc-arm) is
        // polled on that arm's controllers, through that arm's model.
        return settle_goals(goals, fmt::format("packet {} ({})", count_, desc), true,
                            arm::motion::model_for_side(model_, t.side));
    }

    SettleOutcome settle_goals(const arm::SettleGoals& goals, const std::string& what, bool report) {
        return settle_goals(goals, what, report, model_);
    }

    SettleOutcome settle_goals(const arm::SettleGoals& goals, const std::string& what, bool report,
                               const arm::Model& model) {
        const auto s = arm::wait_until_settled(*master_, model, goals, arm::deg_to_rad(opt_.tolerance_deg),
                                               static_cast<arm::Nanos>(opt_.settle_timeout_s * 1e9), 20'000'000);
        if (s.status == arm::SettleResult::Status::bus_error) return {bus_failure(s.transaction, what), false};
        if (s.status == arm::SettleResult::Status::timeout) {
            const std::string joint = s.joint < arm::kGripperIndex
                                          ? fmt::format("joint {} ({})", s.joint + 1, model.joints[s.joint].name)
                                          : std::string("the gripper");
            error(fmt::format("{}: {}: {} did not settle within {:g} s (at {:.2f} deg, goal {:.2f} deg, tolerance {:g} deg)",
                              port(), what, joint, opt_.settle_timeout_s, arm::rad_to_deg(s.angle),
                              arm::rad_to_deg(s.goal), opt_.tolerance_deg));
            return {armcli::kExitIo, false};
        }
        if (report && !opt_.quiet && !opt_.json)
            fmt::format_to(std::back_inserter(out_.buf()), "#{} = settled after {:.3f} s\n", count_,
                           static_cast<double>(s.elapsed_ns) * 1e-9);
        return {0, true};
    }

    int bus_failure(const arm::TransactionResult& r, const std::string& what) {
        error(fmt::format("{}: {}", what, r.message));
        return r.status == arm::TransactionStatus::no_reply ? armcli::kExitNoReply : armcli::kExitIo;
    }

    int bad(const std::string& message) {
        ++rejected_;
        fmt::print(stderr, "{}: packet {}: {}\n", kTool, count_, message);
        return failed(armcli::kExitBadRecord);
    }
    void error(const std::string& message) const { fmt::print(stderr, "{}: {}\n", kTool, message); }
    int flush() {
        if (out_.end_record()) return 0;
        error("cannot write to standard output");
        return armcli::kExitIo;
    }

    const Options& opt_;
    const arm::Model& model_;
    arm::Transport* transport_;
    std::optional<arm::BusMaster> master_;
    arm::text::Printer text_printer_{text_options(false)};
    arm::text::Printer json_printer_{text_options(true)};
    armcli::Output out_;
    long count_ = 0, rejected_ = 0, sent_ = 0, no_reply_ = 0, error_replies_ = 0;
    int first_failure_ = 0;
    arm::Nanos next_slot_ = 0;
    arm::motion::TimedStream timed_;
    std::optional<arm::TimedPacer> pacer_;
    arm::LatencyStats latency_;
    std::set<int> addressed_;
    arm::SettleGoals goals_;
    arm::motion::RequestGuard guard_{model_};
};

// The packets of standard input, one transaction at a time, then what the options ask for at the
// end; returns the exit status.
template <class S>
int run_session(S& session, PacketInput& input, const Options& opt) {
    arm::stream::Event ev;
    std::optional<double> t_ms;
    std::string error;
    int status = 0;
    while (!g_stop && input.next(ev, t_ms, error)) {
        if constexpr (std::is_same_v<S, armsend::Dxl2Session>) {
            if (t_ms && !session.timed_refusal().empty()) {
                fmt::print(stderr, "{}: packet {}: {}: {}\n", kTool, session.count() + 1, arm::records::time_field(*t_ms),
                           session.timed_refusal());
                status = armcli::kExitUsage;
                break;
            }
            status = ev.type == arm::stream::Event::Type::frame ? session.packet(ev.bytes, t_ms) : session.junk(ev);
        } else {
            status = ev.type == arm::stream::Event::Type::frame ? session.packet(ev.bytes, t_ms) : session.junk(ev);
        }
        if (status) break;
    }
    if (!error.empty() && !status) {
        fmt::print(stderr, "{}: {}\n", kTool, error);
        status = armcli::kExitBadRecord;
    }
    const int signal_number = g_stop;
    if (signal_number)
        fmt::print(stderr, "{}: {}: stopped by {} after packet {}\n", kTool, opt.port,
                   signal_number == SIGINT ? "SIGINT" : "SIGTERM", session.count());
    if (!status && !signal_number && opt.read_back) status = session.read_back();
    session.summary();
    if (opt.torque_off) session.torque_off();
    if (opt.keep_going) session.keep_going_summary();
    if (!status) status = session.first_failure();
    // Interrupted: the shell's convention, 128 + the signal number (130 SIGINT, 143 SIGTERM).
    if (!status && signal_number) status = 128 + signal_number;
    return status;
}

void catch_signals() {
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);  // no SA_RESTART: a blocked read of stdin returns EINTR
    sigaction(SIGTERM, &sa, nullptr);
    signal(SIGPIPE, SIG_IGN);
}

// Whether the options ask for Protocol 2.0 servos without an arm.
bool wants_dxl2(const Options& opt) {
    return opt.servo.protocol == "dxl2" || !opt.servo.servo.empty() || !opt.servos.empty();
}

// The servos of --protocol dxl2: --servo's model for any id, --servos' per id. Prints what is
// wrong and returns false on a bad combination.
bool dxl2_servos(const CLI::App& app, const Options& opt, arm::dxl2check::ServoMap& map,
                 std::vector<arm::sim::ServoGroup>& groups) {
    const auto usage = [&](const std::string& why) {
        fmt::print(stderr, "{}: {}\n", kTool, why);
        return false;
    };
    if (app.count("--model") || opt.port.starts_with("sim:"))
        return usage("--protocol, --servo and --servos are for Protocol 2.0 servos without an arm; --model's arm has "
                     "its own protocol and servos (give one or the other)");
    if (!opt.servo.protocol.empty() && opt.servo.protocol != "dxl2")
        return usage(fmt::format("--protocol {}: without an arm arm-send speaks Protocol 2.0 only (dxl2); Protocol "
                                 "1.0 and DC packets go to an arm model's servos (--model)",
                                 opt.servo.protocol));
    if (opt.sequential || opt.rate > 0)
        return usage("--sequential and --rate need an arm model; not with --protocol dxl2");
    bool bad = false;
    map.fallback = armcli::servo_of(kTool, opt.servo, bad);
    if (bad) return false;
    if (map.fallback && map.fallback->protocol != 2)
        return usage(fmt::format("--servo {}: that servo speaks Protocol 1.0 (an MX has a 1.0 and a 2.0 firmware: "
                                 "MX-28, MX-28(2.0))",
                                 map.fallback->name));
    if (!opt.servos.empty()) {
        std::string error;
        groups = arm::sim::parse_servo_list(opt.servos, error);
        if (groups.empty()) return usage(fmt::format("--servos {}: {}", arm::printable_quote(opt.servos), error));
        for (const auto& g : groups) {
            if (g.model->protocol != 2)
                return usage(fmt::format("--servos: {} speaks Protocol 1.0; arm-send --protocol dxl2 talks to 2.0 "
                                         "servos",
                                         g.model->name));
            for (int id : g.ids) map.by_id[id] = g.model;
        }
    }
    if (!map.fallback && groups.empty())
        return usage("Protocol 2.0 registers are named from a servo's control table: give --servo MODEL or --servos "
                     "MODEL:IDS");
    // The simulated bus without --servos: one servo of --servo's model at id 1 (its factory id).
    if (groups.empty() && opt.port == "sim") groups.push_back({map.fallback, {1}, 0});
    return true;
}

// The session options both Protocol 2.0 runs share.
armsend::Dxl2Options dxl2_options(const Options& opt) {
    armsend::Dxl2Options o;
    o.json = opt.json;
    o.quiet = opt.quiet;
    o.keep_going = opt.keep_going;
    o.unsafe = opt.unsafe;
    o.retries = opt.retries;
    o.latency_ms = opt.latency_ms;
    o.echo = opt.echo;
    o.settle_timeout_s = opt.settle_timeout_s;
    o.stopped = [] { return g_stop != 0; };
    o.monotonic_clock = opt.clock == "monotonic";
    return o;
}

// A Protocol 2.0 arm model (--model, --port sim:MODEL): its servos are its joints' registry
// models, each at its id; packets are checked as for servos without an arm and against the
// model's joint limits. --sequential and --rate follow a 1.0 or DC arm's settling and pace only.
int run_dxl2_model(const Options& opt, const arm::Model& model) {
    if (opt.sequential || opt.rate > 0) {
        fmt::print(stderr, "{}: --sequential and --rate are for Protocol 1.0 and DC arms; model {} speaks Protocol 2.0 "
                           "(its packets may carry their times, t=MS)\n",
                   kTool, model.name);
        return armcli::kExitUsage;
    }
    arm::dxl2check::ServoMap servos;
    const auto add = [&](const arm::Actuator& a) {
        for (const arm::BusDevice& d : a.devices) servos.by_id[d.id] = arm::registry::find_servo(a.servo);
    };
    for (const arm::Joint& j : model.joints) add(j.actuator);
    add(model.gripper.actuator);
    const arm::registry::ServoModel* shown = servos.by_id.begin()->second;
    std::unique_ptr<arm::Transport> transport;
    if (!opt.dry_run) {
        if (const std::string w = arm::latency_timer_warning(opt.port); !w.empty()) fmt::print(stderr, "{}: {}\n", kTool, w);
        arm::OpenResult r = arm::open_port(opt.port, opt.baud, model);
        if (!r.transport) {
            fmt::print(stderr, "{}: {}\n", kTool, r.error);
            return armcli::kExitIo;
        }
        transport = std::move(r.transport);
    }
    catch_signals();
    armsend::Dxl2Options o = dxl2_options(opt);
    o.model = &model;
    armsend::Dxl2Session session(o, std::move(servos), shown, transport.get(), transport ? transport->name() : opt.port);
    PacketInput input(opt.input == "hex", arm::stream::Protocols::dynamixel2);
    return run_session(session, input, opt);
}

int run_dxl2(const CLI::App& app, const Options& opt) {
    arm::dxl2check::ServoMap servos;
    std::vector<arm::sim::ServoGroup> groups;
    if (!dxl2_servos(app, opt, servos, groups)) return armcli::kExitUsage;
    const arm::registry::ServoModel* shown = servos.fallback ? servos.fallback : groups.front().model;
    // The line rate: --baud, else the rate the servo leaves the factory at (its baud_rate default).
    const int baud = opt.baud > 0 ? opt.baud : armsend::initial_baud(*shown);
    std::unique_ptr<arm::Transport> transport;
    if (!opt.dry_run) {
        if (const std::string w = arm::latency_timer_warning(opt.port); !w.empty()) fmt::print(stderr, "{}: {}\n", kTool, w);
        arm::OpenResult r = opt.port == "sim" ? arm::open_sim_servos(groups, baud)
                                              : arm::open_port(opt.port, baud, *arm::builtin_model("ai-arm"));
        if (!r.transport) {
            fmt::print(stderr, "{}: {}\n", kTool, r.error);
            return armcli::kExitIo;
        }
        transport = std::move(r.transport);
    }
    catch_signals();
    armsend::Dxl2Session session(dxl2_options(opt), std::move(servos), shown, transport.get(),
                                 transport ? transport->name() : opt.port);
    PacketInput input(opt.input == "hex", arm::stream::Protocols::dynamixel2);
    return run_session(session, input, opt);
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{
        "Sends packets (binary from arm-packet-encode, or hex text with --input hex) to a bus, one "
        "transaction at a time, and prints each: the request and its replies decoded as "
        "arm-packet-decode prints them, and the round-trip time. Every packet is decoded first; "
        "one that would move a joint outside the model's limits is refused (exit 1) unless "
        "--unsafe. --port sim runs the model's simulated arm in-process. Without an arm, "
        "--protocol dxl2 with --servo MODEL or --servos MODEL:IDS sends Protocol 2.0 packets to "
        "registry servos, each write checked against the servo's control table.",
        kTool};
    armcli::configure_app(app, kTool);
    Options opt;
    armcli::add_model_options(app, opt.model);
    app.add_option("--protocol", opt.servo.protocol,
                   "Without an arm: dxl2 (Protocol 2.0), with --servo or --servos (default: the --servo's "
                   "protocol). Not with --model")
        ->check(CLI::IsMember({"dxl1", "dxl2", "dc"}))->type_name("dxl2");
    armcli::add_servo_option(app, opt.servo);
    app.add_option("--servos", opt.servos,
                   "Protocol 2.0: each id's registry model, MODEL:IDS[,MODEL:IDS...] as arm-bus-sim "
                   "takes them (XM430-W350:1-4,XL330-M288:5); with --port sim, the simulated servos")
        ->type_name("MODEL:IDS,...");
    app.add_option("--port", opt.port,
                   "Serial port (/dev/ttyUSB0: libserialport), a pty or socat link (termios), or "
                   "sim / sim:MODEL (the simulated bus in-process)")
        ->type_name("PATH|sim|sim:MODEL");
    app.add_option("--baud", opt.baud,
                   "Line rate [bit/s] (default: the model's, 1000000 for ai-arm; Protocol 2.0: the servo's "
                   "initial rate, 57600 for an XM430-W350)")
        ->check(CLI::Range(300, 4500000));
    app.add_option("--input", opt.input,
                   "Input format: bin (raw packets) or hex (hex text, one packet a line; a line "
                   "ending in t=MS is sent MS ms after the first timed one)")
        ->check(CLI::IsMember({"bin", "hex"}))->capture_default_str();
    app.add_flag("--json", opt.json, "One JSON object per transaction (JSON Lines)");
    app.add_flag("-q,--quiet", opt.quiet, "Print errors only");
    app.add_flag("--sequential", opt.sequential,
                 "After a packet that sets goal positions, poll until every addressed joint has "
                 "stopped at its goal before sending the next");
    app.add_option("--tolerance", opt.tolerance_deg, "--sequential: goal tolerance [deg]")
        ->check(armcli::in_range(kToleranceDeg))->type_name("DEG")->capture_default_str();
    app.add_option("--settle-timeout", opt.settle_timeout_s, "--sequential: give up after S seconds (exit 3)")
        ->check(armcli::in_range(kSettleTimeoutS))->type_name("S")->capture_default_str();
    app.add_option("--rate", opt.rate,
                   "Send at most HZ packets a second; for untimed packets only (a timed stream, "
                   "lines with t=MS, sets its own pace: with --rate it is refused, exit 2)")
        ->check(armcli::in_range(kRateHz))->type_name("HZ");
    app.add_option("--clock", opt.clock,
                   "What a timed packet's t=MS counts from: first (the stream's first timed packet; each goes at its "
                   "time after it) or monotonic (CLOCK_MONOTONIC, as arm-record --clock monotonic writes the time of "
                   "its read: each goes at once, or at its time if that is ahead, and the latency from t= to the "
                   "write is printed at the end)")
        ->check(CLI::IsMember({"first", "monotonic"}))->capture_default_str();
    app.add_flag("--read-back", opt.read_back,
                 "At the end, wait for the arm to stop, read every joint's present position and "
                 "print 'joints q1..qn' and 'position x y z' (forward kinematics); Protocol 2.0: read "
                 "every servo addressed and print 'id N present_position RAW = DEG deg'");
    app.add_flag("--unsafe", opt.unsafe,
                 "Send packets the safety checks refuse: joints outside the model's limits, a tandem pair "
                 "driven apart, writes of part of a register whose other byte is unknown, id/baud writes, RESET; "
                 "Protocol 2.0: writes out of a register's range or its limits (goal_position within the "
                 "position limits), of read-only, EEPROM or part of registers, FACTORY_RESET");
    app.add_flag("--dry-run", opt.dry_run, "Decode, check and print the packets without opening the port");
    app.add_flag("--torque-off-on-exit", opt.torque_off,
                 "On exit (end of input, an error, SIGINT or SIGTERM) switch off the torque of every "
                 "device addressed");
    armcli::add_link_options(app, opt.retries, opt.latency_ms, opt.echo);
    app.add_flag("--keep-going", opt.keep_going,
                 "Go on past refused packets, missing replies and replies with error bits; at the "
                 "end print 'N sent, M no reply, K refused, E replied with error bits' on standard "
                 "error and exit with the status of the first packet that failed");
    app.add_flag("--list-ports", opt.list_ports, "List serial ports with their USB descriptions and exit");
    if (int rc = armcli::parse(app, argc, argv); rc >= 0) return rc;

    if (opt.model.list_models) {
        armcli::print_model_list(stdout);
        return armcli::kExitOk;
    }
    if (opt.list_ports) {
        std::string error;
        auto ports = arm::list_serial_ports(error);
        if (!error.empty()) {
            fmt::print(stderr, "{}: {}\n", kTool, error);
            return armcli::kExitIo;
        }
        for (const auto& p : ports) {
            fmt::print("{}\t{}\t{}", p.name, p.transport, p.description);
            if (p.usb_vid >= 0) fmt::print("\t{:04x}:{:04x}", p.usb_vid, p.usb_pid);
            if (!p.manufacturer.empty() || !p.serial.empty()) fmt::print("\t{} {} {}", p.manufacturer, p.product, p.serial);
            fmt::print("\n");
        }
        return armcli::kExitOk;
    }
    if (opt.port.empty() && !opt.dry_run) {
        fmt::print(stderr, "{}: no --port given (a serial port, a pty, or sim; run '{} --help')\n", kTool, kTool);
        return armcli::kExitUsage;
    }
    if (wants_dxl2(opt)) return run_dxl2(app, opt);
    // --port sim:MODEL names the model too, unless --model says otherwise (before ARMKIT_MODEL).
    const bool port_names_model = opt.port.starts_with("sim:") && app.count("--model") == 0;
    auto model = port_names_model ? armcli::load_model(kTool, opt.port.substr(4)) : armcli::load_model(kTool, opt.model);
    if (!model || armcli::refuse_model(kTool, *model, armcli::ModelNeed::bus)) return armcli::kExitUsage;
    if (model->protocol == arm::Protocol::dynamixel2) return run_dxl2_model(opt, *model);

    std::unique_ptr<arm::Transport> transport;
    if (!opt.dry_run) {
        // A USB adapter holding every reply for its latency timer (16 ms on FTDI chips): says so,
        // and how to lower it (latency_timer.hpp).
        if (const std::string w = arm::latency_timer_warning(opt.port); !w.empty()) fmt::print(stderr, "{}: {}\n", kTool, w);
        arm::OpenResult r = arm::open_port(opt.port, opt.baud, *model);
        if (!r.transport) {
            fmt::print(stderr, "{}: {}\n", kTool, r.error);
            return armcli::kExitIo;
        }
        transport = std::move(r.transport);
    }
    catch_signals();
    Session session(opt, *model, transport.get());
    const auto protocols = model->protocol == arm::Protocol::dc ? arm::stream::Protocols::dc
                                                                 : arm::stream::Protocols::dynamixel;
    PacketInput input(opt.input == "hex", protocols);
    return run_session(session, input, opt);
}
