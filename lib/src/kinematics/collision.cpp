#include "arm/kinematics/collision.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace arm {

namespace {

double point_box_distance(const Eigen::Vector3d& p, const Box& box) {
    // Per axis, how far p lies outside the slab [min, max]; zero inside.
    Eigen::Vector3d d = (box.min - p).cwiseMax(p - box.max).cwiseMax(0.0);
    return d.norm();
}

double segment_box_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Box& box) {
    // The distance to a convex set is a convex function of the point, and the segment is an
    // affine image of [0, 1], so f(t) = dist(a + t(b-a), box) is convex: golden-section search
    // converges to the minimum. 60 steps shrink the interval by 0.618^60 ≈ 3e-13 of the length.
    auto f = [&](double t) { return point_box_distance(a + t * (b - a), box); };
    const double g = (std::sqrt(5.0) - 1.0) / 2.0;
    double lo = 0, hi = 1;
    double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
    double f1 = f(x1), f2 = f(x2);
    for (int i = 0; i < 60 && f1 + f2 > 0; ++i) {
        if (f1 <= f2) {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - g * (hi - lo);
            f1 = f(x1);
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + g * (hi - lo);
            f2 = f(x2);
        }
    }
    return std::min({f(0.0), f(1.0), f1, f2});
}

}  // namespace

double segment_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Obstacle& obstacle) {
    if (auto* h = std::get_if<HalfSpace>(&obstacle.shape)) {
        // Signed distance to the boundary plane is affine along the segment: its minimum over
        // the segment is at an end.
        double da = -(a - h->point).dot(h->normal);
        double db = -(b - h->point).dot(h->normal);
        return std::min(da, db);
    }
    return segment_box_distance(a, b, std::get<Box>(obstacle.shape));
}

std::vector<LinkSegment> link_segments(const Model& model, const JointVector& q) {
    auto origins = frame_origins(model, q);
    std::vector<LinkSegment> links;
    int from = 0;
    for (int i = 1; i < static_cast<int>(origins.size()); ++i) {
        // Coincident origins (the spherical shoulder, the elbow's two frames) are no link.
        if ((origins[i] - origins[from]).norm() < 1e-9) {
            from = i;
            continue;
        }
        links.push_back({from, i, origins[from], origins[i]});
        from = i;
    }
    return links;
}

std::string link_name(const Model& model, const LinkSegment& link) {
    // The thesis arms' two links (Table 3.1: d3 the upper arm, d5 the forearm) by their names.
    if (has_thesis_structure(model) && link.to_frame == 3) return "upper arm";
    if (has_thesis_structure(model) && link.to_frame == kThesisJointCount) return "forearm";
    return fmt::format("link to frame {}", link.to_frame);
}

Clearance arm_clearance(const Model& model, const JointVector& q, const std::vector<Obstacle>& obstacles) {
    Clearance best;
    if (obstacles.empty()) return best;
    for (const LinkSegment& link : link_segments(model, q)) {
        for (size_t k = 0; k < obstacles.size(); ++k) {
            double d = segment_distance(link.a, link.b, obstacles[k]);
            if (d < best.distance) {
                best.distance = d;
                best.link_to_frame = link.to_frame;
                best.obstacle = static_cast<int>(k);
                best.link = link_name(model, link);
            }
        }
    }
    return best;
}

}  // namespace arm
