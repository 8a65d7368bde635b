// Text inside XML attributes and elements: the five characters XML reserves, escaped. For every
// XML the library writes: URDF (urdf_write.cpp, ros2_control.cpp) and SVG (plot).
#pragma once

#include <string>
#include <string_view>

namespace arm {

inline std::string xml_escaped(std::string_view text) {
    std::string out;
    for (char c : text) {
        switch (c) {
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '&': out += "&amp;"; break;
            case '"': out += "&quot;"; break;
            case '\'': out += "&apos;"; break;
            default: out += c;
        }
    }
    return out;
}

}  // namespace arm
