// The joint plot: joint angles against time, one line per joint, the model's limits dashed.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>

#include "arm/plot/svg_plot.hpp"
#include "plot/svg_text.hpp"

namespace arm {

using plot_detail::esc;
using plot_detail::write_svg_start;

namespace {

// Joint colours (colour-blind safe, Okabe-Ito): the palette's eight, one per joint of a model.
const char* kJointColour[kMaxJoints] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                        "#E69F00", "#56B4E9", "#F0E442", "#000000"};

// The joints drawn: the model's, else the samples' (all of one size), at most kMaxJoints.
int series_joints(const JointSeries& s) {
    const int n = s.model ? joint_count(*s.model) : s.q.empty() ? 0 : static_cast<int>(s.q.front().size());
    int joints = std::min(n, kMaxJoints);
    for (const JointVector& q : s.q) joints = std::min(joints, static_cast<int>(q.size()));
    return joints;
}

}  // namespace

std::string joint_series_svg(const JointSeries& s) {
    const double width = 960, height = 480, left = 70, right = 210, top = 50, bottom = 60;
    const double pw = width - left - right, ph = height - top - bottom;
    double t_max = s.t.empty() ? 1.0 : std::max(s.t.back(), 1e-3);
    double lo = 0, hi = 0;
    const int joints = series_joints(s);
    for (auto& q : s.q)
        for (int j = 0; j < joints; ++j) {
            lo = std::min(lo, rad_to_deg(q[j]));
            hi = std::max(hi, rad_to_deg(q[j]));
        }
    // Round the angle range out to 30° steps, at least ±30°.
    lo = std::floor(std::min(lo, -30.0) / 30.0) * 30.0;
    hi = std::ceil(std::max(hi, 30.0) / 30.0) * 30.0;
    const double sx = pw / t_max, sy = ph / (hi - lo), t0 = left, y0 = top + ph + lo * sy;
    fmt::memory_buffer o;
    auto it = std::back_inserter(o);
    write_svg_start(o, width, height, left, s.title.empty() ? "joint angles against time" : s.title);
    fmt::format_to(it, "<g class=\"plot\" data-t0=\"{:.9g}\" data-sx=\"{:.9g}\" data-y0=\"{:.9g}\" data-sy=\"{:.9g}\">\n", t0,
                   sx, y0, sy);
    fmt::format_to(it, "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"#fafafa\" stroke=\"#888\"/>\n", left, top,
                   pw, ph);
    for (double a = lo; a <= hi + 1e-9; a += 30) {
        double y = y0 - sy * a;
        fmt::format_to(it, "<line class=\"grid\" x1=\"{}\" y1=\"{:.2f}\" x2=\"{}\" y2=\"{:.2f}\" stroke=\"{}\"/>", left, y,
                       left + pw, y, a == 0 ? "#bbb" : "#e6e6e6");
        fmt::format_to(it, "<text x=\"{}\" y=\"{:.2f}\" text-anchor=\"end\">{:.0f}</text>\n", left - 6, y + 4, a);
    }
    const double steps[] = {0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50, 100, 200, 500, 1000};
    double dt = steps[0];
    for (double st : steps)
        if (t_max / st <= 12) {
            dt = st;
            break;
        }
    for (double t = 0; t <= t_max + 1e-9; t += dt) {
        double x = t0 + sx * t;
        fmt::format_to(it, "<line class=\"grid\" x1=\"{:.2f}\" y1=\"{}\" x2=\"{:.2f}\" y2=\"{}\" stroke=\"#e6e6e6\"/>", x, top,
                       x, top + ph);
        fmt::format_to(it, "<text x=\"{:.2f}\" y=\"{}\" text-anchor=\"middle\">{:g}</text>\n", x, top + ph + 16, t);
    }
    fmt::format_to(it, "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">time (s)</text>\n", left + pw / 2, top + ph + 40);
    fmt::format_to(it, "<text x=\"18\" y=\"{}\" transform=\"rotate(-90 18 {})\" text-anchor=\"middle\">joint angle (deg)</text>\n",
                   top + ph / 2, top + ph / 2);
    for (int j = 0; j < joints; ++j) {
        if (s.model) {
            const Joint& joint = s.model->joints[static_cast<size_t>(j)];
            for (double lim : {joint.min, joint.max}) {
                double a = rad_to_deg(lim);
                if (a < lo || a > hi) continue;
                fmt::format_to(it, "<line class=\"limit\" x1=\"{}\" y1=\"{:.2f}\" x2=\"{}\" y2=\"{:.2f}\" stroke=\"{}\" stroke-dasharray=\"6 4\" stroke-opacity=\"0.6\"/>\n",
                               left, y0 - sy * a, left + pw, y0 - sy * a, kJointColour[j]);
            }
        }
        std::string pts;
        for (size_t i = 0; i < s.q.size() && i < s.t.size(); ++i)
            pts += fmt::format("{}{:.3f},{:.3f}", pts.empty() ? "" : " ", t0 + sx * s.t[i], y0 - sy * rad_to_deg(s.q[i][j]));
        fmt::format_to(it, "<polyline class=\"joint\" data-joint=\"{}\" points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2.2\"/>\n",
                       j + 1, pts, kJointColour[j]);
        double ly = top + 14 + 22 * j;
        fmt::format_to(it, "<line x1=\"{0}\" y1=\"{1}\" x2=\"{2}\" y2=\"{1}\" stroke=\"{3}\" stroke-width=\"3\"/><text x=\"{4}\" y=\"{5}\">θ{6}{7}</text>\n",
                       left + pw + 14, ly, left + pw + 40, kJointColour[j], left + pw + 46, ly + 4, j + 1,
                       s.model ? " " + esc(s.model->joints[j].name) : "");
    }
    fmt::format_to(it, "</g>\n</svg>\n");
    return fmt::to_string(o);
}

}  // namespace arm
