#include "joint_sample.hpp"

#include "arm/base/units.hpp"

namespace armcli {

void append_joint_sample(fmt::memory_buffer& b, const FormatOptions& format, const std::optional<arm::Model>& model,
                         const std::vector<double>& q, arm::Nanos t) {
    const auto value = [&](size_t j) {
        return model ? joint_value_out(*model, static_cast<int>(j), q[j], format.rad)
                     : (format.rad ? q[j] : arm::rad_to_deg(q[j]));
    };
    const double t_ms = static_cast<double>(t / 1000) / 1e3;
    if (format.json) {
        fmt::format_to(std::back_inserter(b), "{{\"t_ms\":{:.3f},\"q\":[", t_ms);
        for (size_t j = 0; j < q.size(); ++j) {
            if (j) b.push_back(',');
            append_number(b, value(j), format.precision);
        }
        fmt::format_to(std::back_inserter(b), "]}}\n");
        return;
    }
    for (size_t j = 0; j < q.size(); ++j) {
        append_number(b, value(j), format.precision);
        b.push_back(' ');
    }
    fmt::format_to(std::back_inserter(b), "t={:.3f}\n", t_ms);
}

}  // namespace armcli
