#include "plot/view.hpp"

#include <algorithm>
#include <cmath>
#include <variant>

namespace arm::plot_detail {

namespace {

// Convex hull (monotone chain) of projected box corners: a box seen along any axis.
std::vector<Eigen::Vector2d> hull(std::vector<Eigen::Vector2d> p) {
    std::sort(p.begin(), p.end(), [](auto& a, auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
    auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
        return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
    };
    std::vector<Eigen::Vector2d> h(2 * p.size());
    size_t k = 0;
    for (size_t i = 0; i < p.size(); ++i) {
        while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
        h[k++] = p[i];
    }
    for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
        while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
        h[k++] = p[i - 1];
    }
    h.resize(k > 1 ? k - 1 : k);
    return h;
}

// The part of the panel square on the solid side of a half-plane n·(q - q0) >= 0 (2D, px):
// Sutherland-Hodgman clipping of the square by one edge.
std::vector<Eigen::Vector2d> clip_square(const View& v, const Eigen::Vector2d& q0, const Eigen::Vector2d& n) {
    std::vector<Eigen::Vector2d> sq = {{v.x0, v.y0}, {v.x0 + v.size, v.y0}, {v.x0 + v.size, v.y0 + v.size}, {v.x0, v.y0 + v.size}};
    std::vector<Eigen::Vector2d> out;
    for (size_t i = 0; i < sq.size(); ++i) {
        const Eigen::Vector2d& a = sq[i];
        const Eigen::Vector2d& b = sq[(i + 1) % sq.size()];
        double da = n.dot(a - q0), db = n.dot(b - q0);
        if (da >= 0) out.push_back(a);
        if ((da >= 0) != (db >= 0)) out.push_back(a + (b - a) * (da / (da - db)));
    }
    return out;
}

}  // namespace

std::vector<View> pose_views(const PoseScene& sc, double panel, double margin, double top, double half) {
    const Eigen::Vector3d lateral = sc.lateral.normalized(), forward = sc.forward.normalized(),
                          up = sc.up.normalized();
    std::vector<View> views = {
        {"front", "front view (facing the robot)", "robot's left", "up", lateral, up},
        {"side", "side view (from the robot's right)", "forward", "up", forward, up},
        {"top", "top view (from above)", "robot's right", "forward", -lateral, forward},
    };
    for (size_t i = 0; i < views.size(); ++i) {
        View& v = views[i];
        v.x0 = margin + static_cast<double>(i) * (panel + margin);
        v.y0 = top;
        v.size = panel;
        v.scale = panel / (2 * half);
        v.cx = v.x0 + panel / 2;
        v.cy = v.y0 + panel / 2;
    }
    return views;
}

std::vector<Eigen::Vector2d> obstacle_outline(const View& v, const Obstacle& ob) {
    if (auto* b = std::get_if<Box>(&ob.shape)) {
        std::vector<Eigen::Vector2d> corners;
        for (int c = 0; c < 8; ++c)
            corners.push_back(v.px({c & 1 ? b->max.x() : b->min.x(), c & 2 ? b->max.y() : b->min.y(),
                                    c & 4 ? b->max.z() : b->min.z()}));
        return hull(corners);
    }
    const HalfSpace& h = std::get<HalfSpace>(ob.shape);
    const Eigen::Vector3d depth = v.u.cross(v.v);
    // A plane seen edge-on is a line with its solid side shaded.
    if (std::abs(h.normal.dot(depth)) > 1e-6) return {};
    Eigen::Vector2d q0 = v.px(h.point);
    Eigen::Vector2d n(h.normal.dot(v.u), -h.normal.dot(v.v));
    return clip_square(v, q0, n);
}

double tick_step(double span_mm) {
    const double raw = span_mm / kMaxTickIntervals;
    const double decade = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 5.0})
        if (m * decade >= raw) return m * decade;
    return 10 * decade;
}

std::vector<double> tick_values(double lo, double hi, double step) {
    std::vector<double> t;
    // Integer multiples, so 0 is exactly 0 and no step accumulates rounding.
    for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; ++k) t.push_back(k * step);
    return t;
}

}  // namespace arm::plot_detail
