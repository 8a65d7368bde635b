// The SVG text both pictures share: escaping, the document's opening, point lists.
#pragma once

#include <fmt/format.h>

#include <Eigen/Core>
#include <string>
#include <vector>

namespace arm::plot_detail {

//! Text made safe for SVG character data and attribute values.
std::string esc(const std::string& s);

//! The SVG document's opening, a white background and the title at (title_x, 28) [px].
void write_svg_start(fmt::memory_buffer& o, double width, double height, double title_x,
                     const std::string& title);

//! "x,y x,y ..." for a polyline's or polygon's points attribute [px, 3 decimals].
std::string points_attr(const std::vector<Eigen::Vector2d>& pts);

}  // namespace arm::plot_detail
