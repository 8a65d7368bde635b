#include "hand_file.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>

#include "arm/base/number_range.hpp"
#include "arm/records/record_ranges.hpp"
#include "records.hpp"

namespace armsim {

namespace {

// From the bus's start: a million seconds (11 days) bounds a teaching session by far [s].
constexpr arm::NumberRange kHandTimeS{0, 1e6, "s"};
// Dynamixel ids: 0 to 252 on Protocol 2.0, 0 to 253 on 1.0 (254 broadcasts).
constexpr arm::NumberRange kHandId{0, 253, ""};

std::optional<std::string> check_point(const std::vector<double>& v) {
    if (v.size() != 3) return fmt::format("{} numbers (expected 3: t_s id deg)", v.size());
    if (auto bad = arm::range_error("t_s", v[0], kHandTimeS)) return bad;
    if (auto bad = arm::range_error("id", v[1], kHandId)) return bad;
    if (v[1] != std::floor(v[1])) return fmt::format("id: {} is no whole number", v[1]);
    return arm::range_error("deg", v[2], arm::records::kAngleDeg);
}

}  // namespace

bool read_hand_file(const std::string& path, std::vector<arm::sim::HandMove>& moves, std::string& error) {
    std::ifstream in(path);
    if (!in) {
        error = std::strerror(errno);
        return false;
    }
    std::string line;
    long n = 0;
    std::vector<double> v;
    while (std::getline(in, line)) {
        ++n;
        const std::string_view rec = armcli::strip_comment(line);
        if (rec.empty()) continue;
        std::optional<std::string> bad = armcli::parse_numbers(rec, v);
        if (bad) *bad += " (expected 't_s id deg')";
        else bad = check_point(v);
        if (bad) {
            error = fmt::format("line {}: {}", n, arm::printable_text(*bad));
            return false;
        }
        moves.push_back({static_cast<arm::Nanos>(std::llround(v[0] * 1e9)), static_cast<int>(v[1]), v[2], n});
    }
    if (in.bad()) {
        error = "read error";
        return false;
    }
    return true;
}

}  // namespace armsim
