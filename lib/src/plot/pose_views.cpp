// The pose views: each panel's frame, grid, coordinate ticks, obstacles, arms and target, and
// the legend of what was drawn.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <set>

#include "arm/plot/svg_plot.hpp"
#include "plot/svg_text.hpp"
#include "plot/view.hpp"

namespace arm {

using plot_detail::esc;
using plot_detail::View;

namespace {

// Each arm's colours, by its place in the scene: the last pose solid, earlier ones faint.
struct ArmStyle {
    const char* solid;
    const char* faint;
};
constexpr ArmStyle kArmStyle[] = {{"#1f3b73", "#5a7bbf"}, {"#8c3a00", "#e0894a"}};
const ArmStyle& arm_style(size_t arm) { return kArmStyle[arm % std::size(kArmStyle)]; }

// The series an arm's poses make: its last pose and, when there are more, its earlier ones.
std::string arm_series(const SceneArm& a, bool last) {
    return (a.name.empty() ? "" : a.name + "-") + (last ? "arm-last" : "arm-earlier");
}

// What the legend says of a series: the arm's poses (named by side when there are two arms),
// the obstacles, the target.
struct LegendEntry {
    std::string series, text;
    enum class Swatch { line, faint_line, box, ring } swatch;
    size_t arm = 0;
};

std::string axis_attr(const Eigen::Vector3d& v) { return fmt::format("{:.9g},{:.9g},{:.9g}", v.x(), v.y(), v.z()); }

// Grid every 100 mm through the scene origin.
void write_grid(fmt::memory_buffer& o, const View& v, double half) {
    auto it = std::back_inserter(o);
    for (int k = -static_cast<int>(half / 100); k <= static_cast<int>(half / 100); ++k) {
        double gx = v.cx + v.scale * 100 * k, gy = v.cy - v.scale * 100 * k;
        const char* colour = k == 0 ? "#bbb" : "#e6e6e6";
        fmt::format_to(it, "<line class=\"grid\" x1=\"{0:.2f}\" y1=\"{1}\" x2=\"{0:.2f}\" y2=\"{2}\" stroke=\"{3}\"/>\n", gx,
                       v.y0, v.y0 + v.size, colour);
        fmt::format_to(it, "<line class=\"grid\" x1=\"{1}\" y1=\"{0:.2f}\" x2=\"{2}\" y2=\"{0:.2f}\" stroke=\"{3}\"/>\n", gy,
                       v.x0, v.x0 + v.size, colour);
    }
}

// Coordinate ticks in mm: the u axis's under the panel, the v axis's left of it, each a short
// mark and its value.
void write_ticks(fmt::memory_buffer& o, const View& v, double half) {
    auto it = std::back_inserter(o);
    const std::vector<double> ticks = plot_detail::tick_values(-half, half, plot_detail::tick_step(2 * half));
    const double bottom = v.y0 + v.size;
    fmt::format_to(it, "<g class=\"ticks\" data-axis=\"u\" font-size=\"10\" text-anchor=\"middle\">");
    for (double t : ticks) {
        const double x = v.cx + v.scale * t;
        fmt::format_to(it, "<line class=\"tick\" x1=\"{0:.3f}\" y1=\"{1}\" x2=\"{0:.3f}\" y2=\"{2}\" stroke=\"#444\"/>"
                           "<text class=\"tick-label\" x=\"{0:.3f}\" y=\"{3}\">{4:g}</text>",
                       x, bottom, bottom + 4, bottom + 14, t);
    }
    fmt::format_to(it, "</g>\n<g class=\"ticks\" data-axis=\"v\" font-size=\"10\" text-anchor=\"end\">");
    for (double t : ticks) {
        const double y = v.cy - v.scale * t;
        fmt::format_to(it, "<line class=\"tick\" x1=\"{0}\" y1=\"{1:.3f}\" x2=\"{2}\" y2=\"{1:.3f}\" stroke=\"#444\"/>"
                           "<text class=\"tick-label\" x=\"{3}\" y=\"{1:.3f}\" dy=\"3.5\">{4:g}</text>",
                       v.x0 - 4, y, v.x0, v.x0 - 6, t);
    }
    fmt::format_to(it, "</g>\n");
}

void write_obstacles(fmt::memory_buffer& o, const View& v, const std::vector<Obstacle>& obstacles,
                     std::set<std::string>& drawn) {
    auto it = std::back_inserter(o);
    for (const Obstacle& ob : obstacles) {
        const std::vector<Eigen::Vector2d> poly = plot_detail::obstacle_outline(v, ob);
        if (poly.size() < 3) continue;
        fmt::format_to(it,
                       "<polygon class=\"obstacle\" data-series=\"obstacles\" data-name=\"{}\" points=\"{}\" "
                       "fill=\"#c9a66b\" fill-opacity=\"0.45\" stroke=\"#8a6d3b\"/>\n",
                       esc(ob.name), plot_detail::points_attr(poly));
        drawn.insert("obstacles");
        Eigen::Vector2d c = Eigen::Vector2d::Zero();
        for (auto& p : poly) c += p;
        c /= static_cast<double>(poly.size());
        fmt::format_to(it, "<text x=\"{:.1f}\" y=\"{:.1f}\" fill=\"#6b5326\" text-anchor=\"middle\">{}</text>\n", c.x(),
                       c.y(), esc(ob.name));
    }
}

// One arm's poses, each through its distinct frame origins placed by the arm's base: earlier
// ones faint, the last solid with its joints marked.
void write_arm(fmt::memory_buffer& o, const View& v, const SceneArm& a, size_t index, std::set<std::string>& drawn) {
    auto it = std::back_inserter(o);
    const ArmStyle& style = arm_style(index);
    for (size_t k = 0; k < a.poses.size(); ++k) {
        const bool last = k + 1 == a.poses.size();
        std::vector<Eigen::Vector2d> pts;
        Eigen::Vector3d prev(1e300, 0, 0);
        for (const Eigen::Vector3d& p : frame_origins(*a.model, a.poses[k])) {
            if ((p - prev).norm() < 1e-9) continue;
            pts.push_back(v.px(a.base * p));
            prev = p;
        }
        const std::string series = arm_series(a, last);
        drawn.insert(series);
        fmt::format_to(it,
                       "<polyline class=\"arm\" data-arm=\"{}\" data-pose=\"{}\" data-series=\"{}\" points=\"{}\" "
                       "fill=\"none\" stroke=\"{}\" stroke-width=\"{}\" stroke-opacity=\"{}\" stroke-linecap=\"round\" "
                       "stroke-linejoin=\"round\"/>\n",
                       esc(a.name), k, esc(series), plot_detail::points_attr(pts), last ? style.solid : style.faint,
                       last ? 6 : 3, last ? 1.0 : 0.35);
        if (last)
            for (size_t i = 0; i < pts.size(); ++i)
                fmt::format_to(it, "<circle cx=\"{:.3f}\" cy=\"{:.3f}\" r=\"{}\" fill=\"{}\" stroke=\"{}\"/>\n",
                               pts[i].x(), pts[i].y(), i == 0 ? 7 : 4.5, i + 1 == pts.size() ? "#ffcc33" : "white",
                               style.solid);
    }
}

void write_target(fmt::memory_buffer& o, const View& v, const Eigen::Vector3d& target, std::set<std::string>& drawn) {
    Eigen::Vector2d t = v.px(target);
    drawn.insert("target");
    fmt::format_to(std::back_inserter(o),
                   "<g class=\"target\" data-series=\"target\" data-x=\"{:.3f}\" data-y=\"{:.3f}\" stroke=\"#d62728\" "
                   "stroke-width=\"2.5\"><line x1=\"{:.3f}\" y1=\"{:.3f}\" x2=\"{:.3f}\" y2=\"{:.3f}\"/>"
                   "<line x1=\"{:.3f}\" y1=\"{:.3f}\" x2=\"{:.3f}\" y2=\"{:.3f}\"/>"
                   "<circle cx=\"{:.3f}\" cy=\"{:.3f}\" r=\"9\" fill=\"none\"/></g>\n",
                   t.x(), t.y(), t.x(), t.y(), t.x() - 12, t.y(), t.x() + 12, t.y(), t.x(), t.y() - 12, t.x(), t.y() + 12,
                   t.x(), t.y());
}

// One panel: its frame, then (clipped to it) grid, obstacles, arms and target, then its ticks,
// axis labels and a 100 mm scale bar. The series it draws go into `drawn`.
void write_view(fmt::memory_buffer& o, const View& v, const PoseScene& sc, double half, std::set<std::string>& drawn) {
    auto it = std::back_inserter(o);
    fmt::format_to(it,
                   "<g class=\"view\" id=\"{}\" data-axis-u=\"{}\" data-axis-v=\"{}\" data-scale=\"{:.9g}\" "
                   "data-cx=\"{:.9g}\" data-cy=\"{:.9g}\">\n",
                   v.id, axis_attr(v.u), axis_attr(v.v), v.scale, v.cx, v.cy);
    fmt::format_to(it, "<text x=\"{}\" y=\"{}\" font-weight=\"bold\">{}</text>\n", v.x0, v.y0 - 8, esc(v.title));
    fmt::format_to(it, "<clipPath id=\"clip-{}\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/></clipPath>\n",
                   v.id, v.x0, v.y0, v.size, v.size);
    fmt::format_to(it, "<rect class=\"panel\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"#fafafa\" stroke=\"#888\"/>\n",
                   v.x0, v.y0, v.size, v.size);
    fmt::format_to(it, "<g clip-path=\"url(#clip-{})\">\n", v.id);
    write_grid(o, v, half);
    write_obstacles(o, v, sc.obstacles, drawn);
    for (size_t a = 0; a < sc.arms.size(); ++a) write_arm(o, v, sc.arms[a], a, drawn);
    if (sc.target) write_target(o, v, *sc.target, drawn);
    fmt::format_to(it, "</g>\n");
    write_ticks(o, v, half);
    fmt::format_to(it, "<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{} (mm) →</text>\n", v.x0 + v.size,
                   v.y0 + v.size + 30, v.u_label);
    fmt::format_to(it, "<text x=\"{}\" y=\"{}\" text-anchor=\"start\">↑ {} (mm)</text>\n", v.x0 + 4, v.y0 + 14, v.v_label);
    fmt::format_to(it,
                   "<line x1=\"{0}\" y1=\"{1}\" x2=\"{2:.2f}\" y2=\"{1}\" stroke=\"black\" stroke-width=\"2\"/>"
                   "<text x=\"{0}\" y=\"{3}\">100 mm (grid)</text>\n",
                   v.x0, v.y0 + v.size + 30, v.x0 + 100 * v.scale, v.y0 + v.size + 44);
    fmt::format_to(it, "</g>\n");
}

// The legend's entries: one per series drawn, in a fixed order (arms, obstacles, target).
std::vector<LegendEntry> legend_entries(const PoseScene& sc, const std::set<std::string>& drawn) {
    std::vector<LegendEntry> e;
    for (size_t a = 0; a < sc.arms.size(); ++a) {
        const SceneArm& arm = sc.arms[a];
        const std::string who = arm.name.empty() ? "" : arm.name + " arm (" + arm.model->name + "): ";
        if (drawn.count(arm_series(arm, true)))
            e.push_back({arm_series(arm, true), who + "last pose", LegendEntry::Swatch::line, a});
        if (drawn.count(arm_series(arm, false)))
            e.push_back({arm_series(arm, false), fmt::format("{}earlier poses ({})", who, arm.poses.size() - 1),
                         LegendEntry::Swatch::faint_line, a});
    }
    if (drawn.count("obstacles")) e.push_back({"obstacles", "obstacles", LegendEntry::Swatch::box});
    if (drawn.count("target")) e.push_back({"target", "target", LegendEntry::Swatch::ring});
    return e;
}

// The legend from (x0, ly) [px]: entries left to right, a new row when one would pass x_max.
// Text is taken as 7 px a character (12 px DejaVu Sans averages under that). Returns the rows.
int write_legend(fmt::memory_buffer& o, const std::vector<LegendEntry>& entries, double x0, double ly, double x_max) {
    auto it = std::back_inserter(o);
    double x = x0, y = ly;
    int rows = 1;
    fmt::format_to(it, "<g class=\"legend\">\n");
    for (const LegendEntry& e : entries) {
        const double w = 36 + 7.0 * static_cast<double>(e.text.size()) + 24;
        if (x > x0 && x + w > x_max) {
            x = x0;
            y += 20;
            ++rows;
        }
        const ArmStyle& s = arm_style(e.arm);
        fmt::format_to(it, "<g class=\"legend-entry\" data-series=\"{}\">", esc(e.series));
        switch (e.swatch) {
            case LegendEntry::Swatch::line:
            case LegendEntry::Swatch::faint_line: {
                const bool faint = e.swatch == LegendEntry::Swatch::faint_line;
                fmt::format_to(it, "<line x1=\"{0}\" y1=\"{1}\" x2=\"{2}\" y2=\"{1}\" stroke=\"{3}\" stroke-width=\"{4}\" stroke-opacity=\"{5}\"/>",
                               x, y, x + 30, faint ? s.faint : s.solid, faint ? 3 : 6, faint ? 0.35 : 1.0);
                break;
            }
            case LegendEntry::Swatch::box:
                fmt::format_to(it, "<rect x=\"{}\" y=\"{}\" width=\"24\" height=\"12\" fill=\"#c9a66b\" fill-opacity=\"0.45\" stroke=\"#8a6d3b\"/>",
                               x + 3, y - 6);
                break;
            case LegendEntry::Swatch::ring:
                fmt::format_to(it, "<circle cx=\"{}\" cy=\"{}\" r=\"7\" fill=\"none\" stroke=\"#d62728\" stroke-width=\"2.5\"/>",
                               x + 15, y);
                break;
        }
        fmt::format_to(it, "<text x=\"{}\" y=\"{}\">{}</text></g>\n", x + 36, y + 4, esc(e.text));
        x += w;
    }
    fmt::format_to(it, "</g>\n");
    return rows;
}

// mm shown either side of the scene origin: every arm's reach around its base, with room.
double view_half_mm(const PoseScene& sc) {
    double half = 0;
    for (const SceneArm& a : sc.arms) {
        double reach = 0;
        for (const Joint& j : a.model->joints) reach += std::abs(j.dh.d) + std::abs(j.dh.a);
        half = std::max(half, a.base.translation().norm() + reach);
    }
    return half * 1.1 + 20;
}

}  // namespace

Eigen::Isometry3d base_in_frame_of(const Calibration& frame, const Calibration& arm) {
    return frame.camera_to_base * arm.camera_to_base.inverse();
}

std::vector<JointVector> evenly_chosen(const std::vector<JointVector>& poses, size_t keep) {
    const size_t n = poses.size();
    if (n <= keep) return poses;
    if (keep <= 1) return {poses.back()};
    std::vector<JointVector> out;
    for (size_t k = 0; k < keep; ++k) out.push_back(poses[k * (n - 1) / (keep - 1)]);
    return out;
}

std::string pose_views_svg(const PoseScene& sc) {
    const double panel = 380, margin = 40, top = 60;  // [px]
    const double width = 3 * panel + 4 * margin, legend_y = top + panel + 70;
    const double half = view_half_mm(sc);
    fmt::memory_buffer views;
    std::set<std::string> drawn;
    for (const View& v : plot_detail::pose_views(sc, panel, margin, top, half)) write_view(views, v, sc, half, drawn);
    fmt::memory_buffer legend;
    const int rows = write_legend(legend, legend_entries(sc, drawn), margin, legend_y, width - margin);
    fmt::memory_buffer o;
    std::string title = sc.title;
    if (title.empty())
        for (const SceneArm& a : sc.arms) title += (title.empty() ? "" : " + ") + a.model->name;
    plot_detail::write_svg_start(o, width, legend_y + 20 * rows, margin, title);
    o.append(views);
    o.append(legend);
    fmt::format_to(std::back_inserter(o), "</svg>\n");
    return fmt::to_string(o);
}

}  // namespace arm
