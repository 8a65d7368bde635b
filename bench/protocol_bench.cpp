// Packet protocol benchmarks: the framer alone, the framer + text printer (what
// arm-packet-decode does per byte), and record parsing + encoding (arm-packet-encode per
// record), on Protocol 1.0 + DC traffic and on Protocol 2.0 traffic (the *2 benchmarks). Also
// writes the captures that scripts/bench feeds to the real tools:
//
//   protocol_bench --generate-capture FILE BYTES     (1.0 + DC; then exits)
//   protocol_bench --generate-capture2 FILE BYTES    (Protocol 2.0; then exits)
//   protocol_bench --generate-records FILE COUNT     (motion-command records, then exits)
//   protocol_bench --generate-capture-mixed FILE BYTES  (1.0, DC and every kind of 2.0 packet:
//                                                     for comparing the decoder's output)
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "arm/protocol/capture.hpp"
#include "arm/protocol/command.hpp"
#include "arm/protocol/dc.hpp"
#include "arm/protocol/dxl.hpp"
#include "arm/protocol/dxl2.hpp"
#include "arm/protocol/framer.hpp"
#include "arm/registry/registry.hpp"

using namespace arm;

namespace {

// Mixed traffic as both arms' buses would carry it, interleaved: an ai-arm SYNC_WRITE with
// speeds, a READ of present_position and its status, a DC arm packet and the five joint
// replies, a DC joint WRITE and its status, with line noise (3 %) and a corrupted packet
// (bad checksum) now and then. Deterministic for a seed.
void append_traffic(std::vector<uint8_t>& out, std::mt19937& rng) {
    std::uniform_int_distribution<int> byte(0, 255), pos(0, 1023), dcpos(0, 720), sp(1, 127);
    std::vector<uint8_t> flat;
    for (uint8_t id = 1; id <= 6; ++id) {
        const auto p = dxl::le_bytes(uint16_t(pos(rng)));
        const auto s = dxl::le_bytes(uint16_t(1 + pos(rng)));
        flat.insert(flat.end(), {id, p[0], p[1], s[0], s[1]});
    }
    dxl::append_sync_write(out, 30, 4, flat);
    const uint8_t id = uint8_t(1 + byte(rng) % 7);
    auto r = dxl::read(id, 36, 2);
    out.insert(out.end(), r.begin(), r.end());
    auto st = dxl::status(id, 0, dxl::le_bytes(uint16_t(pos(rng))));
    out.insert(out.end(), st.begin(), st.end());
    dc::ArmPacket a;
    a.arm = 1;
    a.count = 5;
    for (int i = 0; i < 5; ++i)
        a.joints[i] = {uint8_t(i + 1), dc::Instr::write, 1, uint8_t(sp(rng)), uint16_t(dcpos(rng))};
    dc::append_arm_packet(out, a);
    for (int i = 0; i < 5; ++i)
        dc::append_status(out, {uint8_t(i + 1), 0, uint16_t(dcpos(rng))});
    dc::append_joint_request(out, {uint8_t(1 + byte(rng) % 12), dc::Instr::write, 1,
                                   uint8_t(sp(rng)), uint16_t(dcpos(rng))});
    dc::append_status(out, {uint8_t(1 + byte(rng) % 12), 0, std::nullopt});
    if (byte(rng) < 8) {
        for (int k = 0; k < 3; ++k) out.push_back(uint8_t(byte(rng)));
    }
    if (byte(rng) < 4) {
        auto bad = dxl::ping(uint8_t(byte(rng) % 200));
        bad.back() ^= 0x5A;
        out.insert(out.end(), bad.begin(), bad.end());
    }
}

// A Protocol 2.0 control loop on one bus of six XM430s, as DynamixelSDK drives one: a
// SYNC_WRITE of goal_position (4 bytes each), a FAST_SYNC_READ of present_position and the
// servos' combined reply, now and then a READ of present_current and its status, a BULK_READ
// and its six replies; line noise (3 %) and a corrupted packet (bad CRC) now and then.
void append_traffic2(std::vector<uint8_t>& out, std::mt19937& rng) {
    std::uniform_int_distribution<int> byte(0, 255), pos(0, 4095);
    const uint8_t ids[] = {1, 2, 3, 4, 5, 6};
    std::vector<dxl2::SyncWriteEntry> goals;
    std::vector<dxl2::Reply> slots;
    for (uint8_t id : ids) {
        goals.push_back({id, dxl2::value_bytes(uint32_t(pos(rng)), 4)});
        slots.push_back({id, 0, dxl2::value_bytes(uint32_t(pos(rng)), 4)});
    }
    auto put = [&](const dxl2::Bytes& b) { out.insert(out.end(), b.begin(), b.end()); };
    put(dxl2::sync_write(116, 4, goals));
    put(dxl2::sync_read(132, 4, ids, true));
    put(dxl2::fast_read_reply(slots));
    if (byte(rng) < 64) {
        const uint8_t id = ids[byte(rng) % 6];
        put(dxl2::read(id, 126, 2));
        put(dxl2::status(id, 0, dxl2::value_bytes(uint32_t(byte(rng)), 2)));
    }
    if (byte(rng) < 32) {
        std::vector<dxl2::BulkReadEntry> e;
        for (uint8_t id : ids) e.push_back({id, 128, 8});  // present_velocity and position
        put(dxl2::bulk_read(e));
        for (uint8_t id : ids) {
            dxl2::Bytes d = dxl2::value_bytes(uint32_t(byte(rng)), 4);
            const auto p = dxl2::value_bytes(uint32_t(pos(rng)), 4);
            d.insert(d.end(), p.begin(), p.end());
            put(dxl2::status(id, 0, d));
        }
    }
    if (byte(rng) < 8)
        for (int k = 0; k < 3; ++k) out.push_back(uint8_t(byte(rng)));
    if (byte(rng) < 4) {
        auto bad = dxl2::ping(uint8_t(byte(rng) % 200));
        bad.back() ^= 0x5A;
        put(bad);
    }
}

// Every kind of Protocol 2.0 packet the text decoder words, for comparing its output before and
// after a change (not timed): PING and its replies (registry models and an unknown number),
// READ / WRITE / REG_WRITE at any address with random bytes (stuffing, signed values, gaps,
// registers cut short), the upkeep instructions with good and bad options, unknown codes, SYNC
// and BULK reads and writes with their replies, FAST reads with fitting and misfitting combined
// replies, error bytes of every value, statuses without an error byte.
void append_traffic2_variety(std::vector<uint8_t>& out, std::mt19937& rng) {
    std::uniform_int_distribution<int> byte(0, 255), kind(0, 15), addr(0, 700), len(0, 9);
    auto put = [&](const dxl2::Bytes& b) { out.insert(out.end(), b.begin(), b.end()); };
    auto random_bytes = [&](size_t n) {
        dxl2::Bytes d(n);
        for (auto& b : d) b = uint8_t(byte(rng) < 32 ? (byte(rng) & 1 ? 0xFF : 0xFD) : byte(rng));
        return d;
    };
    auto id = [&] { return uint8_t(byte(rng) % 12); };
    static const std::vector<uint16_t> numbers = [] {
        std::vector<uint16_t> v{0xBEEF};
        for (const auto& m : registry::servo_models()) v.push_back(m.model_number);
        return v;
    }();
    const uint8_t error = byte(rng) < 200 ? 0 : uint8_t(byte(rng));
    switch (kind(rng)) {
        case 0: {
            const uint8_t i = id();
            const uint16_t n = numbers[size_t(byte(rng)) % numbers.size()];
            put(dxl2::ping(i));
            put(dxl2::status(i, error, dxl2::Bytes{uint8_t(n), uint8_t(n >> 8), uint8_t(byte(rng))}));
            break;
        }
        case 1:
        case 2: {
            const uint8_t i = id();
            const auto a = uint16_t(byte(rng) < 128 ? 64 + byte(rng) % 100 : addr(rng));
            const auto l = uint16_t(1 + len(rng));
            put(dxl2::read(i, a, l));
            put(dxl2::status(i, error, random_bytes(byte(rng) < 230 ? l : size_t(len(rng)))));
            break;
        }
        case 3: put(dxl2::write(id(), uint16_t(64 + byte(rng) % 100), random_bytes(size_t(len(rng))))); break;
        case 4: put(dxl2::reg_write(id(), uint16_t(addr(rng)), random_bytes(size_t(len(rng))))); break;
        case 5: {
            const uint8_t codes[] = {0x05, 0x06, 0x08, 0x10, 0x20, 0x07, 0x77, 0x55, 0x01};
            const uint8_t code = codes[size_t(byte(rng)) % std::size(codes)];
            dxl2::append_packet(out, id(), code, random_bytes(size_t(len(rng) % 3)));
            break;
        }
        case 6: {
            const dxl2::FactoryResetOption o[] = {dxl2::FactoryResetOption::all, dxl2::FactoryResetOption::except_id,
                                                  dxl2::FactoryResetOption::except_id_and_baud};
            put(dxl2::factory_reset(id(), o[byte(rng) % 3]));
            put(dxl2::control_table_backup(id(), byte(rng) & 1 ? dxl2::BackupOperation::store
                                                                : dxl2::BackupOperation::restore));
            put(dxl2::clear_multi_turn(id()));
            put(dxl2::action(id()));
            put(dxl2::reboot(id()));
            break;
        }
        case 7:
        case 8: {
            const bool fast = kind(rng) & 1;
            const auto a = uint16_t(64 + byte(rng) % 100);
            const auto l = uint16_t(1 + len(rng) % 8);
            std::vector<uint8_t> ids;
            for (int k = 0, n = 1 + byte(rng) % 6; k < n; ++k) ids.push_back(id());
            put(dxl2::sync_read(a, l, ids, fast));
            std::vector<dxl2::Reply> slots;
            for (uint8_t i : ids) {
                if (fast) slots.push_back({i, error, random_bytes(l)});
                else put(dxl2::status(i, error, random_bytes(byte(rng) < 230 ? l : size_t(len(rng)))));
            }
            if (fast) {
                if (byte(rng) < 20) slots.pop_back();  // a reply that does not fit the request
                if (!slots.empty()) put(dxl2::fast_read_reply(slots));
            }
            break;
        }
        case 9:
        case 10: {
            const bool fast = kind(rng) & 1;
            std::vector<dxl2::BulkReadEntry> e;
            for (int k = 0, n = 1 + byte(rng) % 5; k < n; ++k)
                e.push_back({id(), uint16_t(byte(rng) < 200 ? 64 + byte(rng) % 100 : addr(rng)), uint16_t(1 + len(rng))});
            put(dxl2::bulk_read(e, fast));
            std::vector<dxl2::Reply> slots;
            for (const auto& x : e) {
                if (fast) slots.push_back({x.id, error, random_bytes(x.length)});
                else put(dxl2::status(x.id, error, random_bytes(x.length)));
            }
            if (fast) put(dxl2::fast_read_reply(slots));
            break;
        }
        case 11: {
            const uint16_t l = uint16_t(1 << (byte(rng) % 3));
            std::vector<dxl2::SyncWriteEntry> e;
            for (int k = 0, n = 1 + byte(rng) % 6; k < n; ++k) e.push_back({id(), random_bytes(l)});
            put(dxl2::sync_write(uint16_t(64 + byte(rng) % 100), l, e));
            break;
        }
        case 12: {
            std::vector<dxl2::BulkWriteEntry> e;
            for (int k = 0, n = 1 + byte(rng) % 4; k < n; ++k)
                e.push_back({id(), uint16_t(64 + byte(rng) % 100), random_bytes(size_t(1 + len(rng)))});
            put(dxl2::bulk_write(e));
            break;
        }
        case 13:  // a combined reply with no FAST read before it, a status without an error byte
            put(dxl2::fast_read_reply(std::vector<dxl2::Reply>{{id(), error, random_bytes(4)}}));
            dxl2::append_packet(out, id(), uint8_t(dxl2::Instruction::status), {});
            break;
        case 14: put(dxl2::write(id(), uint16_t(addr(rng)), random_bytes(size_t(byte(rng) % 200)))); break;
        default: append_traffic2(out, rng); break;
    }
}

// 1.0 + DC traffic, the 2.0 control loop and every kind of 2.0 packet, interleaved.
void append_traffic_mixed(std::vector<uint8_t>& out, std::mt19937& rng) {
    const int k = int(rng() % 4);
    if (k == 0) append_traffic(out, rng);
    else if (k == 1) append_traffic2(out, rng);
    else append_traffic2_variety(out, rng);
}

const std::vector<uint8_t>& traffic2() {
    static const std::vector<uint8_t> t = [] {
        std::vector<uint8_t> v;
        std::mt19937 rng(2);
        while (v.size() < (16u << 20)) append_traffic2(v, rng);
        return v;
    }();
    return t;
}

const std::vector<uint8_t>& traffic() {
    static const std::vector<uint8_t> t = [] {
        std::vector<uint8_t> v;
        std::mt19937 rng(1);
        while (v.size() < (16u << 20)) append_traffic(v, rng);
        return v;
    }();
    return t;
}

// The framer alone on 16 MiB of the mixed traffic in 64 KiB chunks (arm-packet-decode's read
// size). Every event is consumed as a caller would: its type, size and first byte are read.
// The events must tile the input (frame + junk bytes = input bytes) and hold the frames that
// a one-chunk pass finds, or the run is an error, so a framer that skips work cannot look fast.
void framer_bench(benchmark::State& state, const std::vector<uint8_t>& t, stream::Protocols protocols) {
    const size_t chunk = 1 << 16;
    auto run = [&](size_t chunk_size, uint64_t& frames, uint64_t& bytes, uint64_t& first) {
        stream::Framer f(protocols);
        stream::Event ev;
        auto take = [&] {
            frames += ev.type == stream::Event::Type::frame;
            bytes += ev.size;
            first += ev.bytes[0];
        };
        for (size_t i = 0; i < t.size(); i += chunk_size) {
            f.feed(std::span(t).subspan(i, std::min(chunk_size, t.size() - i)));
            while (f.next(ev)) take();
        }
        f.finish();
        while (f.next(ev)) take();
    };
    uint64_t want_frames = 0, want_bytes = 0, want_first = 0;
    run(t.size(), want_frames, want_bytes, want_first);
    uint64_t frames = 0, bytes = 0, first = 0;
    for (auto _ : state) {
        frames = bytes = first = 0;
        run(chunk, frames, bytes, first);
        benchmark::DoNotOptimize(frames);
        benchmark::DoNotOptimize(bytes);
        benchmark::DoNotOptimize(first);
    }
    if (bytes != t.size() || want_bytes != t.size() || frames != want_frames || first != want_first)
        state.SkipWithError("the events do not tile the input or differ from a one-chunk pass");
    state.counters["frames"] = double(frames);
    state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(t.size()));
    state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(frames));
}
void BM_Framer(benchmark::State& state) { framer_bench(state, traffic(), stream::Protocols::both); }
BENCHMARK(BM_Framer)->Unit(benchmark::kMillisecond);
// Protocol 2.0 traffic, every protocol looked for (arm-packet-decode's default).
void BM_Framer2(benchmark::State& state) { framer_bench(state, traffic2(), stream::Protocols::all); }
BENCHMARK(BM_Framer2)->Unit(benchmark::kMillisecond);

