// Collision checks of an arm against its platform: the links as line segments between the
// frame origins (frame_origins), each with a clearance, against half-spaces and boxes given in
// the arm's base frame. Pure functions over a constant model and obstacle list.
#pragma once

#include <Eigen/Geometry>
#include <limits>
#include <string>
#include <variant>
#include <vector>

#include "arm/kinematics/fk.hpp"
#include "arm/model/model.hpp"
#include "arm/model/obstacles.hpp"

namespace arm {

//! Distance [mm] from the segment a-b to the obstacle; 0 when they touch or overlap. For a
//! half-space, the signed distance: negative by the depth the segment reaches into the solid.
double segment_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Obstacle& obstacle);

//! One link of the arm as a segment between two distinct frame origins.
struct LinkSegment {
    int from_frame = 0;  //!< index into frame_origins
    int to_frame = 0;
    Eigen::Vector3d a = Eigen::Vector3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
};

//! The links of q: segments between successive distinct frame origins (for the thesis's
//! structure, the upper arm frames 0→3 and the forearm frames 4→5).
std::vector<LinkSegment> link_segments(const Model& model, const JointVector& q);

//! A person's name for a link: "upper arm" (ends at frame 3), "forearm" (ends at frame 5),
//! otherwise "link to frame N".
std::string link_name(const Model& model, const LinkSegment& link);

//! The nearest approach of the arm to the obstacles in one configuration.
struct Clearance {
    double distance = std::numeric_limits<double>::infinity();  //!< smallest distance [mm]
    int link_to_frame = -1;  //!< which link (its to_frame), -1 when there are no obstacles
    int obstacle = -1;       //!< index into the obstacle list
    std::string link;        //!< link_name of that link
};

//! Smallest distance from any link of q to any obstacle.
Clearance arm_clearance(const Model& model, const JointVector& q, const std::vector<Obstacle>& obstacles);

//! Whether the clearance is short of the wanted margin [mm] (a collision).
inline bool collides(const Clearance& c, double margin_mm) { return c.distance < margin_mm; }

}  // namespace arm
