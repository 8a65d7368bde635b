#include "arm/protocol/framer.hpp"

#include <algorithm>
#include <cstring>

namespace arm::stream {

std::string_view to_string(Reject r) {
    switch (r) {
        case Reject::none: return "none";
        case Reject::bad_checksum: return "bad checksum";
        case Reject::bad_fields: return "fields out of range";
        case Reject::truncated: return "truncated";
    }
    return "?";
}

namespace {

bool has(Protocols p, Protocols bit) { return (uint8_t(p) & uint8_t(bit)) != 0; }

Candidate reject(Reject why, size_t size = 0) {
    Candidate c;
    c.verdict = Candidate::Verdict::reject;
    c.reason = why;
    c.size = size;
    return c;
}

Candidate need_more_or_truncated(bool at_end) {
    if (at_end) return reject(Reject::truncated);
    Candidate c;
    c.verdict = Candidate::Verdict::need_more;
    return c;
}

Candidate bad_checksum(std::span<const uint8_t> frame, uint8_t expected) {
    Candidate c = reject(Reject::bad_checksum, frame.size());
    c.checksum = frame.back();
    c.expected = expected;
    return c;
}

inline __attribute__((always_inline)) Candidate accept(size_t size, uint8_t readings) {
    Candidate c;
    c.verdict = Candidate::Verdict::accept;
    c.size = size;
    c.readings = readings;
    return c;
}

uint16_t le16(const uint8_t* p) { return uint16_t(p[0] | (p[1] << 8)); }

// The readings of a framed FF FF packet with a good checksum, as the codecs' rules decide them
// (dxl::instruction_fits / status_fits, the DC field rules of dc.hpp); inline, for every packet.
inline __attribute__((always_inline)) uint8_t ff_readings(std::span<const uint8_t> b, bool dxl,
                                                          bool dc) {
    const uint8_t id = b[2], len = b[3], code = b[4];
    uint8_t readings = 0;
    if (dxl && len >= dxl::kMinLength && len <= dxl::kMaxLength) {
        if (dxl::instruction_fits(id, code, b.subspan(5, size_t(len) - 2))) readings |= kDxlInstruction;
        if (dxl::status_fits(id, code)) readings |= kDxlStatus;
    }
    if (dc && len <= dc::kWriteLength) {
        const bool joint_id = dc::is_joint_id(id);
        if (joint_id || id == dc::kBroadcastId) {
            if (code == uint8_t(dc::Instr::write) && len == dc::kWriteLength) {
                if (dc::write_fields_ok(b[5], b[6], le16(&b[7]))) readings |= kDcRequest;
            } else if (code == uint8_t(dc::Instr::read) && len == dc::kReadLength) {
                readings |= kDcRequest;
            }
        }
        if (joint_id && !(code & protocol::kErrorByteReserved) &&
            (len == dc::kStatusLength ||
             (len == dc::kStatusWithPositionLength && le16(&b[5]) <= dc::kPositionMax)))
            readings |= kDcStatus;
    }
    return readings;
}

// Protocol 2.0's byte stuffing held in INST .. last parameter: every FF FF FD is followed by
// the FD the sender inserts (dxl2.hpp). memchr finds the rare FD bytes; each is looked at.
bool stuffing_holds(std::span<const uint8_t> body) {
    const uint8_t* const begin = body.data();
    const uint8_t* const end = begin + body.size();
    const uint8_t* p = begin + std::min<size_t>(2, body.size());
    while (p < end && (p = static_cast<const uint8_t*>(std::memchr(p, dxl2::kStuffing, size_t(end - p))))) {
        if (p[-1] == 0xFF && p[-2] == 0xFF) {
            if (p + 1 >= end || p[1] != dxl2::kStuffing) return false;
            p += 2;  // past the inserted FD
        } else {
            ++p;
        }
    }
    return true;
}

// A Protocol 2.0 candidate: b starts FF FF FD 00. The CRC-16 covers the header to the last
// parameter; LEN (little-endian) counts INST, the parameters and the CRC.
Candidate evaluate_dxl2(std::span<const uint8_t> b, bool at_end) {
    constexpr size_t kLenAt = 5, kInstAt = 7;
    if (b.size() < kInstAt) return need_more_or_truncated(at_end);
    const uint8_t id = b[4];
    const size_t len = le16(&b[kLenAt]);
    if ((id > dxl2::kMaxId && id != dxl2::kBroadcastId) || len < dxl2::kMinLength ||
        len + kInstAt > dxl2::kMaxPacketSize)
        return reject(Reject::none);
    const size_t total = len + kInstAt;
    if (b.size() < total) return need_more_or_truncated(at_end);
    const auto frame = b.first(total);
    const uint16_t expected = dxl2::crc16(frame.first(total - 2));
    const uint16_t got = le16(&frame[total - 2]);
    if (got != expected) {
        Candidate c = reject(Reject::bad_checksum, total);
        c.checksum = got;
        c.expected = expected;
        return c;
    }
    const uint8_t code = frame[kInstAt];
    const bool status = code == uint8_t(dxl2::Instruction::status);
    uint8_t readings = 0;
    if (status && len >= dxl2::kMinLength + 1) readings = kDxl2Status;  // with its error byte
    else if (!status && dxl2::instruction_from_byte(code)) readings = kDxl2Instruction;
    const bool fast_reply = status && id == dxl2::kBroadcastId;  // never stuffed
    if (!readings || (!fast_reply && !stuffing_holds(frame.subspan(kInstAt, total - 2 - kInstAt))))
        return reject(Reject::bad_fields, total);
    return accept(total, readings);
}

// Inlined into the framer's fast path: it runs once per packet.
inline __attribute__((always_inline)) Candidate evaluate_ff(std::span<const uint8_t> b,
                                                            Protocols protocols, bool at_end) {
    // b[0] == FF here.
    if (b.size() < 2) return need_more_or_truncated(at_end);
    if (b[1] != dxl::kHeader) return reject(Reject::none);
    if (b.size() < 3) return need_more_or_truncated(at_end);
    if (b[2] == dxl::kHeader) return reject(Reject::none);  // no id is FF: the real header may be next
    if (b.size() < 4) return need_more_or_truncated(at_end);
    // FF FF FD 00: LEN 0 is no 1.0 or DC packet, so this is Protocol 2.0's header or nothing.
    if (b[2] == dxl2::kHeader[2] && b[3] == dxl2::kHeader[3])
        return has(protocols, Protocols::dynamixel2) ? evaluate_dxl2(b, at_end) : reject(Reject::none);
    const uint8_t len = b[3];
    const bool dxl = has(protocols, Protocols::dynamixel);
    const bool dc = has(protocols, Protocols::dc);
    const bool len_ok = (dxl && len >= dxl::kMinLength && len <= dxl::kMaxLength) ||
                        (dc && len >= dc::kReadLength && len <= dc::kWriteLength);
    if (!len_ok) return reject(Reject::none);
    const size_t total = size_t(len) + 4;
    if (b.size() < total) return need_more_or_truncated(at_end);
    const auto frame = b.first(total);
    // Both protocols' checksum over ID .. last parameter.
    const uint8_t expected = dxl::checksum(frame.subspan(2, total - 3));
    if (expected != frame.back()) return bad_checksum(frame, expected);
    const uint8_t readings = ff_readings(frame, dxl, dc);
    if (!readings) return reject(Reject::bad_fields, total);
    return accept(total, readings);
}

// The field rules of dc::decode_arm_packet over a framed arm packet, inline (it is out of line
// and fills a whole ArmPacket; this runs for every arm packet of a capture); keep them equal to
// those (StreamArm.VerdictEqualsDecoder checks it). Which rule fails does not matter here.
inline __attribute__((always_inline)) bool arm_entries_hold(std::span<const uint8_t> b) {
    const uint8_t arm = b[1], n = b[2];
    const unsigned first_id = arm == 1 ? 1 : 7;  // arm 1 holds JIDs 1-6, arm 2 holds 7-12
    unsigned seen = 0;                            // bit JID: named already
    bool ok = true;
    for (size_t i = 0; i < n; ++i) {
        const uint8_t* e = b.data() + 3 + dc::kArmEntrySize * i;
        const unsigned id = e[0], bit = 1u << (id & 15);
        ok &= id - first_id < unsigned(dc::kMaxJoints) && !(seen & bit) && e[1] <= uint8_t(dc::Instr::read);
        seen |= bit;
        if (e[1] == uint8_t(dc::Instr::write))  // EN, SPEED, POS must hold (a READ's are ignored)
            ok &= dc::write_fields_ok(e[2], e[3], le16(&e[4]));
    }
    return ok;
}

inline __attribute__((always_inline)) Candidate evaluate_arm(std::span<const uint8_t> b,
                                                             bool at_end) {
    // ARM and N reject early so that a lone 05 in line noise does not hold up the stream for
    // 40 bytes.
    if (b.size() < 2) return need_more_or_truncated(at_end);
    const uint8_t arm = b[1];
    if (arm != 1 && arm != 2) return reject(Reject::none);
    if (b.size() < 3) return need_more_or_truncated(at_end);
    const uint8_t n = b[2];
    if (n < 1 || n > dc::kMaxJoints) return reject(Reject::none);
    const size_t total = 4 + dc::kArmEntrySize * n;
    if (b.size() < total) return need_more_or_truncated(at_end);
    const auto frame = b.first(total);
    const uint8_t expected = dc::checksum(frame.subspan(1, total - 2));  // ARM .. last entry
    if (expected != frame.back()) return bad_checksum(frame, expected);
    if (!arm_entries_hold(frame)) return reject(Reject::bad_fields, total);
    return accept(total, kDcArm);
}

// The rule at one offset; inlined into the framer's fast path.
inline __attribute__((always_inline)) Candidate evaluate_inline(std::span<const uint8_t> b,
                                                                Protocols protocols, bool at_end) {
    if (b.empty()) return Candidate{};
    if (b[0] == dxl::kHeader) return evaluate_ff(b, protocols, at_end);
    if (b[0] == dc::kStartCode && has(protocols, Protocols::dc)) return evaluate_arm(b, at_end);
    return Candidate{};
}

}  // namespace

Candidate evaluate(std::span<const uint8_t> b, Protocols protocols, bool at_end) {
    return evaluate_inline(b, protocols, at_end);
}

Framer::Framer(Protocols protocols) : protocols_(protocols) {
    header_byte_[dxl::kHeader] = true;
    if (has(protocols, Protocols::dc)) header_byte_[dc::kStartCode] = true;
}

void Framer::feed(std::span<const uint8_t> chunk) {
    chunk_ = chunk.data();
    chunk_len_ = chunk.size();
    pos_ = 0;
    chunk_offset_ = fed_;
    fed_ += chunk.size();
    carry_from_chunk_ = 0;  // what is carried now came from earlier chunks
}

void Framer::finish() {
    finished_ = true;
    // The last chunk may be gone now (it is valid only until next() returned false): what is
    // carried stays carried, never read back from it.
    carry_from_chunk_ = 0;
}

void Framer::add_junk(const uint8_t* p, size_t n, uint64_t offset) {
    if (n == 0) return;
    if (junk_len_ == 0) junk_start_ = offset;
    if (junk_len_ < kJunkPreview) {
        const size_t k = std::min<size_t>(n, kJunkPreview - junk_len_);
        std::memcpy(junk_preview_.data() + junk_len_, p, k);
    }
    junk_len_ += n;
}

void Framer::note_reject(const Candidate& c, uint64_t offset) {
    if (c.reason == Reject::none) return;
    ++rejected_[size_t(c.reason)];
    if (junk_reject_ != Reject::none) return;
    junk_reject_ = c.reason;
    junk_reject_offset_ = offset;
    junk_reject_checksum_ = c.checksum;
    junk_reject_expected_ = c.expected;
}

bool Framer::take_junk(Event& ev) {
    if (junk_len_ == 0) return false;
    ev = Event{};
    ev.type = Event::Type::junk;
    ev.offset = junk_start_;
    ev.size = junk_len_;
    ev.bytes = std::span<const uint8_t>(junk_preview_.data(),
                                        std::min<uint64_t>(junk_len_, kJunkPreview));
    ev.reject = junk_reject_;
    ev.reject_offset = junk_reject_offset_;
    ev.reject_checksum = junk_reject_checksum_;
    ev.reject_expected = junk_reject_expected_;
    junk_len_ = 0;
    junk_reject_ = Reject::none;
    return true;
}

bool Framer::next(Event& ev) {
    if (pending_frame_) {
        pending_frame_ = false;
        ev = pending_;
        return true;
    }
    return step(ev);
}

// Reports a frame found at `p`: a junk run before it is reported first and the frame waits in
// pending_. `copy`: p points into the carry, which shifts before the frame is taken.
__attribute__((always_inline)) inline bool Framer::emit_frame(Event& ev, const uint8_t* p, size_t size, uint8_t readings,
                        uint64_t offset, bool copy) {
    if (copy) {
        std::memcpy(frame_copy_.data(), p, size);
        p = frame_copy_.data();
    }
    Event& f = junk_len_ ? pending_ : ev;
    if (junk_len_) {
        take_junk(ev);
        pending_frame_ = true;
    }
    f.type = Event::Type::frame;
    f.offset = offset;
    f.size = size;
    f.readings = readings;
    f.bytes = std::span<const uint8_t>(p, size);
    f.reject = Reject::none;
    return true;
}

// Slow path: bytes carried over from an earlier chunk come first.
Framer::Step Framer::step_carried(Event& ev) {
    while (carry_len_ > 0) {
        if (carry_len_ <= carry_from_chunk_) {
            // Every byte still carried is also in the current chunk, right before pos_:
            // go back to reading the chunk in place (the fast path) instead of carrying.
            pos_ -= carry_len_;
            carry_len_ = 0;
            carry_from_chunk_ = 0;
            break;
        }
        // Top up from the chunk so that the longest packet fits.
        const size_t room = kMaxFrame - std::min(carry_len_, kMaxFrame);
        const size_t take = std::min(room, chunk_len_ - pos_);
        if (take) {
            std::memcpy(carry_.data() + carry_len_, chunk_ + pos_, take);
            carry_len_ += take;
            pos_ += take;
            carry_from_chunk_ += take;
        }
        std::span<const uint8_t> w(carry_.data(), carry_len_);
        Candidate c = header_byte_[w[0]] ? evaluate(w, protocols_, finished_ && pos_ == chunk_len_)
                                         : Candidate{};
        if (c.verdict == Candidate::Verdict::need_more) {
            return Step::need_more;  // the chunk is used up (take filled the carry otherwise)
        }
        if (c.verdict == Candidate::Verdict::accept) {
            // Copy out before the carry shifts.
            emit_frame(ev, carry_.data(), c.size, c.readings, carry_offset_, true);
            std::memmove(carry_.data(), carry_.data() + c.size, carry_len_ - c.size);
            carry_len_ -= c.size;
            carry_offset_ += c.size;
            return Step::frame;
        }
        if (c.verdict == Candidate::Verdict::reject) note_reject(c, carry_offset_);
        add_junk(carry_.data(), 1, carry_offset_);
        std::memmove(carry_.data(), carry_.data() + 1, carry_len_ - 1);
        --carry_len_;
        ++carry_offset_;
    }
    return Step::drained;
}

// Fast path: straight from the chunk. True with a frame; false when the chunk is used up (its
// tail carried when it may start a packet).
__attribute__((always_inline)) inline bool Framer::step_chunk(Event& ev) {
    while (pos_ < chunk_len_) {
        // Skip bytes that cannot start a packet.
        size_t i = pos_;
        while (i < chunk_len_ && !header_byte_[chunk_[i]]) ++i;
        if (i > pos_) {
            add_junk(chunk_ + pos_, i - pos_, chunk_offset_ + pos_);
            pos_ = i;
            if (i == chunk_len_) break;
        }
        std::span<const uint8_t> w(chunk_ + pos_, chunk_len_ - pos_);
        Candidate c = evaluate_inline(w, protocols_, false);
        if (c.verdict == Candidate::Verdict::need_more) {
            // Carry the tail (shorter than the candidate, so at most kMaxFrame bytes).
            std::memcpy(carry_.data(), w.data(), w.size());
            carry_len_ = w.size();
            carry_from_chunk_ = 0;  // these bytes stay carried until the next chunk
            carry_offset_ = chunk_offset_ + pos_;
            pos_ = chunk_len_;
            break;
        }
        if (c.verdict == Candidate::Verdict::accept) {
            const uint64_t off = chunk_offset_ + pos_;
            pos_ += c.size;
            return emit_frame(ev, w.data(), c.size, c.readings, off, false);
        }
        if (c.verdict == Candidate::Verdict::reject) note_reject(c, chunk_offset_ + pos_);
        add_junk(chunk_ + pos_, 1, chunk_offset_ + pos_);
        ++pos_;
    }
    return false;
}

// Finds the next frame; a junk run before it is reported first (the frame waits in pending_).
bool Framer::step(Event& ev) {
    for (;;) {
        // The carry is empty nearly always: test it here rather than pay a call per frame.
        const Step carried = carry_len_ > 0 ? step_carried(ev) : Step::drained;
        if (carried != Step::drained) return carried == Step::frame;
        if (step_chunk(ev)) return true;
        if (carry_len_ > 0 && finished_) continue;  // resolve the tail as truncated / junk
        if (finished_ && carry_len_ == 0) return take_junk(ev);
        return false;
    }
}

}  // namespace arm::stream
