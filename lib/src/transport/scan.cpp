// Finding servos on a line (scan.hpp).
#include "arm/transport/scan.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "arm/protocol/dxl.hpp"
#include "arm/protocol/dxl2.hpp"
#include "arm/registry/registry.hpp"

namespace arm::scan {
namespace {

using Bytes = std::vector<uint8_t>;
constexpr int kBitsPerByte = 10;            // 8N1
constexpr int kMaxReplies2 = 253;           // ids 0..252
constexpr int kPing1Bytes = 6 + 6;          // a 1.0 PING and its status, 6 bytes each

Nanos wire_ns(int bytes, int baud) { return Nanos(bytes) * kBitsPerByte * 1'000'000'000LL / baud; }
// The longest a servo can be set to wait before its status [ns] (508 us): a slower answer would
// be taken for silence.
Nanos longest_return_delay() { return Nanos(registry::longest_return_delay_us() * 1'000); }

// Reads whatever arrives until `deadline` on the transport's clock, or until `enough` says stop.
Bytes read_until(Transport& t, Nanos deadline, const std::function<bool(const Bytes&)>& enough) {
    Bytes got;
    uint8_t buf[512];
    for (Nanos now = t.now(); now < deadline; now = t.now()) {
        const IoResult r = t.read(buf, deadline - now);
        if (r.status != IoStatus::ok) break;
        got.insert(got.end(), buf, buf + r.count);
        if (enough && enough(got)) break;
    }
    return got;
}

std::string model_name(int number, int protocol) {
    for (const registry::ServoModel& m : registry::servo_models())
        if (m.model_number == number && m.protocol == protocol) return m.name;
    const registry::ServoModel* m = registry::servo_by_number(static_cast<uint16_t>(number));
    return m ? m->name : "";
}

// Every PING status in `got` (2.0), resynchronising past noise.
void collect_statuses2(const Bytes& got, int baud, std::vector<Found>& out) {
    for (size_t at = 0; at < got.size();) {
        const dxl2::ParseResult r = dxl2::parse_packet(std::span(got).subspan(at));
        if (r.status != dxl2::ParseStatus::ok) {
            ++at;
            continue;
        }
        const auto reply = dxl2::status_reply(r.frame);
        if (reply && reply->data.size() == 3 && r.frame.id <= dxl2::kMaxId) {
            const int number = reply->data[0] | (reply->data[1] << 8);
            out.push_back({r.frame.id, 2, baud, number, reply->data[2], model_name(number, 2)});
        }
        at += r.frame.size;
    }
}

bool scan_protocol2(Transport& t, int baud, const Options& o, std::vector<Found>& out, std::string& error) {
    t.discard_input();
    const IoResult w = t.write(dxl2::ping(dxl2::kBroadcastId));
    if (w.status != IoStatus::ok) {
        error = w.message;
        return false;
    }
    const Bytes got = read_until(t, t.now() + broadcast_window(baud, o.reply_margin), nullptr);
    std::vector<Found> found;
    collect_statuses2(got, baud, found);
    for (const Found& f : found)
        if (f.id >= o.first_id && f.id <= o.last_id) out.push_back(f);
    return true;
}

// A 1.0 READ of `length` bytes at `address` of `id`, or nullopt.
std::optional<Bytes> read1(Transport& t, int id, uint8_t address, uint8_t length, Nanos timeout, bool echo) {
    t.discard_input();
    const Bytes request = dxl::read(static_cast<uint8_t>(id), address, length);
    if (t.write(request).status != IoStatus::ok) return std::nullopt;
    const size_t skip = echo ? request.size() : 0;
    const size_t want = skip + 6u + length;
    Bytes got = read_until(t, t.now() + timeout, [&](const Bytes& b) { return b.size() >= want; });
    if (got.size() < skip) return std::nullopt;
    got.erase(got.begin(), got.begin() + long(skip));
    const dxl::ParseResult r = dxl::parse_status(got);
    if (r.status != dxl::ParseStatus::ok || r.packet.id != id || r.packet.params.size() != length) return std::nullopt;
    return Bytes(r.packet.params.begin(), r.packet.params.end());
}

// Takes the echo of each PING sent (its exact bytes, in order) out of what came back.
void remove_echoes(Bytes& got, int first_id, int last_id) {
    size_t from = 0;
    for (int id = first_id; id <= last_id; ++id) {
        const Bytes ping = dxl::ping(static_cast<uint8_t>(id));
        const auto at = std::search(got.begin() + long(from), got.end(), ping.begin(), ping.end());
        if (at == got.end()) continue;
        from = size_t(at - got.begin());
        got.erase(at, at + long(ping.size()));
    }
}

// Every 1.0 PING status in `got` (FF FF ID 02 ERR CKS), by id.
std::vector<int> status_ids1(const Bytes& got) {
    std::vector<int> ids;
    for (size_t at = 0; at + 1 < got.size();) {
        const dxl::ParseResult r = dxl::parse_status(std::span(got).subspan(at));
        if (r.status != dxl::ParseStatus::ok) {
            ++at;
            continue;
        }
        if (r.packet.params.empty() && std::find(ids.begin(), ids.end(), r.packet.id) == ids.end())
            ids.push_back(r.packet.id);
        at += r.packet.bytes.size();
    }
    std::sort(ids.begin(), ids.end());
    return ids;
}

// The PINGs go out one slot apart, a slot being a PING, its status and the longest return delay
// on the wire, so that on the bus no reply meets the next request; the replies are read as they
// come and matched by their id. The adapter's and the host's latency then delay only when the
// replies are read, not the sweep: 253 ids take 0.16 s at 1 Mbit/s, whatever the latency.
bool scan_protocol1(Transport& t, int baud, const Options& o, std::vector<Found>& out, std::string& error) {
    t.discard_input();
    const Nanos slot = ping_timeout(baud, 0);
    Bytes got;
    const int last = std::min(o.last_id, int(dxl::kMaxId));
    for (int id = o.first_id; id <= last; ++id) {
        const IoResult w = t.write(dxl::ping(static_cast<uint8_t>(id)));
        if (w.status != IoStatus::ok) {
            error = w.message;
            return false;
        }
        const Bytes some = read_until(t, t.now() + slot, nullptr);
        got.insert(got.end(), some.begin(), some.end());
    }
    const Bytes rest = read_until(t, t.now() + o.reply_margin, nullptr);
    got.insert(got.end(), rest.begin(), rest.end());
    if (o.echo) remove_echoes(got, o.first_id, last);
    for (int id : status_ids1(got)) {
        if (id < o.first_id || id > last) continue;
        // Every 1.0 table starts Model Number (0, 2 bytes), Firmware Version (2).
        Found f{id, 1, baud, 0, -1, ""};
        if (const auto head = read1(t, id, 0, 3, ping_timeout(baud, o.reply_margin), o.echo)) {
            f.model_number = (*head)[0] | ((*head)[1] << 8);
            f.firmware = (*head)[2];
            f.model = model_name(f.model_number, 1);
        }
        out.push_back(f);
    }
    return true;
}

}  // namespace

Nanos broadcast_window(int baud, Nanos margin) {
    return wire_ns(kMaxReplies2 * int(dxl2::kPingStatusSize), baud) + longest_return_delay() + margin;
}

Nanos ping_timeout(int baud, Nanos margin) { return wire_ns(kPing1Bytes, baud) + longest_return_delay() + margin; }

std::vector<Found> scan(const OpenAt& open, const Options& o, const Progress& progress, std::string& error) {
    std::vector<Found> found;
    size_t opened = 0;
    std::string last_error;
    for (int baud : o.rates) {
        OpenResult port = open(baud);
        if (!port.transport) {
            // Some adapters take no 4 or 4.5 Mbit/s: that rate is skipped, the others scanned.
            last_error = port.error;
            if (progress) progress(fmt::format("{} bit/s: skipped: {}", baud, port.error));
            continue;
        }
        ++opened;
        const size_t before = found.size();
        if (o.protocol2) {
            if (progress) progress(fmt::format("{} bit/s: Protocol 2.0, broadcast PING", baud));
            if (!scan_protocol2(*port.transport, baud, o, found, error)) return found;
        }
        if (o.protocol1) {
            if (progress) progress(fmt::format("{} bit/s: Protocol 1.0, PING of ids {} to {}", baud, o.first_id,
                                               std::min(o.last_id, int(dxl::kMaxId))));
            if (!scan_protocol1(*port.transport, baud, o, found, error)) return found;
        }
        if (progress) progress(fmt::format("{} bit/s: {} found", baud, found.size() - before));
    }
    if (opened == 0) error = last_error;
    return found;
}

}  // namespace arm::scan
