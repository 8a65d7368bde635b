#include "arm/records/error_limit.hpp"

#include "arm/base/number_range.hpp"

namespace arm::records {

std::optional<std::string> ErrorLimit::end_stream(std::string_view stream) {
    const long more = hidden();
    errors_ = 0;
    if (more == 0) return std::nullopt;
    return "... " + std::to_string(more) + (more == 1 ? " more error on " : " more errors on ") +
           printable_text(stream) + " not shown";
}

std::string line_error(long line, std::string_view message) {
    return "line " + std::to_string(line) + ": " + printable_text(message);
}

}  // namespace arm::records