void decode_bench(benchmark::State& state, const std::vector<uint8_t>& t, stream::Protocols protocols,
                  const registry::ServoModel* servo) {
    const size_t chunk = 1 << 20;
    text::Options opt;
    opt.servo = servo;
    for (auto _ : state) {
        capture::Decoder d(capture::Format::binary, protocols, opt);
        fmt::memory_buffer out;
        for (size_t i = 0; i < t.size(); i += chunk) {
            d.feed(std::span(t).subspan(i, std::min(chunk, t.size() - i)), out);
            benchmark::DoNotOptimize(out.data());
            out.clear();
        }
        d.finish(out);
    }
    state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(t.size()));
}
void BM_DecodeToText(benchmark::State& state) { decode_bench(state, traffic(), stream::Protocols::both, nullptr); }
BENCHMARK(BM_DecodeToText)->Unit(benchmark::kMillisecond);
// Protocol 2.0, registers named and in units (--servo XM430-W350).
void BM_DecodeToText2(benchmark::State& state) {
    decode_bench(state, traffic2(), stream::Protocols::all, registry::find_servo("XM430-W350"));
}
BENCHMARK(BM_DecodeToText2)->Unit(benchmark::kMillisecond);

std::string record(std::mt19937& rng) {
    std::uniform_real_distribution<double> q(-140, 140);
    return fmt::format("{:.3f} {:.3f} {:.3f} {:.3f} {:.3f} speed=30", q(rng), q(rng), q(rng),
                       q(rng), q(rng));
}

