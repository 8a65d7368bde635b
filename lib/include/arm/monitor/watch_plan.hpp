// What is watched of one servo: for each quantity of the view (position, velocity, current or
// load, voltage, temperature, moving, hardware error), the register of the servo's registry
// model that holds it, and the one span of addresses a single READ covers them with.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "arm/registry/servo_model.hpp"

namespace arm::monitor {

//! One quantity of the view: the registry's register names that hold it, the first a model has
//! being the one read (Protocol 2.0 and 1.0 name some differently: present_velocity on the X
//! series, present_speed on the AX/RX/MX 1.0).
struct Quantity {
    std::string_view name;    //!< key in plain lines, CSV and JSON
    std::string_view header;  //!< column title in the table
    std::array<std::string_view, 2> registers;
    int decimals = 0;  //!< digits after the point in the views: the registers' resolution or finer
};

inline constexpr std::array<Quantity, 8> kQuantities = {{
    // 0.088 deg a tick (X series), 0.229 rpm a unit, 2.69 mA, 0.1 %, 0.1 V, 1 degC.
    {"position", "POS", {"present_position", ""}, 2},
    {"velocity", "VEL", {"present_velocity", "present_speed"}, 2},
    {"current", "CUR", {"present_current", ""}, 1},
    {"load", "LOAD", {"present_load", ""}, 1},
    {"voltage", "VOLT", {"present_input_voltage", "present_voltage"}, 1},
    {"temperature", "TEMP", {"present_temperature", ""}, 0},
    {"moving", "MOV", {"moving", ""}, 0},
    {"hardware_error", "HWERR", {"hardware_error_status", ""}, 0},
}};
inline constexpr size_t kQuantityCount = kQuantities.size();

//! Index of the quantity called `name` in kQuantities (a compile-time lookup for the view).
constexpr size_t quantity_index(std::string_view name) {
    for (size_t i = 0; i < kQuantityCount; ++i)
        if (kQuantities[i].name == name) return i;
    return kQuantityCount;
}

struct WatchPlan {
    int id = 0;
    const registry::ServoModel* model = nullptr;
    //! The register of each quantity, nullptr where the model has none.
    std::array<const registry::Register*, kQuantityCount> registers{};
    std::uint16_t first_address = 0;  //!< the READ's start
    std::uint16_t length = 0;         //!< its length [bytes]; 0 when the model has none of them
};

//! The plan for servo `id` of `model`: its registers of kQuantities and the span that covers
//! them (lowest address to the end of the highest register).
WatchPlan plan_watch(const registry::ServoModel& model, int id);

}  // namespace arm::monitor
