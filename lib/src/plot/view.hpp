// One panel of the pose views: how scene points map to pixels, which panels there are, how an
// obstacle looks in one, and where its coordinate ticks go.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "arm/plot/svg_plot.hpp"

namespace arm::plot_detail {

struct View {
    std::string id, title, u_label, v_label;
    Eigen::Vector3d u, v;  // unit axes in the scene frame
    double cx = 0, cy = 0, scale = 1;  // the scene origin [px] and px per mm
    double x0 = 0, y0 = 0, size = 0;   // panel rectangle [px]
    Eigen::Vector2d px(const Eigen::Vector3d& p) const { return {cx + scale * p.dot(u), cy - scale * p.dot(v)}; }
};

//! The three panels: front, side and top, each a true view (never a mirror image: a person
//! facing the robot sees its left on their right; seen from above with the front at the top,
//! the robot's right is on the right), side by side at `top` px, each `panel` px square showing
//! `half` mm either side of the scene origin.
std::vector<View> pose_views(const PoseScene& sc, double panel, double margin, double top, double half);

//! An obstacle's outline in a view [px]: a box's hull, or the panel's part on a plane's solid
//! side; empty when the view shows none (a plane facing the viewer would cover it all).
std::vector<Eigen::Vector2d> obstacle_outline(const View& v, const Obstacle& ob);

//! The spacing of coordinate ticks over a span [mm]: the smallest 1, 2 or 5 × 10^k that makes
//! at most kMaxTickIntervals intervals, so the labels (about 25 px wide) stay apart.
inline constexpr double kMaxTickIntervals = 10;
double tick_step(double span_mm);

//! The tick values in [lo, hi] [mm]: every multiple of `step` there, in increasing order.
std::vector<double> tick_values(double lo, double hi, double step);

}  // namespace arm::plot_detail
