#include "arm/records/time_field.hpp"

#include "arm/base/number_range.hpp"
#include "arm/records/record_ranges.hpp"
#include "arm/records/tokens.hpp"

namespace arm::records {

TimeField split_time_field(std::string_view line) {
    TimeField f;
    std::string_view s = strip_comment(line);
    while (!s.empty() && is_separator(s.back())) s.remove_suffix(1);
    size_t start = s.size();
    while (start > 0 && !is_separator(s[start - 1])) --start;
    const std::string_view last = s.substr(start);
    f.rest = s;
    if (!last.starts_with("t=")) return f;
    f.rest = s.substr(0, start);
    while (!f.rest.empty() && is_separator(f.rest.back())) f.rest.remove_suffix(1);
    double t = 0;
    if (auto e = parse_in_range("t", last.substr(2), kTimeMs, t)) {
        f.error = *e;
        return f;
    }
    f.t_ms = t;
    return f;
}

std::string time_field(double t_ms) {
    return "t=" + shortest_text(t_ms);
}

}  // namespace arm::records
