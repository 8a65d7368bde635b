#include "arm/protocol/capture.hpp"

#include <algorithm>
#include <cstring>

#include "arm/records/hex_line.hpp"
#include "arm/records/time_field.hpp"

namespace arm::capture {

std::string_view to_string(Format f) {
    switch (f) {
        case Format::binary: return "bin";
        case Format::hex: return "hex";
        case Format::socat: return "socat";
        case Format::interceptty: return "interceptty";
        case Format::auto_detect: return "auto";
    }
    return "?";
}

std::optional<Format> format_from_string(std::string_view s) {
    if (s == "bin" || s == "binary") return Format::binary;
    if (s == "hex") return Format::hex;
    if (s == "socat") return Format::socat;
    if (s == "interceptty") return Format::interceptty;
    if (s == "auto") return Format::auto_detect;
    return std::nullopt;
}

namespace {

using records::hex_digit;

// "> 2026/12/13 08:58:07.000125038  length=13 from=0 to=12": the direction and timestamp.
bool socat_header(std::string_view l, Line& out) {
    if (l.size() < 25 || (l[0] != '>' && l[0] != '<') || l[1] != ' ') return false;
    // YYYY/MM/DD HH:MM:SS
    const std::string_view d = l.substr(2);
    auto digits = [&](size_t from, size_t n) {
        for (size_t i = from; i < from + n; ++i)
            if (i >= d.size() || d[i] < '0' || d[i] > '9') return false;
        return true;
    };
    if (!(digits(0, 4) && d[4] == '/' && digits(5, 2) && d[7] == '/' && digits(8, 2) &&
          d[10] == ' ' && digits(11, 2) && d[13] == ':' && digits(14, 2) && d[16] == ':' &&
          digits(17, 2)))
        return false;
    size_t end = d.find("  length=");
    if (end == std::string_view::npos) end = d.find(' ', 19);
    if (end == std::string_view::npos) end = d.size();
    out.type = Line::Type::header;
    out.direction = l[0] == '>' ? text::Direction::to_device : text::Direction::from_device;
    out.timestamp = d.substr(0, end);
    return true;
}

bool is_hex_pair_at(std::string_view l, size_t i) {
    return i + 1 < l.size() && hex_digit(l[i]) >= 0 && hex_digit(l[i + 1]) >= 0 &&
           (i + 2 == l.size() || l[i + 2] == ' ');
}

}  // namespace

void parse_hex_line(std::string_view line, Line& out) {
    out.bytes.clear();
    out.type = Line::Type::data;
    out.direction = text::Direction::unknown;
    out.lossy = false;
    const records::TimeField time = records::split_time_field(line);
    out.t_ms = time.t_ms;
    if (!time.error.empty()) {
        out.type = Line::Type::error;
        out.error = time.error;
        return;
    }
    if (auto bad = records::append_hex_line(time.rest, out.bytes)) {
        out.type = Line::Type::error;
        out.error = fmt::format("'{}' is not hex bytes (expected pairs of hex digits, optional 0x)",
                                bad->token.substr(0, 40));
        out.bytes.clear();
        return;
    }
    if (out.bytes.empty()) out.type = Line::Type::skip;
}

void parse_socat_line(std::string_view l, Line& out) {
    out.bytes.clear();
    out.lossy = false;
    out.error.clear();
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    if (socat_header(l, out)) return;
    if (l == "--" || l.empty()) {
        out.type = Line::Type::skip;
        return;
    }
    out.type = Line::Type::data;
    out.direction = text::Direction::unknown;  // the block's, from its header
    // -x: " ff ff 01 ..." — the whole chunk on one line (socat 1.7.4 measured: a 40-byte read is
    // one line of 40 pairs). With -v the hex is cut into rows of 16, padded to column 48, and an
    // ASCII column follows after two spaces; the pair scan stops at that gap (column 49 is a
    // space), so ASCII that looks like hex is never read as bytes.
    if (l.size() >= 3 && l[0] == ' ' && is_hex_pair_at(l, 1)) {
        for (size_t i = 1; i + 1 < l.size() && l[i - 1] == ' '; i += 3) {
            if (!is_hex_pair_at(l, i)) break;
            out.bytes.push_back(uint8_t(hex_digit(l[i]) << 4 | hex_digit(l[i + 1])));
        }
        return;
    }
    // -v alone: text with "\r" for CR, a line end for LF, '.' for every other non-printable.
    for (size_t i = 0; i < l.size(); ++i) {
        if (l[i] == '\\' && i + 1 < l.size() && l[i + 1] == 'r') {
            out.bytes.push_back('\r');
            ++i;
        } else {
            if (l[i] == '.') out.lossy = true;
            out.bytes.push_back(uint8_t(l[i]));
        }
    }
    out.bytes.push_back('\n');
}

void parse_interceptty_line(std::string_view l, Line& out) {
    out.bytes.clear();
    out.lossy = false;
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    size_t i = 0;
    while (i < l.size() && (l[i] == ' ' || l[i] == '\t')) ++i;
    if (i == l.size()) {
        out.type = Line::Type::skip;
        return;
    }
    if (l[i] != '<' && l[i] != '>') {
        out.type = Line::Type::error;
        out.error = "not an interceptty line (expected '< 0xHH' or '> 0xHH')";
        return;
    }
    out.direction = l[i] == '<' ? text::Direction::to_device : text::Direction::from_device;
    ++i;
    while (i < l.size() && (l[i] == ' ' || l[i] == '\t')) ++i;
    if (i + 4 > l.size() || l[i] != '0' || (l[i + 1] != 'x' && l[i + 1] != 'X') ||
        hex_digit(l[i + 2]) < 0 || hex_digit(l[i + 3]) < 0 ||
        (i + 4 < l.size() && l[i + 4] != ' ' && l[i + 4] != '\t')) {
        out.type = Line::Type::error;
        out.error = "not an interceptty byte (expected '< 0xHH' or '> 0xHH')";
        return;
    }
    out.type = Line::Type::data;
    out.bytes.push_back(uint8_t(hex_digit(l[i + 2]) << 4 | hex_digit(l[i + 3])));
}

Format detect(std::span<const uint8_t> head) {
    // Binary if any byte is neither printable ASCII nor whitespace.
    size_t n = head.size();
    for (size_t i = 0; i < n; ++i) {
        const uint8_t c = head[i];
        if (!(c == '\n' || c == '\r' || c == '\t' || (c >= 0x20 && c < 0x7F))) return Format::binary;
    }
    if (n == 0) return Format::binary;
    // Look at the first few non-empty lines (the last one may be cut).
    std::string_view s(reinterpret_cast<const char*>(head.data()), n);
    Line l;
    int socat = 0, intercept = 0, hex = 0, other = 0;
    size_t pos = 0;
    for (int k = 0; k < 16 && pos < s.size(); ++k) {
        size_t e = s.find('\n', pos);
        if (e == std::string_view::npos) {
            if (k > 0) break;  // a cut last line says little
            e = s.size();
        }
        std::string_view line = s.substr(pos, e - pos);
        pos = e + 1;
        Line h;
        if (socat_header(line, h)) {
            ++socat;
            continue;
        }
        parse_interceptty_line(line, l);
        if (l.type == Line::Type::data) {
            ++intercept;
            continue;
        }
        parse_hex_line(line, l);
        if (l.type == Line::Type::data) ++hex;
        else if (l.type == Line::Type::error) ++other;
    }
    if (socat) return Format::socat;
    if (intercept && !hex) return Format::interceptty;
    if (hex && !other) return Format::hex;
    // Printable text that is none of these: treat as bytes (ASCII traffic).
    return Format::binary;
}

Decoder::Decoder(Format format, stream::Protocols protocols, text::Options options,
                 bool swap_direction, ErrorSink on_error)
    : format_(format),
      protocols_(protocols),
      swap_(swap_direction),
      on_error_(std::move(on_error)),
      printer_(options),
      to_device_(protocols),
      from_device_(protocols),
      unknown_(protocols) {}

Decoder::Side& Decoder::side(text::Direction d) {
    return d == text::Direction::to_device     ? to_device_
           : d == text::Direction::from_device ? from_device_
                                               : unknown_;
}

std::string_view Decoder::stamp_at(const Side& s, uint64_t offset) const {
    const size_t n = std::min<size_t>(s.blocks, s.block_offset.size());
    for (size_t k = 0; k < n; ++k) {
        const size_t i = (s.blocks - 1 - k) % s.block_offset.size();
        if (s.block_offset[i] <= offset) return stamps_[s.block_stamp[i]];
    }
    return {};
}

void Decoder::note_line_time(Side& s, double t_ms) {
    const size_t i = s.blocks % s.block_offset.size();
    s.block_offset[i] = s.framer.fed();
    s.block_stamp[i] = next_stamp_;
    ++s.blocks;
    stamps_[next_stamp_] = records::time_field(t_ms);
    next_stamp_ = uint16_t((next_stamp_ + 1) % 256);
}

std::string_view Decoder::line_time_at(const Side& s, uint64_t offset) const {
    // A line's time belongs to the packet that starts the line, not to one found later in it.
    const size_t n = std::min<size_t>(s.blocks, s.block_offset.size());
    for (size_t k = 0; k < n; ++k) {
        const size_t i = (s.blocks - 1 - k) % s.block_offset.size();
        if (s.block_offset[i] == offset) return stamps_[s.block_stamp[i]];
        if (s.block_offset[i] < offset) break;
    }
    return {};
}

void Decoder::drain(Side& s, text::Direction d, fmt::memory_buffer& out) {
    stream::Event ev;
    while (s.framer.next(ev)) {
        text::Origin o{ev.offset, d, {}};
        if (format_ == Format::socat) o.timestamp = stamp_at(s, ev.offset);
        if (format_ == Format::hex) o.timestamp = line_time_at(s, ev.offset);
        printer_.event(ev, o, out);
    }
}

void Decoder::bytes(text::Direction d, std::span<const uint8_t> b, fmt::memory_buffer& out) {
    if (b.empty()) return;
    Side& s = side(d);
    if (format_ == Format::socat && !current_stamp_.empty()) {
        const size_t last = (s.blocks + s.block_offset.size() - 1) % s.block_offset.size();
        if (s.blocks == 0 || s.block_stamp[last] != uint16_t((next_stamp_ + 255) % 256)) {
            const size_t i = s.blocks % s.block_offset.size();
            s.block_offset[i] = s.framer.fed();
            s.block_stamp[i] = uint16_t((next_stamp_ + 255) % 256);
            ++s.blocks;
        }
    }
    s.framer.feed(b);
    drain(s, d, out);
}

void Decoder::line(std::string_view l, fmt::memory_buffer& out) {
    ++line_no_;
    switch (format_) {
        case Format::hex: parse_hex_line(l, parsed_); break;
        case Format::socat: parse_socat_line(l, parsed_); break;
        case Format::interceptty: parse_interceptty_line(l, parsed_); break;
        default: return;
    }
    auto flip = [&](text::Direction d) {
        if (!swap_ || d == text::Direction::unknown) return d;
        return d == text::Direction::to_device ? text::Direction::from_device
                                               : text::Direction::to_device;
    };
    switch (parsed_.type) {
        case Line::Type::skip: return;
        case Line::Type::error:
            ++bad_lines_;
            if (on_error_) on_error_(line_no_, parsed_.error);
            return;
        case Line::Type::header:
            current_dir_ = flip(parsed_.direction);
            stamps_[next_stamp_] = std::string(parsed_.timestamp);
            current_stamp_ = stamps_[next_stamp_];
            next_stamp_ = uint16_t((next_stamp_ + 1) % 256);
            return;
        case Line::Type::data:
            if (parsed_.lossy && !warned_lossy_) {
                warned_lossy_ = true;
                if (on_error_)
                    on_error_(line_no_,
                              "socat -v text shows non-printable bytes as '.': bytes are lost "
                              "(capture with socat -x -v)");
            }
            if (format_ == Format::hex && parsed_.t_ms && !parsed_.bytes.empty())
                note_line_time(side(flip(parsed_.direction)), *parsed_.t_ms);
            bytes(format_ == Format::socat ? current_dir_ : flip(parsed_.direction), parsed_.bytes,
                  out);
            return;
    }
}

void Decoder::feed_text(std::span<const uint8_t> data, fmt::memory_buffer& out) {
    const char* p = reinterpret_cast<const char*>(data.data());
    const char* end = p + data.size();
    while (p < end) {
        const char* nl = static_cast<const char*>(std::memchr(p, '\n', size_t(end - p)));
        const char* stop = nl ? nl : end;
        if (skipping_long_line_) {
            if (nl) {
                skipping_long_line_ = false;
                partial_.clear();
            }
        } else if (partial_.size() + size_t(stop - p) > kMaxLine) {
            ++line_no_;
            ++bad_lines_;
            if (on_error_) on_error_(line_no_, fmt::format("line longer than {} bytes skipped", kMaxLine));
            partial_.clear();
            skipping_long_line_ = !nl;
        } else if (partial_.empty() && nl) {
            line(std::string_view(p, size_t(nl - p)), out);
        } else {
            partial_.append(p, stop);
            if (nl) {
                line(partial_, out);
                partial_.clear();
            }
        }
        p = nl ? nl + 1 : end;
    }
}

void Decoder::feed(std::span<const uint8_t> data, fmt::memory_buffer& out) {
    if (format_ == Format::auto_detect) {
        const size_t want = 4096 - head_.size();
        const size_t k = std::min(want, data.size());
        head_.insert(head_.end(), data.begin(), data.begin() + long(k));
        data = data.subspan(k);
        if (head_.size() < 4096) return;
        format_ = detect(head_);
        std::vector<uint8_t> h;
        h.swap(head_);
        feed(h, out);
    }
    if (format_ == Format::binary) {
        bytes(text::Direction::unknown, data, out);
        return;
    }
    feed_text(data, out);
}

void Decoder::finish(fmt::memory_buffer& out) {
    if (format_ == Format::auto_detect) {
        format_ = detect(head_);
        std::vector<uint8_t> h;
        h.swap(head_);
        feed(h, out);
    }
    if (format_ != Format::binary && !partial_.empty() && !skipping_long_line_) {
        std::string last;
        last.swap(partial_);
        line(last, out);
    }
    for (auto d : {text::Direction::to_device, text::Direction::from_device, text::Direction::unknown}) {
        Side& s = side(d);
        s.framer.finish();
        drain(s, d, out);
    }
}

void Decoder::stats(fmt::memory_buffer& out) const {
    uint64_t bad = 0, fields = 0, trunc = 0;
    for (const Side* s : {&to_device_, &from_device_, &unknown_}) {
        bad += s->framer.rejected(stream::Reject::bad_checksum);
        fields += s->framer.rejected(stream::Reject::bad_fields);
        trunc += s->framer.rejected(stream::Reject::truncated);
    }
    printer_.stats(out, bad, fields, trunc);
}

}  // namespace arm::capture
