// SVG pictures of arm poses and trajectories: the poses of one arm or two (each drawn from its
// own base) in front, side and top views (like the thesis's figures 5.3-5.5) with the obstacles
// and the target, and joint angles against time. Pure functions returning the SVG text.
//
// For tests and tools that read the pictures back, every view is a <g class="view"> whose
// attributes give its mapping: data-axis-u / data-axis-v (unit vectors in the scene frame,
// "x,y,z") and data-scale, data-cx, data-cy: a scene point p is drawn at
// (cx + scale·(p·u), cy - scale·(p·v)) pixels. Its <rect class="panel"> is the drawn area, and
// its <g class="ticks" data-axis="u|v"> hold the coordinate ticks: a <text class="tick-label">
// whose text is the coordinate p·u (or p·v) in mm, at the tick's position. Every drawn thing a
// legend names carries data-series, and the legend has one <g class="legend-entry"
// data-series="..."> per series drawn, no more. The joint plot's <g class="plot"> gives
// data-t0, data-sx, data-y0, data-sy: (t s, angle deg) is drawn at (t0 + sx·t, y0 - sy·angle).
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "arm/kinematics/collision.hpp"
#include "arm/kinematics/fk.hpp"
#include "arm/model/calibration.hpp"
#include "arm/model/model.hpp"

namespace arm {

//! One arm of a scene: its model, where its base is, and the poses it takes.
struct SceneArm {
    const Model* model = nullptr;
    std::string name;  //!< "right" or "left" (named in the legend), empty for a lone arm
    //! The arm's base frame in the scene's frame: a point p of the arm's base frame is drawn at
    //! base * p [mm]. Identity for the arm whose base frame the scene is drawn in.
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    std::vector<JointVector> poses;  //!< drawn in order; the last one solid
};

struct PoseScene {
    std::vector<SceneArm> arms;               //!< each drawn from its own base
    std::vector<Obstacle> obstacles;          //!< scene frame
    std::optional<Eigen::Vector3d> target;    //!< scene frame [mm]
    //! The world's axes in the scene frame (from a calibration): lateral (+ = the robot's left),
    //! forward, up. Front view: lateral × up, side view: forward × up, top view: lateral ×
    //! forward.
    Eigen::Vector3d lateral = Eigen::Vector3d::UnitX();
    Eigen::Vector3d forward = Eigen::Vector3d::UnitY();
    Eigen::Vector3d up = -Eigen::Vector3d::UnitZ();
    std::string title;
};

//! Where the base of the arm calibrated by `arm` is in the base frame of the arm calibrated by
//! `frame`: both calibrations see one camera, so it is frame · arm⁻¹ (each camera to base).
Eigen::Isometry3d base_in_frame_of(const Calibration& frame, const Calibration& arm);

//! At most `keep` (>= 1) of `poses`, evenly spread, always the last (and the first when keep
//! >= 2).
std::vector<JointVector> evenly_chosen(const std::vector<JointVector>& poses, size_t keep);

//! Three views side by side; each fits the arm's reach around the base.
std::string pose_views_svg(const PoseScene& scene);

struct JointSeries {
    std::vector<double> t;            //!< [s], non-decreasing
    std::vector<JointVector> q;       //!< [rad], one per time
    const Model* model = nullptr;     //!< optional: draws the joint limits as dashed lines
    std::string title;
};

//! Joint angles (deg) against time (s), one coloured line per joint, with a legend.
std::string joint_series_svg(const JointSeries& series);

}  // namespace arm
