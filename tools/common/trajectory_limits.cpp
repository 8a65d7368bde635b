#include "trajectory_limits.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "arm/base/units.hpp"

namespace armcli {

namespace {

// The limit a joint keeps [rad/s or rad/s²]: the model's (0: none given) lowered to the option's
// (in degrees), or the option's.
std::optional<double> kept(double model_value, std::optional<double> option_deg) {
    const std::optional<double> option = option_deg ? std::optional(arm::deg_to_rad(*option_deg)) : std::nullopt;
    if (model_value > 0) return option ? std::min(model_value, *option) : model_value;
    return option;
}

}  // namespace

std::optional<arm::JointLimits> trajectory_limits(const arm::Model& model, std::optional<double> max_speed_deg_s,
                                                  std::optional<double> max_accel_deg_s2, std::string& error) {
    arm::JointLimits limits = arm::model_limits(model);
    for (int j = 0; j < limits.max_speed.size(); ++j) {
        const std::optional<double> speed = kept(limits.max_speed[j], max_speed_deg_s);
        const std::optional<double> accel = kept(limits.max_accel[j], max_accel_deg_s2);
        if (!speed || !accel) {
            // Model files require both limits, so a limit of 0 comes from a URDF.
            error = !speed ? fmt::format("model {} gives joint {} ({}) no speed limit (its URDF velocity is 0): "
                                         "give --max-speed DEG_PER_S",
                                         model.name, j + 1, model.joints[static_cast<size_t>(j)].name)
                           : fmt::format("model {} gives joint {} ({}) no acceleration limit (a URDF has none): "
                                         "give --max-accel DEG_PER_S2",
                                         model.name, j + 1, model.joints[static_cast<size_t>(j)].name);
            return std::nullopt;
        }
        limits.max_speed[j] = *speed;
        limits.max_accel[j] = *accel;
    }
    return limits;
}

}  // namespace armcli
