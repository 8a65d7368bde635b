#include "arm/plot/svg_plot.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <regex>
#include <sstream>

#include "arm/model/calibration.hpp"

namespace arm {
namespace {

// The attribute `name` of the first element matching `tag_re` from `from` on.
std::string attr(const std::string& svg, size_t at, const std::string& name) {
    size_t end = svg.find('>', at);
    std::regex re(name + "=\"([^\"]*)\"");
    std::smatch m;
    std::string tag = svg.substr(at, end - at);
    if (std::regex_search(tag, m, re)) return m[1];
    return "";
}

Eigen::Vector3d vec3(const std::string& s) {
    Eigen::Vector3d v;
    std::sscanf(s.c_str(), "%lf,%lf,%lf", &v.x(), &v.y(), &v.z());
    return v;
}

// Reads each view's mapping back and checks every vertex of every arm polyline against FK.
TEST(SvgPlot, ArmPointsAreTheProjectedFrameOrigins) {
    const Model m = *builtin_model("dc-arm");
    const Calibration c = *builtin_calibration("dc-arm");
    PoseScene sc;
    JointVector a = JointVector::Zero(kThesisJointCount), b(kThesisJointCount);
    b << deg_to_rad(40), deg_to_rad(80), deg_to_rad(-110), deg_to_rad(-110), deg_to_rad(-30);
    sc.arms = {{&m, "", Eigen::Isometry3d::Identity(), {a, b}}};
    sc.obstacles = c.obstacles;
    sc.lateral = c.left();
    sc.forward = c.forward();
    sc.up = c.up();
    sc.target = Eigen::Vector3d(35.6, 421.8, -58.3);
    sc.title = "a < b & c";
    const std::string svg = pose_views_svg(sc);
    EXPECT_NE(svg.find("a &lt; b &amp; c"), std::string::npos);
    int views = 0;
    for (size_t at = svg.find("<g class=\"view\""); at != std::string::npos;
         at = svg.find("<g class=\"view\"", at + 1)) {
        ++views;
        const Eigen::Vector3d u = vec3(attr(svg, at, "data-axis-u")), v = vec3(attr(svg, at, "data-axis-v"));
        const double s = std::stod(attr(svg, at, "data-scale")), cx = std::stod(attr(svg, at, "data-cx")),
                     cy = std::stod(attr(svg, at, "data-cy"));
        EXPECT_NEAR(u.norm(), 1.0, 1e-9);
        EXPECT_NEAR(u.dot(v), 0.0, 1e-9);
        size_t next = svg.find("<g class=\"view\"", at + 1);
        int poses = 0;
        for (size_t p = svg.find("<polyline class=\"arm\"", at); p != std::string::npos && p < next;
             p = svg.find("<polyline class=\"arm\"", p + 1)) {
            const JointVector& q = sc.arms[0].poses[poses++];
            auto o = frame_origins(m, q);
            std::vector<Eigen::Vector3d> want = {o[0], o[3], o[5]};  // shoulder, elbow, tool
            std::istringstream pts(attr(svg, p, "points"));
            std::string xy;
            size_t k = 0;
            while (pts >> xy) {
                ASSERT_LT(k, want.size());
                double x, y;
                std::sscanf(xy.c_str(), "%lf,%lf", &x, &y);
                EXPECT_NEAR(x, cx + s * want[k].dot(u), 1e-3);
                EXPECT_NEAR(y, cy - s * want[k].dot(v), 1e-3);
                ++k;
            }
            EXPECT_EQ(k, want.size());
        }
        EXPECT_EQ(poses, 2);
    }
    EXPECT_EQ(views, 3);
    EXPECT_NE(svg.find("data-name=\"platform\""), std::string::npos);
    EXPECT_NE(svg.find("class=\"target\""), std::string::npos);
    EXPECT_EQ(svg.rfind("</svg>\n"), svg.size() - 7);
}

// Every value of `name` on the elements whose tag opens with `open`, in order.
std::vector<std::string> attrs(const std::string& svg, const std::string& open, const std::string& name) {
    std::vector<std::string> out;
    for (size_t p = svg.find(open); p != std::string::npos; p = svg.find(open, p + 1)) out.push_back(attr(svg, p, name));
    return out;
}

// A second arm is drawn from its own base: its first vertex is its base's projection, a point
// 53.8 mm to the robot's left of the first arm's (dc-arm-left's calibration against dc-arm's:
// translations -94.55 and -40.75 mm along camera x, which is base x in both).
TEST(SvgPlot, EachArmStartsAtItsOwnBase) {
    const Model r = *builtin_model("dc-arm"), l = *builtin_model("dc-arm-left");
    const Calibration rc = *builtin_calibration("dc-arm"), lc = *builtin_calibration("dc-arm-left");
    const Eigen::Isometry3d base = base_in_frame_of(rc, lc);
    EXPECT_NEAR((base.translation() - Eigen::Vector3d(53.8, 0, 0)).norm(), 0, 1e-9);
    EXPECT_NEAR((base.linear() - Eigen::Matrix3d::Identity()).norm(), 0, 1e-12);
    PoseScene sc;
    JointVector q(kThesisJointCount);
    q << deg_to_rad(-70), deg_to_rad(-127), 0, deg_to_rad(85), 0;
    sc.arms = {{&r, "right", Eigen::Isometry3d::Identity(), {q}}, {&l, "left", base, {-q}}};
    const std::string svg = pose_views_svg(sc);
    const size_t front = svg.find("<g class=\"view\" id=\"front\"");
    const double s = std::stod(attr(svg, front, "data-scale")), cx = std::stod(attr(svg, front, "data-cx"));
    const std::vector<std::string> pts = attrs(svg, "<polyline class=\"arm\"", "points");
    const std::vector<std::string> arm = attrs(svg, "<polyline class=\"arm\"", "data-arm");
    ASSERT_EQ(pts.size(), 6u);  // two arms in three views
    for (size_t i = 0; i < 2; ++i) {
        double x, y;
        std::sscanf(pts[i].c_str(), "%lf,%lf", &x, &y);
        // Front view: u = the robot's left = base x.
        EXPECT_NEAR(x, cx + s * (arm[i] == "left" ? 53.8 : 0.0), 1e-3) << arm[i];
    }
}

// The legend names what is drawn and nothing else: one pose, no obstacles, no target, one arm.
TEST(SvgPlot, LegendListsOnlyTheDrawnSeries) {
    const Model m = *builtin_model("dc-arm");
    PoseScene sc;
    sc.arms = {{&m, "", Eigen::Isometry3d::Identity(), {JointVector::Zero(kThesisJointCount)}}};
    std::string svg = pose_views_svg(sc);
    EXPECT_EQ(attrs(svg, "<g class=\"legend-entry\"", "data-series"), std::vector<std::string>{"arm-last"});
    sc.arms[0].poses.push_back(JointVector::Constant(kThesisJointCount, 0.3));
    sc.obstacles = builtin_calibration("dc-arm")->obstacles;
    sc.target = Eigen::Vector3d(35.6, 421.8, -58.3);
    svg = pose_views_svg(sc);
    EXPECT_EQ(attrs(svg, "<g class=\"legend-entry\"", "data-series"),
              (std::vector<std::string>{"arm-last", "arm-earlier", "obstacles", "target"}));
}

// Ticks every 200 mm for the DC arm: 740 mm reach, 834 mm either side (reach x 1.1 + 20), the
// 1 2 5 step with at most 10 intervals over 1,668 mm; -800 .. 800 on each axis of each view.
TEST(SvgPlot, TicksAreLabelledInMmOverTheAxisRange) {
    const Model m = *builtin_model("dc-arm");
    PoseScene sc;
    sc.arms = {{&m, "", Eigen::Isometry3d::Identity(), {JointVector::Zero(kThesisJointCount)}}};
    const std::string svg = pose_views_svg(sc);
    std::vector<std::string> labels;
    const std::string open = "<text class=\"tick-label\"";
    for (size_t p = svg.find(open); p != std::string::npos; p = svg.find(open, p + 1)) {
        const size_t b = svg.find('>', p) + 1;
        labels.push_back(svg.substr(b, svg.find('<', b) - b));
    }
    std::vector<std::string> axis;
    for (int k = -4; k <= 4; ++k) axis.push_back(std::to_string(200 * k));
    std::vector<std::string> want;
    for (int i = 0; i < 6; ++i) want.insert(want.end(), axis.begin(), axis.end());  // 3 views x u, v
    EXPECT_EQ(labels, want);
}

TEST(SvgPlot, JointSeriesLinesAreTheSamples) {
    const Model m = *builtin_model("dc-arm");
    JointSeries s;
    s.model = &m;
    for (int i = 0; i <= 10; ++i) {
        s.t.push_back(0.1 * i);
        JointVector q(kThesisJointCount);
        for (int j = 0; j < kThesisJointCount; ++j) q[j] = deg_to_rad(10.0 * i * (j + 1) - 100);
        s.q.push_back(q);
    }
    const std::string svg = joint_series_svg(s);
    size_t g = svg.find("<g class=\"plot\"");
    ASSERT_NE(g, std::string::npos);
    const double t0 = std::stod(attr(svg, g, "data-t0")), sx = std::stod(attr(svg, g, "data-sx")),
                 y0 = std::stod(attr(svg, g, "data-y0")), sy = std::stod(attr(svg, g, "data-sy"));
    int lines = 0;
    for (size_t p = svg.find("<polyline class=\"joint\""); p != std::string::npos;
         p = svg.find("<polyline class=\"joint\"", p + 1), ++lines) {
        std::istringstream pts(attr(svg, p, "points"));
        std::string xy;
        size_t i = 0;
        while (pts >> xy) {
            double x, y;
            std::sscanf(xy.c_str(), "%lf,%lf", &x, &y);
            EXPECT_NEAR((x - t0) / sx, s.t[i], 1e-6);
            EXPECT_NEAR((y0 - y) / sy, rad_to_deg(s.q[i][lines]), 1e-3);
            ++i;
        }
        EXPECT_EQ(i, s.t.size());
    }
    EXPECT_EQ(lines, kThesisJointCount);
}

}  // namespace
}  // namespace arm
