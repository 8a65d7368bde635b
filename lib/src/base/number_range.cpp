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

std::string printable_quote(std::string_view text) {
    constexpr size_t kShown = 40;
    static constexpr char kHex[] = "0123456789ABCDEF";
    std::string q = "'";
    for (unsigned char c : text.substr(0, kShown)) {
        if (c >= 0x20 && c < 0x7f) {
            q += static_cast<char>(c);
        } else {
            q += "\\x";
            q += kHex[c >> 4];
            q += kHex[c & 15];
        }
    }
    return q + (text.size() > kShown ? "...'" : "'");
}

std::string shortest_text(double v) {
    char text[32];  // the shortest round-trip form of any double fits in 24 characters
    auto [end, ec] = std::to_chars(text, text + sizeof text, v);
    return ec == std::errc() ? std::string(text, end) : std::string("?");
}

}  // namespace arm
