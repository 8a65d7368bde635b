#include "records.hpp"

#include <charconv>
#include <cmath>
#include <cstring>

namespace armcli {

LineReader::LineReader(std::FILE* in) : in_(in), buf_(1 << 16) {}

bool LineReader::next(std::string_view& line) {
    for (;;) {
        const char* start = buf_.data() + begin_;
        const void* nl = std::memchr(start, '\n', end_ - begin_);
        if (nl || (eof_ && begin_ < end_)) {
            size_t len = nl ? static_cast<const char*>(nl) - start : end_ - begin_;
            line = std::string_view(start, len);
            begin_ += len + (nl ? 1 : 0);
            if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
            ++line_number_;
            return true;
        }
        if (eof_) return false;
        // Move the partial line to the front; grow only for a line longer than the buffer.
        size_t partial = end_ - begin_;
        std::memmove(buf_.data(), start, partial);
        begin_ = 0;
        end_ = partial;
        if (end_ == buf_.size()) buf_.resize(buf_.size() * 2);
        size_t got = std::fread(buf_.data() + end_, 1, buf_.size() - end_, in_);
        end_ += got;
        if (got == 0) {
            eof_ = true;
            failed_ = std::ferror(in_) != 0;
        }
    }
}

std::string_view strip_comment(std::string_view line) {
    if (auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; };
    while (!line.empty() && blank(line.front())) line.remove_prefix(1);
    while (!line.empty() && blank(line.back())) line.remove_suffix(1);
    return line;
}

size_t split_tokens(std::string_view record, std::vector<std::string_view>& tokens) {
    tokens.clear();
    size_t i = 0, n = record.size();
    auto sep = [](char c) { return c == ' ' || c == '\t' || c == ',' || c == '\r'; };
    while (i < n) {
        while (i < n && sep(record[i])) ++i;
        size_t start = i;
        while (i < n && !sep(record[i])) ++i;
        if (i > start) tokens.push_back(record.substr(start, i - start));
    }
    return tokens.size();
}

bool parse_number(std::string_view token, double& value) {
    if (token.empty()) return false;
    const char* first = token.data();
    const char* last = first + token.size();
    if (*first == '+') ++first;  // from_chars does not take a leading '+'
    auto [ptr, ec] = std::from_chars(first, last, value, std::chars_format::general);
    return ec == std::errc() && ptr == last && std::isfinite(value);
}

std::optional<std::string> parse_numbers(std::string_view record, std::vector<double>& values) {
    thread_local std::vector<std::string_view> tokens;
    split_tokens(record, tokens);
    values.resize(tokens.size());
    for (size_t i = 0; i < tokens.size(); ++i)
        if (!parse_number(tokens[i], values[i]))
            return "'" + std::string(tokens[i]) + "' is not a number";
    return std::nullopt;
}

std::string join_args(const std::vector<std::string>& args) {
    std::string line;
    for (auto& a : args) {
        if (!line.empty()) line += ' ';
        line += a;
    }
    return line;
}

bool split_key_value(std::string_view token, std::string_view& key, std::string_view& value) {
    auto eq = token.find('=');
    if (eq == std::string_view::npos || eq == 0) return false;
    key = token.substr(0, eq);
    value = token.substr(eq + 1);
    return true;
}

}  // namespace armcli
