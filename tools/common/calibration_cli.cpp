#include "calibration_cli.hpp"

#include <fmt/format.h>

namespace armcli {

std::optional<arm::Calibration> load_calibration(std::string_view tool, const std::string& path,
                                                 const arm::Model& model) {
    if (path.empty()) {
        if (auto c = arm::builtin_calibration(model.name)) return c;
        std::string names;
        for (auto& n : arm::builtin_calibration_names()) names += (names.empty() ? "" : ", ") + n;
        fmt::print(stderr,
                   "{}: no built-in calibration for the model '{}' (there are defaults for {}): "
                   "give one with --calib FILE (arm-calib makes one)\n",
                   tool, model.name, names);
        return std::nullopt;
    }
    try {
        return arm::load_calibration_file(path);
    } catch (const arm::CalibrationError& e) {
        fmt::print(stderr, "{}: {}\n", tool, e.what());
        return std::nullopt;
    }
}

}  // namespace armcli
