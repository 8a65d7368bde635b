// The fits that produce a calibration: the rigid camera-to-base transform from point pairs
// (Umeyama) and per-joint zero offsets from commanded and measured joint angles.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "arm/model/model.hpp"

namespace arm {

enum class FitStatus {
    ok,
    too_few,     //!< fewer than three pairs
    mismatched,  //!< the two lists differ in length, or a value is not finite
    degenerate,  //!< the points (camera or base) are collinear or coincide: no unique rotation
};

struct RigidFit {
    FitStatus status = FitStatus::ok;
    Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();  //!< base = T * camera
    std::vector<double> residuals;  //!< |T * camera_i - base_i| per pair [mm]
    double rms = 0;                 //!< root mean square of the residuals [mm]
    std::string message;            //!< why it failed, for the user
};

//! Least-squares rigid transform (rotation and translation, no scale; Umeyama 1991 via Eigen)
//! mapping camera points onto base points. Rejects sets whose points lie within
//! `min_spread_mm` (RMS) of a line, in either frame.
RigidFit fit_rigid_transform(const std::vector<Eigen::Vector3d>& camera,
                             const std::vector<Eigen::Vector3d>& base, double min_spread_mm = 1.0);

//! RMS distance [mm] of the points from their best-fitting line (0 for collinear points).
double line_spread(const std::vector<Eigen::Vector3d>& points);

struct JointOffsetFit {
    bool ok = false;
    //! measured = commanded + offset [rad]: command `wanted - offset` to reach `wanted`.
    JointVector offset;        //!< one per joint of the samples (empty when !ok)
    JointVector rms_residual;  //!< scatter left after the offset [rad]
    int samples = 0;
    std::string message;
};

//! Per-joint constant zero offsets, the least-squares fit of measured - commanded (angle
//! differences wrapped to (-π, π]).
JointOffsetFit fit_joint_offsets(const std::vector<JointVector>& commanded,
                                 const std::vector<JointVector>& measured);

}  // namespace arm
