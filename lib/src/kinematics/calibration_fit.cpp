#include "arm/kinematics/calibration_fit.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>

#include "arm/base/units.hpp"

namespace arm {

double line_spread(const std::vector<Eigen::Vector3d>& points) {
    if (points.size() < 2) return 0;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (auto& p : points) mean += p;
    mean /= static_cast<double>(points.size());
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    for (auto& p : points) scatter += (p - mean) * (p - mean).transpose();
    // Eigenvalues ascending: the two smallest measure the spread off the principal line.
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
    double off_line = std::max(0.0, eig.eigenvalues()[0]) + std::max(0.0, eig.eigenvalues()[1]);
    return std::sqrt(off_line / static_cast<double>(points.size()));
}

RigidFit fit_rigid_transform(const std::vector<Eigen::Vector3d>& camera,
                             const std::vector<Eigen::Vector3d>& base, double min_spread_mm) {
    RigidFit fit;
    if (camera.size() != base.size()) {
        fit.status = FitStatus::mismatched;
        fit.message = fmt::format("{} camera points but {} base points", camera.size(), base.size());
        return fit;
    }
    const size_t n = camera.size();
    if (n < 3) {
        fit.status = FitStatus::too_few;
        fit.message = fmt::format("{} point pair{}: at least 3 non-collinear pairs are needed", n,
                                  n == 1 ? "" : "s");
        return fit;
    }
    for (size_t i = 0; i < n; ++i)
        if (!camera[i].allFinite() || !base[i].allFinite()) {
            fit.status = FitStatus::mismatched;
            fit.message = fmt::format("pair {} has a value that is not a finite number", i + 1);
            return fit;
        }
    const double spread_c = line_spread(camera), spread_b = line_spread(base);
    if (spread_c < min_spread_mm || spread_b < min_spread_mm) {
        fit.status = FitStatus::degenerate;
        fit.message = fmt::format(
            "the {} points are collinear or coincide (RMS distance from their best line "
            "{:.3g} mm < {:.3g} mm): the rotation about that line is undetermined; add points "
            "off the line",
            spread_c < min_spread_mm ? "camera" : "base", std::min(spread_c, spread_b), min_spread_mm);
        return fit;
    }
    Eigen::Matrix3Xd src(3, n), dst(3, n);
    for (size_t i = 0; i < n; ++i) {
        src.col(static_cast<Eigen::Index>(i)) = camera[i];
        dst.col(static_cast<Eigen::Index>(i)) = base[i];
    }
    Eigen::Matrix4d T = Eigen::umeyama(src, dst, false);
    fit.transform.matrix() = T;
    double sum = 0;
    for (size_t i = 0; i < n; ++i) {
        double r = (fit.transform * camera[i] - base[i]).norm();
        fit.residuals.push_back(r);
        sum += r * r;
    }
    fit.rms = std::sqrt(sum / static_cast<double>(n));
    return fit;
}

JointOffsetFit fit_joint_offsets(const std::vector<JointVector>& commanded,
                                 const std::vector<JointVector>& measured) {
    JointOffsetFit fit;
    if (commanded.size() != measured.size()) {
        fit.message = fmt::format("{} commanded but {} measured records", commanded.size(),
                                  measured.size());
        return fit;
    }
    if (commanded.empty()) {
        fit.message = "no samples: give pairs of commanded and measured joint records";
        return fit;
    }
    const Eigen::Index joints = commanded[0].size();
    for (size_t i = 0; i < commanded.size(); ++i)
        if (commanded[i].size() != joints || measured[i].size() != joints) {
            fit.message = fmt::format("sample {} has {} commanded and {} measured joints, not {}", i + 1,
                                      commanded[i].size(), measured[i].size(), joints);
            return fit;
        }
    const double n = static_cast<double>(commanded.size());
    auto wrap = [](double a) { return std::remainder(a, 2 * kPi); };
    // Mean of wrapped differences, taken relative to the first difference so that offsets
    // near ±180° do not average to 0.
    JointVector ref(joints), sum = JointVector::Zero(joints);
    fit.offset = JointVector::Zero(joints);
    fit.rms_residual = JointVector::Zero(joints);
    for (Eigen::Index j = 0; j < joints; ++j) ref[j] = wrap(measured[0][j] - commanded[0][j]);
    for (size_t i = 0; i < commanded.size(); ++i)
        for (Eigen::Index j = 0; j < joints; ++j)
            sum[j] += wrap(measured[i][j] - commanded[i][j] - ref[j]);
    for (Eigen::Index j = 0; j < joints; ++j) fit.offset[j] = wrap(ref[j] + sum[j] / n);
    JointVector sq = JointVector::Zero(joints);
    for (size_t i = 0; i < commanded.size(); ++i)
        for (Eigen::Index j = 0; j < joints; ++j) {
            double r = wrap(measured[i][j] - commanded[i][j] - fit.offset[j]);
            sq[j] += r * r;
        }
    for (Eigen::Index j = 0; j < joints; ++j) fit.rms_residual[j] = std::sqrt(sq[j] / n);
    fit.samples = static_cast<int>(commanded.size());
    fit.ok = true;
    return fit;
}

}  // namespace arm
