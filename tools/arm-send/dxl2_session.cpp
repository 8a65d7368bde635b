#include "dxl2_session.hpp"

#include <fmt/format.h>

#include "arm/protocol/command.hpp"
#include "arm/protocol/dxl2.hpp"
#include "arm/protocol/request_checks.hpp"
#include "arm/protocol/reply_errors.hpp"
#include "arm/registry/registry.hpp"
#include "arm/transport/fd_io.hpp"
#include "arm/transport/present_position.hpp"
#include "packet_lines.hpp"

namespace armsend {
namespace {

constexpr const char* kTool = "arm-send";
constexpr arm::Protocol kProtocol = arm::Protocol::dynamixel2;
constexpr arm::stream::Protocols kStream = arm::stream::Protocols::dynamixel2;

arm::text::Options printer_options(bool json, const arm::registry::ServoModel* servo, const arm::Model* model) {
    arm::text::Options o;
    o.json = json;
    o.servo = servo;
    o.model = model;
    return o;
}

// The error bits of a transaction's replies that make it a failure, all replies together (2.0:
// the error number and the alert bit).
std::uint8_t failing_bits(const arm::TransactionResult& r) {
    std::uint8_t bits = 0;
    for (const arm::Reply& rep : r.replies) bits |= arm::protocol::failing_error_bits(kProtocol, rep.error);
    return bits;
}

// "error alert from id 1, " before the round trip of a status with error bits.
std::string replied_errors(const arm::TransactionResult& r) {
    std::string s;
    for (const arm::Reply& rep : r.replies)
        if (const std::uint8_t b = arm::protocol::failing_error_bits(kProtocol, rep.error))
            s += fmt::format("error {} from id {}, ", arm::protocol::error_names(kProtocol, b), rep.id);
    return s;
}

// The packets of a transaction's replies: a fast read's servos share one combined packet,
// printed once.
std::vector<std::span<const std::uint8_t>> reply_packets(const arm::TransactionResult& r) {
    std::vector<std::span<const std::uint8_t>> out;
    for (const arm::Reply& rep : r.replies) {
        if (!out.empty() && std::equal(out.back().begin(), out.back().end(), rep.bytes.begin(), rep.bytes.end()))
            continue;
        out.emplace_back(rep.bytes);
    }
    return out;
}

}  // namespace

int initial_baud(const arm::registry::ServoModel& model) {
    const arm::registry::Register* reg = model.find("baud_rate");
    if (!reg || !reg->default_value) return 0;
    return model.baud_of(*reg->default_value).value_or(0);
}

Dxl2Session::Dxl2Session(const Dxl2Options& opt, arm::dxl2check::ServoMap servos,
                         const arm::registry::ServoModel* printer_servo, arm::Transport* transport, std::string port)
    : opt_(opt),
      servos_(std::move(servos)),
      printer_servo_(printer_servo),
      port_(std::move(port)),
      text_printer_(printer_options(false, printer_servo, opt.model)),
      json_printer_(printer_options(true, printer_servo, opt.model)) {
    out_.set_line_buffered(true);
    if (!transport) return;
    arm::BusMasterOptions bo;
    bo.timing.baud = transport->baud();
    // The servos' return delay is unknown (arm-servo may have set it): the longest any model
    // can be set to (254 x 2 us), so that no slow status is taken for a missing one.
    bo.timing.return_delay_us = arm::registry::longest_return_delay_us();
    bo.timing.latency_ms = opt.latency_ms;
    bo.retries = opt.retries;
    bo.echo = opt.echo;
    bo.protocol = kProtocol;
    bo.servo_model = servos_.fallback;
    master_.emplace(*transport, bo);
    for (const auto& [id, m] : servos_.by_id) master_->set_servo_model(id, *m);
    pacer_.emplace(*transport);
}

std::string Dxl2Session::timed_refusal() const {
    return opt_.model ? "" : "a timed stream is paced on an arm model only (leave out the times with --protocol dxl2)";
}

// An arm model's checks: the packet is a request of the model's protocol whose joint targets stay
// inside the joints' and the gripper's limits (as for a Protocol 1.0 arm).
std::string Dxl2Session::arm_refusal(std::span<const std::uint8_t> bytes, bool& joint_packet) const {
    joint_packet = false;
    if (!opt_.model) return "";
    const arm::motion::TargetsResult t = arm::motion::targets_of_packet(*opt_.model, bytes);
    if (!t.ok()) return t.error;
    joint_packet = t.targets.moves();
    return opt_.unsafe ? "" : arm::motion::limit_violation(*opt_.model, t.targets);
}

std::string Dxl2Session::describe(std::span<const std::uint8_t> b, arm::text::Direction d, bool json) {
    arm::text::Printer& printer = json ? json_printer_ : text_printer_;
    arm::stream::Event ev;
    ev.type = arm::stream::Event::Type::frame;
    ev.size = b.size();
    ev.bytes = b;
    ev.readings = arm::stream::evaluate(b, kStream, true).readings;
    arm::text::Origin origin;
    origin.direction = d;
    fmt::memory_buffer line;
    printer.event(ev, origin, line);
    std::string s(line.data(), line.size());
    while (!s.empty() && s.back() == '\n') s.pop_back();
    return json ? s : strip_origin(std::move(s));
}

int Dxl2Session::packet(std::span<const std::uint8_t> bytes, std::optional<double> t_ms) {
    ++count_;
    const std::string desc = strip_origin(arm::text::describe_packet(
        bytes, arm::text::Direction::to_device, printer_options(false, printer_servo_, opt_.model), kStream));
    bool joint_packet = false;
    if (const std::string why = arm_refusal(bytes, joint_packet); !why.empty())
        return bad(fmt::format("{} ({}): {}{}", desc, hex_of(bytes), why, opt_.unsafe ? "" : " (refused; --unsafe sends it)"));
    if (!opt_.unsafe)
        if (const std::string why = arm::dxl2check::refusal(bytes, servos_); !why.empty())
            return bad(fmt::format("{} ({}): {} (refused; --unsafe sends it)", desc, hex_of(bytes), why));
    if (auto e = timed_.admit(t_ms, joint_packet)) return bad(fmt::format("{}: {}", desc, *e));
    if (!master_) return dry_run(bytes);
    if (t_ms && !wait_for_time(*t_ms)) {
        --count_;  // stopped by a signal before this packet went out
        return 0;
    }
    arm::dxl2check::collect_addressed_ids(bytes, servos_, addressed_);
    // The latency from the leader's read (t=) to this write's start, on the clock both share.
    if (t_ms && opt_.monotonic_clock) latency_.add(arm::detail::steady_now() - static_cast<arm::Nanos>(*t_ms * 1e6));
    const arm::TransactionResult r = master_->send(bytes);
    ++sent_;
    for (const arm::Reply& rep : r.replies)
        if (rep.id <= arm::dxl2::kMaxId) addressed_.insert(rep.id);  // a broadcast PING's servos
    if (r.status == arm::TransactionStatus::gone || r.status == arm::TransactionStatus::io_error) {
        error(fmt::format("packet {} ({}): {}", count_, desc, r.message));
        return armcli::kExitIo;
    }
    print_transaction(bytes, r);
    if (r.status == arm::TransactionStatus::no_reply) {
        error(fmt::format("packet {} ({}): {}", count_, desc, r.message));
        ++no_reply_;
        if (int f = flush()) return f;
        return failed(armcli::kExitNoReply);
    }
    for (const arm::Reply& rep : r.replies)
        if (const std::uint8_t b = arm::protocol::failing_error_bits(kProtocol, rep.error))
            error(fmt::format("{}: packet {} ({}): id {} replied with error {:02x} ({})", port_, count_, desc, rep.id,
                              rep.error, arm::protocol::error_names(kProtocol, b)));
    if (int f = flush()) return f;
    if (failing_bits(r)) {
        ++error_replies_;
        return failed(armcli::kExitDeviceError);
    }
    return 0;
}

int Dxl2Session::junk(const arm::stream::Event& ev) {
    ++count_;
    const std::string bytes = fmt::format("{}{}", hex_of(ev.bytes), ev.size > ev.bytes.size() ? " ..." : "");
    if (ev.reject == arm::stream::Reject::bad_checksum)
        return bad(fmt::format("the {} packet at offset {} has a bad CRC: CRC {:04X}, expected {:04X} ({}; {} byte{} "
                               "skipped)",
                               arm::to_string(kProtocol), ev.reject_offset, ev.reject_checksum, ev.reject_expected,
                               bytes, ev.size, ev.size == 1 ? "" : "s"));
    return bad(fmt::format("{} byte{} at offset {} are not a packet of the {} protocol ({}{})", ev.size,
                           ev.size == 1 ? "" : "s", ev.offset, arm::to_string(kProtocol), bytes,
                           ev.reject == arm::stream::Reject::none
                               ? ""
                               : fmt::format("; the candidate at offset {}: {}", ev.reject_offset,
                                             arm::stream::to_string(ev.reject))));
}

int Dxl2Session::read_failure(int id, const arm::PositionReading& p) {
    if (p.transaction.status != arm::TransactionStatus::ok) {
        error(fmt::format("read-back of id {}: {}", id, p.transaction.message));
        return p.transaction.status == arm::TransactionStatus::no_reply ? armcli::kExitNoReply : armcli::kExitIo;
    }
    error(fmt::format("read-back: {}", p.failure));
    return p.device_error ? armcli::kExitDeviceError : armcli::kExitNoReply;
}

int Dxl2Session::read_back() {
    if (!master_) return 0;
    std::vector<std::pair<int, const arm::registry::ServoModel*>> servos;
    for (int id : addressed_) {
        if (id > arm::dxl2::kMaxId) continue;
        const arm::registry::ServoModel* m = servos_.model_of(id);
        if (!m) m = master_->servo_model(id);
        if (!m) {
            error(fmt::format("read-back of id {}: no servo model for this id (--servo or --servos names it)", id));
            return armcli::kExitUsage;
        }
        servos.emplace_back(id, m);
    }
    // Where the servos end up: after the motion the packets started (every 20 ms [ns] a poll).
    const arm::StillResult still = arm::wait_until_still(
        *master_, servos, static_cast<arm::Nanos>(opt_.settle_timeout_s * 1e9), 20'000'000);
    if (!still.read.ok()) return read_failure(still.read.transaction.missing_id, still.read);
    if (still.moving_id >= 0) {
        error(fmt::format("{}: read-back: id {} still moving after {:g} s", port_, still.moving_id,
                          opt_.settle_timeout_s));
        return armcli::kExitIo;
    }
    struct Read {
        int id;
        arm::PositionReading p;
    };
    std::vector<Read> reads;
    for (const auto& [id, m] : servos) {
        arm::PositionReading p = arm::read_present_position(*master_, id, *m);
        if (!p.ok()) return read_failure(id, p);
        reads.push_back({id, std::move(p)});
    }
    auto it = std::back_inserter(out_.buf());
    if (opt_.json) {
        fmt::format_to(it, "{{\"port\":");
        armcli::append_json_string(out_.buf(), port_);
        fmt::format_to(it, ",\"present_position\":[");
        for (size_t i = 0; i < reads.size(); ++i) {
            fmt::format_to(it, "{}{{\"id\":{},\"raw\":{},\"deg\":", i ? "," : "", reads[i].id, reads[i].p.raw);
            armcli::append_number(out_.buf(), reads[i].p.deg, 3);
            out_.buf().push_back('}');
        }
        fmt::format_to(it, "]}}\n");
    } else {
        for (const Read& r : reads) {
            fmt::format_to(it, "id {} present_position {} = ", r.id, r.p.raw);
            armcli::append_number(out_.buf(), r.p.deg, 3);
            fmt::format_to(it, " deg\n");
        }
    }
    return flush();
}

void Dxl2Session::torque_off() {
    if (!master_) return;
    for (int id : addressed_) {
        if (id > arm::dxl2::kMaxId) continue;
        const arm::registry::ServoModel* m = servos_.model_of(id);
        if (!m) m = master_->servo_model(id);
        const arm::registry::Register* reg = m ? m->find("torque_enable") : nullptr;
        const auto off = reg ? arm::registry::encode_value(*reg, 0) : std::nullopt;
        if (!off) {
            error(fmt::format("torque off id {}: no servo model with a torque_enable register for this id", id));
            continue;
        }
        const auto bytes = arm::dxl2::write(static_cast<std::uint8_t>(id), reg->address, *off);
        const arm::TransactionResult r = master_->send(bytes);
        if (r.status != arm::TransactionStatus::ok)
            error(fmt::format("torque off id {}: {}", id, r.message));
        else if (!opt_.quiet)
            print_transaction(bytes, r);
    }
    flush();
}

bool Dxl2Session::wait_for_time(double t_ms) {
    // --clock monotonic: a packet whose time has come goes at once, one ahead of it waits for it
    // (through the transport, so that on --port sim the servos move for the time waited).
    if (opt_.monotonic_clock) return pacer_->wait_until_steady(static_cast<arm::Nanos>(t_ms * 1e6), opt_.stopped);
    return pacer_->wait_until(timed_.due_ns(t_ms), opt_.stopped);
}

void Dxl2Session::summary() {
    if (!master_ || opt_.quiet) return;
    armsend::print_latency_line(kTool, latency_);
    armsend::append_bus_summary(out_.buf(), master_->totals(), opt_.json);
    flush();
}

void Dxl2Session::keep_going_summary() const {
    armsend::print_keep_going_summary(kTool, sent_, no_reply_, rejected_, error_replies_);
}

void Dxl2Session::print_request(std::span<const std::uint8_t> bytes) {
    if (opt_.quiet) return;
    auto it = std::back_inserter(out_.buf());
    if (opt_.json) {
        fmt::format_to(it, "{{\"packet\":{},\"port\":", count_);
        armcli::append_json_string(out_.buf(), port_);
        fmt::format_to(it, ",\"request\":{}", describe(bytes, arm::text::Direction::to_device, true));
    } else {
        fmt::format_to(it, "#{} > {}\n", count_, describe(bytes, arm::text::Direction::to_device, false));
    }
}

std::string Dxl2Session::status_text(const arm::TransactionResult& r) const {
    if (r.status != arm::TransactionStatus::ok) return "no_reply";
    const std::uint8_t bits = failing_bits(r);
    return bits ? "error:" + arm::protocol::error_names(kProtocol, bits) : "ok";
}

void Dxl2Session::print_transaction(std::span<const std::uint8_t> bytes, const arm::TransactionResult& r) {
    if (opt_.quiet) return;
    print_request(bytes);
    auto it = std::back_inserter(out_.buf());
    const double rtt_ms = static_cast<double>(r.round_trip_ns) * 1e-6;
    const auto packets = reply_packets(r);
    if (opt_.json) {
        fmt::format_to(it, ",\"replies\":[");
        for (size_t i = 0; i < packets.size(); ++i)
            fmt::format_to(it, "{}{}", i ? "," : "", describe(packets[i], arm::text::Direction::from_device, true));
        fmt::format_to(it, "],\"status\":");
        armcli::append_json_string(out_.buf(), status_text(r));
        fmt::format_to(it, ",\"rtt_ms\":{:.3f},\"attempts\":{},\"corrupt\":{},\"wrong_shape\":{},\"request_corrupt\":{}}}\n",
                       rtt_ms, r.attempts, r.corrupt, r.wrong_shape, r.request_corrupt);
        return;
    }
    for (const auto& p : packets)
        fmt::format_to(it, "#{} < {}\n", count_, describe(p, arm::text::Direction::from_device, false));
    if (r.status != arm::TransactionStatus::ok) {
        fmt::format_to(it, "#{} = no reply from id {} after {} attempt{}\n", count_, r.missing_id, r.attempts,
                       r.attempts == 1 ? "" : "s");
        return;
    }
    fmt::format_to(it, "#{} = {}rtt {:.3f} ms, {} attempt{}{}{}\n", count_, replied_errors(r), rtt_ms, r.attempts,
                   r.attempts == 1 ? "" : "s",
                   r.corrupt ? fmt::format(", {} corrupt repl{} rejected", r.corrupt, r.corrupt == 1 ? "y" : "ies") : "",
                   r.replies.empty() ? ", no reply expected" : "");
}

int Dxl2Session::dry_run(std::span<const std::uint8_t> bytes) {
    print_request(bytes);
    if (!opt_.quiet) {
        if (opt_.json) fmt::format_to(std::back_inserter(out_.buf()), ",\"dry_run\":true}}\n");
        else fmt::format_to(std::back_inserter(out_.buf()), "#{} = dry run (not sent)\n", count_);
    }
    return flush();
}

int Dxl2Session::failed(int status) {
    if (!first_failure_) first_failure_ = status;
    return opt_.keep_going ? 0 : status;
}

int Dxl2Session::bad(const std::string& message) {
    ++rejected_;
    fmt::print(stderr, "{}: packet {}: {}\n", kTool, count_, message);
    return failed(armcli::kExitBadRecord);
}

void Dxl2Session::error(const std::string& message) const { fmt::print(stderr, "{}: {}\n", kTool, message); }

int Dxl2Session::flush() {
    if (out_.end_record()) return 0;
    error("cannot write to standard output");
    return armcli::kExitIo;
}

}  // namespace armsend
