#include "arm/records/tokens.hpp"

#include <algorithm>
#include <cctype>

#include "arm/base/number_range.hpp"
#include "arm/records/record_ranges.hpp"

namespace arm::records {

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
    while (i < n) {
        while (i < n && is_separator(record[i])) ++i;
        size_t start = i;
        while (i < n && !is_separator(record[i])) ++i;
        if (i > start) tokens.push_back(record.substr(start, i - start));
    }
    return tokens.size();
}

bool parse_number(std::string_view token, double& value) { return parse_finite(token, value); }

std::optional<std::string> parse_numbers(std::string_view record, std::vector<double>& values) {
    thread_local std::vector<std::string_view> tokens;
    split_tokens(record, tokens);
    values.resize(tokens.size());
    for (size_t i = 0; i < tokens.size(); ++i)
        if (!parse_number(tokens[i], values[i]))
            return printable_quote(tokens[i]) + " is not a number";
    return std::nullopt;
}

std::optional<std::string> values_outside(std::span<const double> values, const NumberRange& range) {
    for (size_t i = 0; i < values.size(); ++i)
        if (auto e = range_error("value " + std::to_string(i + 1), values[i], range)) return e;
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

std::vector<std::string> argument_records(const std::vector<std::string>& args) {
    const auto has_blank = [](const std::string& a) { return a.find_first_of(" \t") != std::string::npos; };
    if (args.size() > 1 && std::all_of(args.begin(), args.end(), has_blank)) return args;
    if (args.empty()) return {};
    return {join_args(args)};
}

bool split_key_value(std::string_view token, std::string_view& key, std::string_view& value) {
    auto eq = token.find('=');
    if (eq == std::string_view::npos || eq == 0) return false;
    key = token.substr(0, eq);
    value = token.substr(eq + 1);
    return true;
}

bool same_name(std::string_view given, std::string_view canonical) {
    if (given.size() != canonical.size()) return false;
    for (size_t i = 0; i < given.size(); ++i) {
        char c = static_cast<char>(std::tolower(static_cast<unsigned char>(given[i])));
        if (c == ' ' || c == '-') c = '_';
        if (c != canonical[i]) return false;
    }
    return true;
}

}  // namespace arm::records
