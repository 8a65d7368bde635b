#include "plot/svg_text.hpp"

#include <iterator>

#include "arm/base/xml_text.hpp"

namespace arm::plot_detail {

std::string esc(const std::string& s) { return xml_escaped(s); }

void write_svg_start(fmt::memory_buffer& o, double width, double height, double title_x,
                     const std::string& title) {
    auto it = std::back_inserter(o);
    fmt::format_to(it,
                   "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                   "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" "
                   "font-family=\"DejaVu Sans, Arial, sans-serif\" font-size=\"12\">\n"
                   "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
                   width, height);
    fmt::format_to(it, "<text x=\"{}\" y=\"28\" font-size=\"16\" font-weight=\"bold\">{}</text>\n", title_x,
                   esc(title));
}

std::string points_attr(const std::vector<Eigen::Vector2d>& pts) {
    std::string s;
    for (auto& p : pts) s += fmt::format("{}{:.3f},{:.3f}", s.empty() ? "" : " ", p.x(), p.y());
    return s;
}

}  // namespace arm::plot_detail