void BM_EncodeRecords(benchmark::State& state) {
    const Model m = *builtin_model(state.range(0) ? "dc-arm" : "ai-arm");
    std::mt19937 rng(3);
    std::vector<std::string> recs;
    for (int i = 0; i < 4096; ++i) recs.push_back(record(rng));
    motion::Command c;
    motion::Bytes out;
    size_t i = 0;
    for (auto _ : state) {
        out.clear();
        const auto& r = recs[i++ & 4095];
        if (motion::parse_command(r, false, c) || motion::encode(m, c, out)) state.SkipWithError("bad record");
        benchmark::DoNotOptimize(out.data());
    }
    state.SetItemsProcessed(int64_t(state.iterations()));
}
BENCHMARK(BM_EncodeRecords)->Arg(0)->Arg(1);

int generate_capture(const char* file, const char* bytes, void (*traffic)(std::vector<uint8_t>&, std::mt19937&)) {
    const unsigned long long want = std::strtoull(bytes, nullptr, 10);
    std::FILE* f = std::fopen(file, "wb");
    if (!f) return 3;
    std::mt19937 rng(7);
    std::vector<uint8_t> buf;
    unsigned long long done = 0;
    while (done < want) {
        buf.clear();
        while (buf.size() < (1u << 20)) traffic(buf, rng);
        const size_t n = size_t(std::min<unsigned long long>(buf.size(), want - done));
        if (std::fwrite(buf.data(), 1, n, f) != n) return 3;
        done += n;
    }
    return std::fclose(f) == 0 ? 0 : 3;
}

int generate_records(const char* file, const char* count) {
    const unsigned long n = std::strtoul(count, nullptr, 10);
    std::FILE* f = std::fopen(file, "w");
    if (!f) return 3;
    std::mt19937 rng(5);
    for (unsigned long i = 0; i < n; ++i) std::fprintf(f, "%s\n", record(rng).c_str());
    return std::fclose(f) == 0 ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc == 4 && std::strcmp(argv[1], "--generate-capture") == 0)
        return generate_capture(argv[2], argv[3], append_traffic);
    if (argc == 4 && std::strcmp(argv[1], "--generate-capture2") == 0)
        return generate_capture(argv[2], argv[3], append_traffic2);
    if (argc == 4 && std::strcmp(argv[1], "--generate-capture-mixed") == 0)
        return generate_capture(argv[2], argv[3], append_traffic_mixed);
    if (argc == 4 && std::strcmp(argv[1], "--generate-records") == 0)
        return generate_records(argv[2], argv[3]);
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
