#include "arm/protocol/capture.hpp"

#include <algorithm>
#include <cstring>

#include "arm/base/number_range.hpp"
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

// "2026/12/17 11:08:53 socat[17399] N opening ...": socat's own messages (-d), which go to
// standard error with the -v/-x dump when both are captured with 2> capture.log.
bool socat_diagnostic(std::string_view l) {
    const size_t tag = l.find(" socat[");
    return tag != std::string_view::npos && tag >= 19 && tag <= 32 && l[4] == '/' && l[7] == '/' &&
           l[10] == ' ' && l[13] == ':' && l[16] == ':' && l.find("] ", tag) != std::string_view::npos;
}

}  // namespace

// ---- interceptty ------------------------------------------------------------------------
// interceptty (geoffmeyers/interceptty, interceptty.c dumpbuff(); interceptty-nicedump) writes
// one of these, each line "DIR BYTES" where DIR is '<' (program to device) or '>' followed by a
// tab (device to program), optionally after a "-T" timestamp "[SSSSSSSS:UUUUUU]" (or the spaces
// that stand for it on the later lines of one read):
//   per byte (default)   "< 0x54 (T)", "> \t0x0a ([LF])", "< 0xff" (0.6: no "(c)" outside 33..126;
//                        later versions print "(c)" for every byte, the byte itself above 127)
//   -e EOL               "< 54(T):0d([CR]):0a([LF])" (with -f hex: "< 54:0d:0a")
//   interceptty-nicedump "<  54 0d 0a                      | T  " (up to 10 bytes, then " | ASCII")

