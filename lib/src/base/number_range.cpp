#include "arm/base/number_range.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

namespace arm {

namespace {

// "NAME: problem", or the problem alone when there is no name (CLI11 puts the option's).
std::string named(std::string_view name, std::string problem) {
    return name.empty() ? problem : std::string(name) + ": " + problem;
}

}  // namespace

bool NumberRange::contains(double v) const {
    if (!std::isfinite(v)) return false;
    const bool above_lo = lo_end == End::open ? v > lo : v >= lo;
    const bool below_hi = hi_end == End::open ? v < hi : v <= hi;
    return above_lo && below_hi;
}

std::string NumberRange::str() const {
    std::string s = lo_end == End::open ? "(" : "[";
    s += shortest_text(lo) + ", " + shortest_text(hi);
    s += hi_end == End::open ? ")" : "]";
    if (!unit.empty()) s += " " + std::string(unit);
    return s;
}

bool parse_finite(std::string_view text, double& value) {
    if (text.empty()) return false;
    const char* first = text.data();
    const char* last = first + text.size();
    if (*first == '+') ++first;  // from_chars does not take a leading '+'
    // general: decimal and exponent forms; no "0x" hex floats. "nan" and "inf" parse, and are
    // refused by the isfinite test; a value beyond a double's range is result_out_of_range.
    double v = 0;
    auto [ptr, ec] = std::from_chars(first, last, v, std::chars_format::general);
    if (ec != std::errc() || ptr != last || !std::isfinite(v)) return false;  // value untouched
    value = v;
    return true;
}

std::optional<std::string> range_error(std::string_view name, double value, const NumberRange& range) {
    if (range.contains(value)) return std::nullopt;
    const std::string what = std::isfinite(value) ? " is outside " : " is not a finite number in ";
    return named(name, shortest_text(value) + what + range.str());
}

std::optional<std::string> parse_in_range(std::string_view name, std::string_view text,
                                          const NumberRange& range, double& value) {
    double v = 0;
    if (!parse_finite(text, v)) return named(name, printable_quote(text) + " is not a number in " + range.str());
    if (auto e = range_error(name, v, range)) return e;
    value = v;
    return std::nullopt;
}

namespace {

void append_hex_escape(std::string& out, unsigned char c) {
    static constexpr char kHex[] = "0123456789ABCDEF";
    out += "\\x";
    out += kHex[c >> 4];
    out += kHex[c & 15];
}

// Length of the well-formed UTF-8 sequence of a printable code point (U+00A0 and up) at the
// start of `s`, else 0 (Unicode 15, table 3-7: no overlong form, no surrogate, at most U+10FFFF).
size_t printable_utf8_length(std::string_view s) {
    const auto b = [&](size_t i) { return i < s.size() ? static_cast<unsigned char>(s[i]) : 0u; };
    const unsigned lead = b(0);
    const size_t n = lead >= 0xC2 && lead <= 0xDF ? 2 : lead >= 0xE0 && lead <= 0xEF ? 3
                                                      : lead >= 0xF0 && lead <= 0xF4 ? 4 : 0;
    if (n == 0) return 0;
    unsigned low = 0x80, high = 0xBF;  // the range of the second byte
    if (lead == 0xE0) low = 0xA0;
    if (lead == 0xED) high = 0x9F;
    if (lead == 0xF0) low = 0x90;
    if (lead == 0xF4) high = 0x8F;
    if (b(1) < low || b(1) > high) return 0;
    for (size_t i = 2; i < n; ++i)
        if ((b(i) & 0xC0) != 0x80) return 0;
    if (lead == 0xC2 && b(1) < 0xA0) return 0;  // U+0080..U+009F: the C1 controls
    return n;
}

}  // namespace

std::string printable_quote(std::string_view text) {
    constexpr size_t kShown = 40;
    std::string q = "'";
    for (unsigned char c : text.substr(0, kShown)) {
        if (c >= 0x20 && c < 0x7f)
            q += static_cast<char>(c);
        else
            append_hex_escape(q, c);
    }
    return q + (text.size() > kShown ? "...'" : "'");
}

std::string printable_text(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (size_t i = 0; i < text.size();) {
        const unsigned char c = static_cast<unsigned char>(text[i]);
        if (c >= 0x20 && c < 0x7f) {
            out += static_cast<char>(c);
            ++i;
        } else if (const size_t n = c >= 0x80 ? printable_utf8_length(text.substr(i)) : 0) {
            out.append(text.substr(i, n));
            i += n;
        } else {
            append_hex_escape(out, c);
            ++i;
        }
    }
    return out;
}

std::string shortest_text(double v) {
    char text[32];  // the shortest round-trip form of any double fits in 24 characters
    auto [end, ec] = std::to_chars(text, text + sizeof text, v);
    return ec == std::errc() ? std::string(text, end) : std::string("?");
}

}  // namespace arm
