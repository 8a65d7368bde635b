#include "arm/records/hex_line.hpp"

#include "arm/records/time_field.hpp"
#include "arm/records/tokens.hpp"

namespace arm::records {

namespace {

// Whether every character is a hex digit and they pair up into bytes.
bool whole_hex_bytes(std::string_view digits) {
    if (digits.empty() || digits.size() % 2 != 0) return false;
    for (char c : digits)
        if (hex_digit(c) < 0) return false;
    return true;
}

}  // namespace

std::optional<HexError> append_hex_line(std::string_view line, std::vector<uint8_t>& out) {
    thread_local std::vector<std::string_view> tokens;  // reused: a capture has many lines
    split_tokens(strip_comment(line), tokens);
    for (const std::string_view token : tokens) {
        std::string_view digits = token;
        if (digits.starts_with("0x") || digits.starts_with("0X")) digits.remove_prefix(2);
        if (!whole_hex_bytes(digits)) return HexError{token, digits};
        for (size_t k = 0; k < digits.size(); k += 2)
            out.push_back(static_cast<uint8_t>(hex_digit(digits[k]) << 4 | hex_digit(digits[k + 1])));
    }
    return std::nullopt;
}

}  // namespace arm::records

namespace arm::records {

bool HexTextReader::line(std::string_view text, std::vector<uint8_t>& out, std::string& error) {
    ++line_number_;
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    const TimeField time = split_time_field(text);
    if (!time.error.empty()) {
        error = "line " + std::to_string(line_number_) + ": " + time.error;
        return false;
    }
    const size_t before = out.size();
    const auto bad = append_hex_line(time.rest, out);
    if (!bad && time.t_ms && out.size() == before) {
        // A time belongs to the packet its line starts: with no bytes it would pass to the next
        // line's packet, which carries (or lacks) a time of its own.
        error = "line " + std::to_string(line_number_) + ": t= without the packet bytes it times";
        return false;
    }
    if (!bad) {
        if (time.t_ms) times_.push_back({bytes_, *time.t_ms});
        bytes_ += out.size() - before;
        return true;
    }
    error = "line " + std::to_string(line_number_) + ": '" + std::string(bad->digits) +
            "' is not hex bytes (expected pairs of hex digits)";
    return false;
}

std::optional<double> HexTextReader::time_at(uint64_t offset) {
    while (!times_.empty() && times_.front().offset < offset) times_.pop_front();
    if (times_.empty() || times_.front().offset != offset) return std::nullopt;
    const double t = times_.front().t_ms;
    times_.pop_front();
    return t;
}

bool HexTextReader::feed(std::string_view text, std::vector<uint8_t>& out, std::string& error) {
    partial_.append(text);
    size_t begin = 0, nl;
    while ((nl = partial_.find('\n', begin)) != std::string::npos) {
        if (!line(std::string_view(partial_).substr(begin, nl - begin), out, error)) return false;
        begin = nl + 1;
    }
    partial_.erase(0, begin);
    return true;
}

bool HexTextReader::finish(std::vector<uint8_t>& out, std::string& error) {
    const bool ok = partial_.empty() || line(partial_, out, error);
    partial_.clear();
    return ok;
}

}  // namespace arm::records