namespace {

void skip_blanks(std::string_view l, size_t& i) {
    while (i < l.size() && (l[i] == ' ' || l[i] == '\t')) ++i;
}

// "[12345678:123456]": interceptty -T's timestamp (seconds mod 1e8, microseconds).
void skip_interceptty_stamp(std::string_view l, size_t& i) {
    if (i >= l.size() || l[i] != '[') return;
    size_t j = i + 1;
    while (j < l.size() && ((l[j] >= '0' && l[j] <= '9') || l[j] == ':')) ++j;
    if (j < l.size() && l[j] == ']' && j > i + 1) i = j + 1;
}

bool hex_pair(std::string_view l, size_t i) {
    return i + 1 < l.size() && hex_digit(l[i]) >= 0 && hex_digit(l[i + 1]) >= 0;
}

uint8_t pair_value(std::string_view l, size_t i) {
    return uint8_t(hex_digit(l[i]) << 4 | hex_digit(l[i + 1]));
}

// "(T)", "([LF])", "(\xff)" after a byte of the -e form: the index past it (`i` when there is
// none), or npos when it is malformed. A '[' byte shows as "([)", a control's name as "([LF])".
size_t skip_char_repr(std::string_view l, size_t i) {
    if (i >= l.size() || l[i] != '(') return i;
    if (i + 1 < l.size() && l[i + 1] == '[') {
        size_t k = i + 2;
        while (k < l.size() && l[k] >= 'A' && l[k] <= 'Z') ++k;
        if (k > i + 2 && k + 1 < l.size() && l[k] == ']' && l[k + 1] == ')') return k + 2;
    }
    return i + 2 < l.size() && l[i + 2] == ')' ? i + 3 : std::string_view::npos;
}

// The -e form: "HH[(c)]" items separated by ':'.
bool parse_compact(std::string_view l, size_t i, Line& out) {
    for (;;) {
        if (!hex_pair(l, i)) return false;
        out.bytes.push_back(pair_value(l, i));
        i = skip_char_repr(l, i + 2);
        if (i == std::string_view::npos) return false;
        if (i == l.size()) return true;
        if (l[i] != ':') return false;
        ++i;
    }
}

// The nicedump form: "HH HH ... | ASCII".
bool parse_nicedump(std::string_view l, size_t i, Line& out) {
    while (i < l.size() && l[i] != '|') {
        if (!hex_pair(l, i) || (i + 2 < l.size() && l[i + 2] != ' ')) return false;
        out.bytes.push_back(pair_value(l, i));
        i += 2;
        skip_blanks(l, i);
    }
    return i < l.size() && !out.bytes.empty();
}

bool parse_interceptty_bytes(std::string_view l, size_t i, Line& out) {
    if (i + 1 < l.size() && l[i] == '0' && (l[i + 1] == 'x' || l[i + 1] == 'X')) {
        if (!hex_pair(l, i + 2) || (i + 4 < l.size() && l[i + 4] != ' ' && l[i + 4] != '\t')) return false;
        out.bytes.push_back(pair_value(l, i + 2));
        return true;
    }
    // " | " never occurs in the -e form: a '|' byte shows there as "7c(|)".
    if (l.find(" | ", i) != std::string_view::npos) return parse_nicedump(l, i, out);
    return parse_compact(l, i, out);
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
        out.error = printable_quote(bad->token) +
                    " is not hex bytes (expected pairs of hex digits, optional 0x)";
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
    if (l == "--" || l.empty() || socat_diagnostic(l)) {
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
    skip_blanks(l, i);
    skip_interceptty_stamp(l, i);
    skip_blanks(l, i);
    if (i == l.size() || l[i] == '#') {  // blank, or -e's "# Using '[LF]' as end of line char"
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
    skip_blanks(l, i);
    if (!parse_interceptty_bytes(l, i, out)) {
        out.bytes.clear();
        out.type = Line::Type::error;
        out.error = "not interceptty bytes (expected '< 0xHH', '< HH(c):HH(c)' as with -e, or "
                    "'< HH HH | ASCII' as from interceptty-nicedump)";
        return;
    }
    out.type = Line::Type::data;
}

namespace {

// What the first lines of a capture (up to 16, the last one only when it is the only one: it may
// be cut) look like.
struct HeadLines {
    int socat = 0, interceptty = 0, hex = 0, other = 0;
};

HeadLines classify_head(std::string_view s) {
    HeadLines n;
    Line l;
    size_t pos = 0;
    for (int k = 0; k < 16 && pos < s.size(); ++k) {
        size_t e = s.find('\n', pos);
        if (e == std::string_view::npos) {
            if (k > 0) break;
            e = s.size();
        }
        const std::string_view line = s.substr(pos, e - pos);
        pos = e + 1;
        Line h;
        if (socat_header(line, h)) {
            ++n.socat;
            continue;
        }
        parse_interceptty_line(line, l);
        if (l.type == Line::Type::data) {
            ++n.interceptty;
            continue;
        }
        if (l.type == Line::Type::skip) continue;
        parse_hex_line(line, l);
        if (l.type == Line::Type::data) ++n.hex;
        else if (l.type == Line::Type::error) ++n.other;
    }
    return n;
}

bool is_text(std::span<const uint8_t> head) {
    for (const uint8_t c : head)
        if (!(c == '\n' || c == '\r' || c == '\t' || (c >= 0x20 && c < 0x7F))) return false;
    return true;
}

}  // namespace

Format detect(std::span<const uint8_t> head) {
    if (head.empty()) return Format::binary;
    const std::string_view s(reinterpret_cast<const char*>(head.data()), head.size());
    const HeadLines n = classify_head(s);
    // interceptty after 0.6 shows a byte above 127 as itself ("> \t0xff (\xff)"): such a log is
    // not text, but every line of it is an interceptty line.
    if (n.interceptty && !n.hex && !n.other && !n.socat) return Format::interceptty;
    if (!is_text(head)) return Format::binary;
    if (n.socat) return Format::socat;
    if (n.interceptty && !n.hex) return Format::interceptty;
    if (n.hex && !n.other) return Format::hex;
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
      unknown_(protocols) {
    if (protocols == stream::Protocols::dynamixel || protocols == stream::Protocols::dc ||
        protocols == stream::Protocols::dynamixel2)
        witness_.emplace(protocols);
}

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
    if (witness_) witness_->feed(d, b);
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
        decide_format(out);
    }
    if (format_ == Format::binary) {
        bytes(text::Direction::unknown, data, out);
        return;
    }
    feed_text(data, out);
}

void Decoder::decide_format(fmt::memory_buffer& out) {
    format_ = detect(head_);
    std::vector<uint8_t> h;
    h.swap(head_);
    feed(h, out);
}

void Decoder::detect_now(fmt::memory_buffer& out) {
    if (format_ == Format::auto_detect && std::find(head_.begin(), head_.end(), '\n') != head_.end())
        decide_format(out);
}

void Decoder::finish(fmt::memory_buffer& out) {
    if (format_ == Format::auto_detect) decide_format(out);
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
    if (witness_) witness_->finish();
}

std::optional<std::string> Decoder::protocol_warning(std::string_view stream, std::string_view chosen_by) const {
    return witness_ ? witness_->warning(stream, chosen_by) : std::nullopt;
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
