// Closed-form inverse kinematics of the thesis's 5-DOF chain; the derivation, the corrections of
// the printed formulas and the redundancy and singularity rules are in docs/kinematics.md.
//
// With every a = 0 and the twists -90, 90, -90, 90, 0 the DH chain reduces to
//     R05 = Rz(θ1) Ry(θ2) Rz(θ3) Ry(θ4) Rz(θ5),   p = d3 u + d5 a,
// u = Rz(θ1) Ry(θ2) ez (the upper arm's direction) and a = R05 ez (the approach, the forearm's
// direction), θi = qi + theta_offset_i. Everything below works in these θ ("DH angles") and
// converts to joint values q at the end.
#include "arm/kinematics/ik.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "arm/model/limits.hpp"
#include "kinematics/fast_trig.hpp"
#include "kinematics/multiversion.hpp"
#include "kinematics/swivel_interval.hpp"
#include "kinematics/swivel_points.hpp"

namespace arm {

namespace {

constexpr double kTwoPi = 2 * kPi;
constexpr double kInf = std::numeric_limits<double>::infinity();
// Slack at a joint limit [rad] when a value is tested against it (never when one is built).
constexpr double kLimitSlack = kLimitTolerance;
// sin of the angle between two joint axes below which they are treated as aligned (s2 = 0 or
// s4 = 0). At 1e-13 the position error of the singular rule is below 1e-10 mm.
constexpr double kAligned = 1e-13;
// A position this far [mm] outside the reachable shell is moved onto it (rounded input).
constexpr double kReachSlack = 1e-6;

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

inline double fast_atan2(double y, double x) { return fast::atan2(y, x); }

double wrap_pi(double x) {
    x = std::remainder(x, kTwoPi);  // [-π, π]
    return x <= -kPi ? x + kTwoPi : x;
}
// x - 2πk nearest zero, to rounding (a few ulps of π beyond ±π): for the search's filters,
// which have slack, where std::remainder (a library call) would cost more than they save.
inline double wrap_pi_approx(double x) { return x - kTwoPi * fast::round_int(x * (1 / kTwoPi)); }
inline double sq(double x) { return x * x; }

// The model's link lengths, offsets and limits in θ space.
struct Chain {
    double d3 = 0, d5 = 0;
    std::array<double, kThesisJointCount> off{}, lo{}, hi{};
};

ARM_INLINE Chain chain_of(const Model& m, bool limited) {
    Chain c;
    c.d3 = m.joints[2].dh.d;
    c.d5 = m.joints[4].dh.d;
    for (int i = 0; i < kThesisJointCount; ++i) {
        c.off[i] = m.joints[i].dh.theta_offset;
        c.lo[i] = limited ? m.joints[i].min + c.off[i] : -kInf;
        c.hi[i] = limited ? m.joints[i].max + c.off[i] : kInf;
    }
    return c;
}

// The value v + 2πk inside [lo, hi] nearest to s; false when no k puts v inside.
// (The limits get kLimitSlack.) On failure `out` is the representative nearest the limits,
// clamped onto them: a lower bound of the distance near a limit.
ARM_INLINE bool nearest_rep(double v, double s, double lo, double hi, double& out) {
    lo -= kLimitSlack;
    hi += kLimitSlack;
    // Usually the representative nearest the seed is inside.
    const double x = v + kTwoPi * fast::round_int((s - v) * (1 / kTwoPi));
    if (x >= lo && x <= hi) {
        out = x;
        return true;
    }
    const double kmin = std::ceil((lo - v) / kTwoPi), kmax = std::floor((hi - v) / kTwoPi);
    if (!(kmin <= kmax)) {
        // kmax < kmin: v + 2π kmax lies below lo and v + 2π kmin above hi.
        const double below = v + kTwoPi * kmax, above = v + kTwoPi * kmin;
        out = lo - below <= above - hi ? lo : hi;
        return false;
    }
    const double k = std::clamp(fast::round_int((s - v) / kTwoPi), kmin, kmax);
    out = v + kTwoPi * k;
    return true;
}

inline double clamp_to(double s, double lo, double hi) { return std::clamp(s, lo, hi); }

// Two joints i, j turning about one axis (a singular configuration): only θj - ε θi = c
// (mod 2π) is fixed. Of that continuum, the pair inside both limits nearest the seed's (si, sj):
// the correction is shared equally. False when no pair is inside the limits.
bool split_aligned(double c, double eps, double si, double sj, double loi, double hii, double loj,
                   double hij, double& ti, double& tj) {
    double best = kInf;
    const double k0 = fast::round_int((sj - eps * si - c) / kTwoPi);
    for (double k = k0 - 1; k <= k0 + 1; ++k) {
        const double cc = c + kTwoPi * k;
        // θj = cc + ε θi inside [loj, hij] bounds θi. The exact limits: the pair is built on
        // them, and the slack is left for the test of the joints recomputed from it.
        double lo = loi, hi = hii;
        if (eps < 0) {
            lo = std::max(lo, cc - hij);
            hi = std::min(hi, cc - loj);
        } else {
            lo = std::max(lo, loj - cc);
            hi = std::min(hi, hij - cc);
        }
        if (!(lo <= hi)) continue;
        const double t = std::clamp(0.5 * (si + eps * (sj - cc)), lo, hi);
        const double u = cc + eps * t;
        const double d = (t - si) * (t - si) + (u - sj) * (u - sj);
        if (d < best) best = d, ti = t, tj = u;
    }
    return best < kInf;
}

double sq_distance(const JointVector& a, const JointVector& b) { return (a - b).squaredNorm(); }

Mat3 rot_z(double t) {
    Mat3 m;
    const double c = std::cos(t), s = std::sin(t);
    m << c, -s, 0, s, c, 0, 0, 0, 1;
    return m;
}
Mat3 rot_y(double t) {
    Mat3 m;
    const double c = std::cos(t), s = std::sin(t);
    m << c, 0, s, 0, 1, 0, -s, 0, c;
    return m;
}

std::string fmt_point(const Vec3& p) { return fmt::format("({}, {}, {})", p.x(), p.y(), p.z()); }

// The closed form is derived for the thesis's structure (model.hpp, has_thesis_structure) and
// reads five joints of the model and the seed; any other model or seed is refused, not read past.
bool closed_form_applies(const Model& m, const JointVector& seed) {
    return seed.size() == kThesisJointCount && has_thesis_structure(m);
}

IkResult wrong_structure(const Model& m, const JointVector& seed) {
    IkResult res;
    res.status = IkStatus::wrong_structure;
    res.message = seed.size() != kThesisJointCount
                      ? fmt::format("the seed has {} joint values, the closed form {}", seed.size(),
                                    kThesisJointCount)
                      : fmt::format("model {} is not of the thesis's joint structure, which the "
                                    "closed-form IK needs ({}): use the numeric IK",
                                    m.name, thesis_structure_problem(m));
    return res;
}

std::string limit_message(const Model& m, const JointVector& q) {
    for (int i = 0; i < kThesisJointCount; ++i) {
        const Joint& j = m.joints[i];
        if (q[i] < j.min - 1e-9 || q[i] > j.max + 1e-9)
            return fmt::format("joint {} ({}) would be {:.1f} deg, its limits are {:.1f} to {:.1f} deg",
                               i + 1, j.name, rad_to_deg(q[i]), rad_to_deg(j.min),
                               rad_to_deg(j.max));
    }
    return "a joint would be outside its limits";
}

// θ5 from the rest: Rz(θ5) = R04ᵀ R.
double solve_theta5(const Mat3& R, double t1, double t2, double t3, double t4) {
    const Mat3 R04 = rot_z(t1) * rot_y(t2) * rot_z(t3) * rot_y(t4);
    const Vec3 x = R.col(0);
    return std::atan2(R04.col(1).dot(x), R04.col(0).dot(x));
}

// Swivel of an elbow direction u for a target p (docs/kinematics.md): the angle of u about the
// shoulder-to-target axis, right-handed, zero when the elbow is highest.
struct SwivelFrame {
    Vec3 ph, e1, e2;
};
SwivelFrame swivel_frame(const Vec3& p) {
    SwivelFrame f;
    const double rho = p.norm();
    f.ph = rho > 0 ? Vec3(p / rho) : Vec3::UnitZ();
    Vec3 up = Vec3::UnitZ() - f.ph.z() * f.ph;
    if (up.norm() < 1e-9) up = Vec3::UnitX() - f.ph.x() * f.ph;  // target on the base axis
    f.e1 = up.normalized();
    f.e2 = f.ph.cross(f.e1);
    return f;
}
double swivel_of(const SwivelFrame& f, const Vec3& u) { return std::atan2(u.dot(f.e2), u.dot(f.e1)); }

}  // namespace

// ---------------------------------------------------------------------------------------------
// Pose IK (thesis Table 3.2 with notes items 1-6).

namespace {

// Sorts the solutions nearest the seed first.
void sort_by_seed(std::array<JointVector, 4>& solutions, int n, const JointVector& seed) {
    std::array<double, 4> d;
    for (int k = 0; k < n; ++k) d[k] = sq_distance(solutions[k], seed);
    for (int i = 1; i < n; ++i)
        for (int j = i; j > 0 && d[j] < d[j - 1]; --j) {
            std::swap(d[j], d[j - 1]);
            std::swap(solutions[j], solutions[j - 1]);
        }
}

// Joint values from DH angles: each the representative inside the limits nearest the seed,
// else in (-π, π]. True when every joint is inside.
ARM_INLINE bool to_joints(const Chain& lim, const double (&th)[kThesisJointCount],
                          const std::array<double, kThesisJointCount>& s, JointVector& q) {
    q.resize(kThesisJointCount);  // within JointVector's fixed capacity: no allocation
    bool inside = true;
    for (int i = 0; i < kThesisJointCount; ++i) {
        double v;
        if (nearest_rep(th[i], s[i], lim.lo[i], lim.hi[i], v)) {
            q[i] = v - lim.off[i];
        } else {
            q[i] = wrap_pi(th[i] - lim.off[i]);
            inside = false;
        }
    }
    return inside;
}

}  // namespace

namespace {

// The elbow point's direction swivel (swivel_of(swivel_frame(p), u)) as the two arguments of
// its atan2, unnormalised: atan2 does not need e1 and e2 to be unit vectors, only to keep their
// directions, and |p|² ez - pz p is e1 scaled by a positive factor. False in the rare cases where
// swivel_frame takes another axis (the target on or near the base axis, or at the origin).
ARM_INLINE bool swivel_args(const Vec3& p, const Vec3& u, double& y, double& x) {
    const double pp = p.squaredNorm();
    const Vec3 up = Vec3(-p.z() * p.x(), -p.z() * p.y(), pp - p.z() * p.z());
    // swivel_frame's test |ez - p̂z p̂| < 1e-9, scaled by |p|².
    if (!(pp > 0) || !(up.squaredNorm() >= 1e-18 * pp * pp)) return false;
    x = u.dot(up);
    y = u.dot(p.cross(up));
    return true;
}

// Everything the pose solvers need of one target.
struct PoseSetup {
    Mat3 R;
    Vec3 p, a;  // position, approach (unit)
    Vec3 e;     // the elbow point, |e| = ne (= d3 within kPoseSlack)
    double ne;
    Vec3 u;                             // e / ne: the upper arm's direction
    std::array<double, kThesisJointCount> s;  // the seed in DH angles
};

// The DH angles of one solution when neither s2 nor s4 is zero (the usual case, no singular
// rule), in lanes 0-4 of t, from five atan2 computed together; with `swivel`, the elbow's swivel
// in the same pass. False when singular. The other three solutions follow (pose_branches).
ARM_INLINE bool regular_pose_angles(const PoseSetup& pose, fast::Vec8& t, double* swivel) {
    // atan2 needs its two arguments only up to a common positive factor, so every quantity
    // below is the unit one times a known positive scale, and no division is needed:
    // with ρ = |e_xy|, (cos θ1, sin θ1) = (ex, ey) / ρ and (cos θ2, sin θ2) = (ez, ρ) / ne.
    const Vec3& e = pose.e;
    const Vec3& a = pose.a;
    const double ne = pose.ne, rho = std::sqrt(e.x() * e.x() + e.y() * e.y());
    if (!(rho > kAligned * ne)) return false;  // s2 = ρ / ne = 0: the upper arm on the base axis
    // The approach in frame 2, a2 = Ry(-θ2) Rz(-θ1) a = (c3 s4, s3 s4, c4) (eq. 3.43), times k.
    const double k = ne * rho;
    const double wx = e.x() * a.x() + e.y() * a.y(), wy = -e.y() * a.x() + e.x() * a.y();  // ρ w
    const double a2x = e.z() * wx - rho * rho * a.z(), a2y = ne * wy,
                 a2z = rho * (wx + e.z() * a.z());
    const double h = std::sqrt(a2x * a2x + a2y * a2y);  // k s4
    if (!(h > kAligned * k)) return false;              // s4 = 0: the forearm along the upper arm
    // Columns x and y of R04 = Rz(θ1) Ry(θ2) Rz(θ3) Ry(θ4), both times k² h, for
    // Rz(θ5) = R04ᵀ R: x04 = Rz(θ1) Ry(θ2) (c3 c4, s3 c4, -s4), y04 = Rz(θ1) Ry(θ2) (-s3, c3, 0).
    auto up = [&](double vx, double vy, double vz) {  // ne ρ Rz(θ1) Ry(θ2) v
        const double x = e.z() * vx + rho * vz, z = -rho * vx + e.z() * vz;
        return Vec3(e.x() * x - ne * e.y() * vy, e.y() * x + ne * e.x() * vy, rho * z);
    };
    const Vec3 x04 = up(a2x * a2z, a2y * a2z, -h * h), y04 = up(-k * a2y, k * a2x, 0.0);
    const Vec3 xt = pose.R.col(0);
    double swivel_y = 0, swivel_x = 1;  // lane 5: atan2(0, 1) = 0 when not asked for
    const bool swivel_in_lanes = swivel && swivel_args(pose.p, e, swivel_y, swivel_x);
    const fast::Vec8 Y = {e.y(), rho, a2y, h, y04.dot(xt), swivel_y, 0, 0};
    const fast::Vec8 X = {e.x(), e.z(), a2x, a2z, x04.dot(xt), swivel_x, 1, 1};
    fast::atan2_lanes(Y, X, t);
    if (swivel) *swivel = swivel_in_lanes ? t[5] : swivel_of(swivel_frame(pose.p), pose.u);
    return true;
}

// The four solutions of a regular pose as lanes, one lane per branch: the branches are
// (θ1, θ2, θ3, θ4, θ5), (θ1, θ2, θ3+π, -θ4, θ5+π), (θ1+π, -θ2, θ3+π, θ4, θ5) and
// (θ1+π, -θ2, θ3, -θ4, θ5+π), because they share the elbow point and R03 or R03·Rz(π). Each joint
// takes its representative nearest the seed (nearest_rep's first test); `inside` marks the
// branches where that is inside the limits for every joint, `dist` their squared distance from the
// seed. The other branches are finished by to_joints (branch_joints).
struct PoseBranches {
    fast::Vec4 th[kThesisJointCount];   // DH angles as computed, per joint
    fast::Vec4 rep[kThesisJointCount];  // the representatives nearest the seed
    fast::Mask4 inside;
    fast::Vec4 dist;
};
ARM_INLINE PoseBranches pose_branches(const Chain& lim, const PoseSetup& pose, const fast::Vec8& t) {
    using fast::Vec4;
    static constexpr Vec4 kSign[kThesisJointCount] = {
        {1, 1, 1, 1}, {1, 1, -1, -1}, {1, 1, 1, 1}, {1, -1, 1, -1}, {1, 1, 1, 1}};
    static constexpr Vec4 kShift[kThesisJointCount] = {
        {0, 0, kPi, kPi}, {0, 0, 0, 0}, {0, kPi, kPi, 0}, {0, 0, 0, 0}, {0, kPi, 0, kPi}};
    PoseBranches branches;
    branches.inside = ~fast::Mask4{};
    branches.dist = Vec4{};
    for (int i = 0; i < kThesisJointCount; ++i) {
        const Vec4 v = kSign[i] * t[i] + kShift[i];
        Vec4 turns;
        fast::round_lanes((pose.s[i] - v) * (1 / kTwoPi), turns);
        const Vec4 x = v + kTwoPi * turns;
        branches.inside &= (x >= lim.lo[i] - kLimitSlack) & (x <= lim.hi[i] + kLimitSlack);
        const Vec4 d = x - pose.s[i];
        branches.dist += d * d;
        branches.th[i] = v, branches.rep[i] = x;
    }
    return branches;
}

// Solution k of a regular pose as joint values; true when inside the limits.
ARM_INLINE bool branch_joints(const Chain& lim, const PoseSetup& pose, const PoseBranches& branches, int k,
                              JointVector& q) {
    if (branches.inside[k]) {
        q.resize(kThesisJointCount);
        for (int i = 0; i < kThesisJointCount; ++i) q[i] = branches.rep[i][k] - lim.off[i];
        return true;
    }
    const double th[kThesisJointCount] = {branches.th[0][k], branches.th[1][k], branches.th[2][k], branches.th[3][k], branches.th[4][k]};
    return to_joints(lim, th, pose.s, q);
}

// The target's approach, elbow direction and the seed in DH angles; false when out of reach.
ARM_INLINE bool pose_setup(const Chain& lim, const Eigen::Isometry3d& target,
                           const JointVector& seed, PoseSetup& pose) {
    pose.R = target.linear();
    pose.p = target.translation();
    // The approach is normally a unit vector to rounding: then one Newton step for 1/|a| (error
    // (3/8)(|a|² - 1)², below 4e-15 here) saves a square root and a division on the critical path.
    const Vec3 z = pose.R.col(2);
    const double zz = z.squaredNorm();
    // A zero column stays zero, as Eigen's normalized() leaves it (the pose is then out of reach
    // unless |p| = d3, and the message shows finite numbers).
    pose.a = std::abs(zz - 1) < 1e-7 ? Vec3(z * (1.5 - 0.5 * zz)) : zz > 0 ? Vec3(z / std::sqrt(zz)) : z;
    pose.e = pose.p - lim.d5 * pose.a;  // the elbow point (Q, N, M) of eq. (3.37)
    pose.ne = pose.e.norm();
    if (!(std::abs(pose.ne - lim.d3) <= kPoseSlack) || pose.ne == 0) return false;
    pose.u = pose.e / pose.ne;
    for (int i = 0; i < kThesisJointCount; ++i) pose.s[i] = seed[i] + lim.off[i];
    return true;
}

// The solutions when s2 = 0 or s4 = 0 (two joints on one axis): a singular rule fixes one joint
// of each aligned pair (docs/kinematics.md). Sorted nearest the seed first.
int singular_pose_solutions(const Chain& lim, const PoseSetup& pose, const JointVector& seed,
                            std::array<JointVector, 4>& solutions) {
    const Mat3& R = pose.R;
    const Vec3& a = pose.a;
    const Vec3& u = pose.u;
    const std::array<double, kThesisJointCount>& s = pose.s;
    int n = 0;
    // One solution from θ1, θ2 and the sign of s4; `t3_fixed` when a singular rule chose θ3.
    auto solve_rest = [&](double t1, double t2, int s4, const double* t3_fixed) {
        // The approach in frame 2: a2 = Ry(-θ2) Rz(-θ1) a = (c3 s4, s3 s4, c4), eq. (3.43).
        const double c1 = std::cos(t1), sn1 = std::sin(t1), c2 = std::cos(t2), sn2 = std::sin(t2);
        const double wx = c1 * a.x() + sn1 * a.y(), wy = -sn1 * a.x() + c1 * a.y();
        const double a2x = c2 * wx - sn2 * a.z(), a2y = wy, a2z = sn2 * wx + c2 * a.z();
        const double h = std::hypot(a2x, a2y);
        const bool aligned4 = h <= kAligned;  // s4 = 0: joints 3 and 5 share an axis
        if (aligned4 && s4 < 0) return;
        const double t4 = std::atan2(aligned4 ? 0.0 : s4 * h, a2z);
        double t3 = t3_fixed ? *t3_fixed : std::atan2(s4 * a2y, s4 * a2x);
        if (aligned4) {
            // Singular (s4 = 0): θ3 and θ5 turn about the forearm. With M = R02ᵀ R,
            // θ3 + θ5 = atan2(M10, M00) when θ4 = 0, θ3 - θ5 = atan2(-M10, -M00) when θ4 = π.
            const Mat3 M = (rot_z(t1) * rot_y(t2)).transpose() * R;
            const bool straight = a2z > 0;
            const double c =
                straight ? std::atan2(M(1, 0), M(0, 0)) : -std::atan2(-M(1, 0), -M(0, 0));
            double t3s, t5s;
            t3 = split_aligned(c, straight ? -1.0 : 1.0, s[2], s[4], lim.lo[2], lim.hi[2],
                               lim.lo[4], lim.hi[4], t3s, t5s)
                     ? t3s
                     : clamp_to(s[2], lim.lo[2], lim.hi[2]);
        }
        const double t5 = solve_theta5(R, t1, t2, t3, t4);
        const double th[kThesisJointCount] = {t1, t2, t3, t4, t5};
        to_joints(lim, th, s, solutions[n++]);
    };

    const double r = std::hypot(u.x(), u.y());
    if (r > kAligned) {
        for (int s2 = 1; s2 >= -1; s2 -= 2) {
            const double t1 = std::atan2(s2 * u.y(), s2 * u.x()), t2 = std::atan2(s2 * r, u.z());
            for (int s4 = 1; s4 >= -1; s4 -= 2) solve_rest(t1, t2, s4, nullptr);
        }
    } else {
        // Singular (s2 = 0): the upper arm is on the base axis, θ1 and θ3 turn about it. Only
        // θ3 = λ - θ1 (top, θ2 = 0) or θ3 = π - λ + θ1 (bottom, θ2 = 180°) is fixed, λ the
        // azimuth of the approach, +π when θ4 < 0: the pair nearest the seed is taken.
        const bool top = u.z() > 0;
        const double t2 = top ? 0.0 : kPi;
        const double ha = std::hypot(a.x(), a.y());
        if (ha <= kAligned) {
            // The forearm is on the axis too: θ1 keeps the seed's value, θ3 and θ5 are split.
            solve_rest(clamp_to(s[0], lim.lo[0], lim.hi[0]), t2, 1, nullptr);
        } else {
            const double lam = std::atan2(a.y(), a.x());
            for (int s4 = 1; s4 >= -1; s4 -= 2) {
                const double c = (top ? lam : kPi - lam) + (s4 < 0 ? kPi : 0.0);
                double t1, t3;
                if (!split_aligned(c, top ? -1.0 : 1.0, s[0], s[2], lim.lo[0], lim.hi[0],
                                   lim.lo[2], lim.hi[2], t1, t3)) {
                    t1 = clamp_to(s[0], lim.lo[0], lim.hi[0]);
                    t3 = c + (top ? -t1 : t1);
                }
                solve_rest(t1, t2, s4, &t3);
            }
        }
    }
    sort_by_seed(solutions, n, seed);
    return n;
}

}  // namespace

ARM_HOT_CLONES int ik_pose_all(const Model& model, const Eigen::Isometry3d& target,
                               const JointVector& seed, std::array<JointVector, 4>& solutions) {
    if (!closed_form_applies(model, seed)) return 0;
    const Chain lim = chain_of(model, true);
    PoseSetup pose;
    if (!pose_setup(lim, target, seed, pose)) return 0;
    fast::Vec8 t;
    if (regular_pose_angles(pose, t, nullptr)) {
        const PoseBranches branches = pose_branches(lim, pose, t);
        for (int k = 0; k < 4; ++k) branch_joints(lim, pose, branches, k, solutions[k]);
        sort_by_seed(solutions, 4, seed);
        return 4;
    }
    return singular_pose_solutions(lim, pose, seed, solutions);
}

ARM_HOT_CLONES IkResult ik_pose(const Model& model, const Eigen::Isometry3d& target,
                                const JointVector& seed) {
    if (!closed_form_applies(model, seed)) return wrong_structure(model, seed);
    IkResult res;
    const Chain lim = chain_of(model, true);
    PoseSetup pose;
    if (!pose_setup(lim, target, seed, pose)) {
        const Vec3 e = pose.p - lim.d5 * pose.a;
        res.status = IkStatus::out_of_reach;
        res.message = fmt::format(
            "pose at {} is out of reach: its elbow point (position - d5 * approach) is {:.1f} mm "
            "from the shoulder, the upper arm is {:.1f} mm long",
            fmt_point(pose.p), e.norm(), lim.d3);
        return res;
    }
    // Every solution has the same elbow point, so one swivel; a singular rule chose a joint when
    // the upper arm is on the base axis or the forearm along the upper arm.
    std::array<JointVector, 4> sols;
    int n = 4;
    fast::Vec8 t;
    if (regular_pose_angles(pose, t, &res.swivel)) {
        const PoseBranches branches = pose_branches(lim, pose, t);
        double best = kInf;
        int best_k = -1;
        for (int k = 0; k < 4; ++k) {
            double d = branches.dist[k];
            if (!branches.inside[k]) {
                // to_joints' slack is 1e-10 rad; the limits test's tolerance is wider.
                if (!branch_joints(lim, pose, branches, k, sols[k]) &&
                    first_joint_outside_limits(model, sols[k]))
                    continue;
                d = sq_distance(sols[k], seed);
            }
            if (d < best) best = d, best_k = k;
        }
        if (best_k >= 0) {
            // A branch outside the lanes' test was finished into sols[best_k] above.
            if (branches.inside[best_k])
                branch_joints(lim, pose, branches, best_k, res.q);
            else
                res.q = sols[best_k];
            return res;
        }
        for (int k = 0; k < 4; ++k) branch_joints(lim, pose, branches, k, sols[k]);
    } else {
        n = singular_pose_solutions(lim, pose, seed, sols);
        res.swivel = swivel_of(swivel_frame(pose.p), pose.u);
        res.singular = true;
        if (n == 0) {
            res.status = IkStatus::out_of_reach;
            res.message = fmt::format("pose at {} has no solution", fmt_point(pose.p));
            return res;
        }
        double best = kInf;
        for (int k = 0; k < n; ++k) {
            if (first_joint_outside_limits(model, sols[k])) continue;
            const double d = sq_distance(sols[k], seed);
            if (d < best) best = d, res.q = sols[k];
        }
        if (best < kInf) return res;
    }
    // Reachable only outside the limits: report the solution nearest the seed.
    sort_by_seed(sols, n, seed);
    res.status = IkStatus::outside_limits;
    res.q = sols[0];
    res.message = fmt::format("pose at {} is reachable only outside the joint limits: {}",
                              fmt_point(pose.p), limit_message(model, sols[0]));
    return res;
}

// ---------------------------------------------------------------------------------------------
// Position IK: the one-parameter family and its global nearest-to-seed member.
//
// For a reachable point p (|d3 - d5| <= |p| <= d3 + d5) the elbow bend is fixed, θ4 = ±γ with
// cos γ = (|p|² - d3² - d5²) / (2 d3 d5), and the upper arm's direction u lies on a circle about
// p̂: u(ψ) = cos β p̂ + sin β (cos ψ e1 + sin ψ e2), ψ the swivel. For the branch θ2 >= 0, θ4 >= 0
// the joints are
//     α1 = atan2(uy, ux),  α2 = atan2(hypot(ux, uy), uz),  α3 = atan2(ux py - uy px, ρ cos β uz - pz)
// (α3 is the bearing of the forearm in frame 2, eq. 3.43 with the 1/s2 factors cancelled), and
// the other three branches follow by θ1 + π, -θ2, θ3 + π, -θ4. Every component of u is a sinusoid
// c0 + c1 cos ψ + c2 sin ψ, and so are both atan2 arguments of α1 and α3. Hence, in closed form:
// the turning points of each joint (where its derivative vanishes), the points where a joint equals
// a given angle (its seed value, or a limit), each one sinusoid equation with at most two roots.
// Between consecutive such points every joint is monotone, inside or outside its limits
// throughout, and every term (θi - si)² of the distance is monotone. The distance's minimum over
// such a piece is at an end unless the terms pull in opposite directions; only then is the piece
// searched (Newton on dD/dψ inside its bracket), and only if the terms' separate minima (a lower
// bound) could beat the best answer so far. Only swivels where every joint is within the first
// member's distance of its seed value (a window: arcs between roots of sinusoids) can beat it,
// so in a stream only the few breaks inside that window are evaluated. This is the whole family,
// to machine precision, in a fixed number of steps.

namespace {

struct Sinusoid {
    double c0 = 0, c1 = 0, c2 = 0;  //!< c0 + c1 cos ψ + c2 sin ψ
    double at(double c, double s) const { return c0 + c1 * c + c2 * s; }
};

// Swivels, each with its cosine and sine (computed without trigonometry where they come from a
// root, and reused by eval_base).
// collect_breaks adds no window edges and at most the two fill points of
// add_level_and_pole_breaks, so the array holds every one (swivel_points.hpp counts the sources).
struct Breaks {
    static constexpr int kCapacity =
        swivel::kTurningPoints + swivel::kLevelPoints + swivel::kPolePoints + 2;
    std::array<double, kCapacity> v, c, s;
    int n = 0;
    void add(double psi) { add(psi, std::cos(psi), std::sin(psi)); }
    void add(double psi, double cp, double sp) {
        assert(n < kCapacity && "Breaks::kCapacity undercounts a source of breaks");
        v[n] = psi, c[n] = cp, s[n] = sp, ++n;
    }
    void add_root(double cp, double sp) { add(fast_atan2(sp, cp), cp, sp); }
};

// Roots ψ of k1 cos ψ + k2 sin ψ = k (at most two), passed to out.add_root(cos ψ, sin ψ).
template <class Out>
void solve_sinusoid(double k1, double k2, double k, double scale, Out& out) {
    // The coefficients are at most ~1e6 (mm²), so the plain root of the squares cannot overflow.
    const double R = std::sqrt(k1 * k1 + k2 * k2);
    if (!(R > 1e-14 * scale)) return;  // constant: no isolated roots
    const double inv = 1 / R, x = k * inv;
    if (!(x >= -1 && x <= 1)) return;
    // ψ = φ ± δ with (cos φ, sin φ) = (k1, k2) / R and cos δ = x.
    const double cf = k1 * inv, sf = k2 * inv, y = std::sqrt(std::max(0.0, 1 - x * x));
    out.add_root(cf * x - sf * y, sf * x + cf * y);
    if (y > 0) out.add_root(cf * x + sf * y, sf * x - cf * y);
}

// N = X Y' - Y X' of an angle atan2(Y(ψ), X(ψ)) of two sinusoids (its rate is N / (X² + Y²)):
// a sinusoid, (X1 Y2 - X2 Y1) + (X0 Y2 - X2 Y0) cos ψ + (X1 Y0 - X0 Y1) sin ψ.
Sinusoid atan2_numerator(const Sinusoid& X, const Sinusoid& Y) {
    return {X.c1 * Y.c2 - X.c2 * Y.c1, X.c0 * Y.c2 - X.c2 * Y.c0, X.c1 * Y.c0 - X.c0 * Y.c1};
}

// An angle atan2(Y(ψ), X(ψ)) of two sinusoids: where it turns, and where it equals λ (mod π).
template <class Out>
void atan2_turning_points(const Sinusoid& X, const Sinusoid& Y, double scale, Out& out) {
    const Sinusoid N = atan2_numerator(X, Y);
    solve_sinusoid(N.c1, N.c2, -N.c0, scale * scale, out);
}
template <class Out>
void atan2_level_points(const Sinusoid& X, const Sinusoid& Y, double lambda, double scale,
                        Out& out) {
    if (!std::isfinite(lambda)) return;
    double sl, cl;
    fast::sincos(lambda, sl, cl);
    // Y cos λ - X sin λ = 0 (also holds at λ + π: those points are needed too, where the nearest
    // representative of the joint switches).
    solve_sinusoid(Y.c1 * cl - X.c1 * sl, Y.c2 * cl - X.c2 * sl, -(Y.c0 * cl - X.c0 * sl), scale,
                   out);
}

struct Family {
    Chain lim;
    std::array<double, kThesisJointCount> s{};  // seed, θ space
    Vec3 p = Vec3::Zero();
    double gamma = 0;
    Sinusoid ux, uy, uz, y3, x3;
    Sinusoid n1, n3;  // X Y' - Y X' of θ1's atan2(uy, ux) and of θ3's atan2(y3, x3)
    double rho = 0;
    SwivelFrame frame;
    std::array<double, 4> t4{}, f4{};  // θ4 of each branch and its term (inf: outside limits)
};

// The branch-independent angles at one swivel, their rates dα/dψ and d²α/dψ².
// (No member initialisers: the search keeps arrays of these, and eval_base value-initialises.)
struct Base {
    double psi;
    double a1, a2, a3;
    double d1, d2, d3;
    double e1, e2, e3;
    int pole;    // +1 / -1: the upper arm points straight up / down (s2 = 0)
    double lam;  // at a pole: the azimuth of the approach
};

Base eval_base(const Family& family, double psi, double c, double s) {
    Base b{};
    b.psi = psi;
    const double ux = family.ux.at(c, s), uy = family.uy.at(c, s), uz = family.uz.at(c, s);
    const double r2 = ux * ux + uy * uy, r = std::sqrt(r2);
    if (r <= kAligned) {
        b.pole = uz > 0 ? 1 : -1;
        const Vec3 a = (family.p - family.lim.d3 * Vec3(0, 0, b.pole)) / family.lim.d5;
        b.lam = std::atan2(a.y(), a.x());
        b.a2 = b.pole > 0 ? 0 : kPi;
        return b;
    }
    const double dux = family.ux.c2 * c - family.ux.c1 * s, duy = family.uy.c2 * c - family.uy.c1 * s,
                 duz = family.uz.c2 * c - family.uz.c1 * s;
    // α = atan2(Y, X) of sinusoids: α' = N / M with N = X Y' - Y X', M = X² + Y², and as
    // X'' = X0 - X (likewise Y), N' = X Y'' - Y X'' = X Y0 - Y X0, so α'' = (N' - α' M') / M.
    b.a1 = fast_atan2(uy, ux);
    b.d1 = (ux * duy - uy * dux) / r2;
    b.e1 = (ux * family.uy.c0 - uy * family.ux.c0 - b.d1 * 2 * (ux * dux + uy * duy)) / r2;
    b.a2 = fast_atan2(r, uz);
    b.d2 = (uz * (ux * dux + uy * duy) / r - r * duz) / (r2 + uz * uz);
    // |u| = 1: θ2 = acos uz, θ2' = -uz' / r, θ2'' = -uz'' / r - uz'² uz / r³ (uz'' = uz0 - uz).
    b.e2 = -((family.uz.c0 - uz) + duz * duz * uz / r2) / r;
    const double X = family.x3.at(c, s), Y = family.y3.at(c, s);
    const double dX = family.x3.c2 * c - family.x3.c1 * s, dY = family.y3.c2 * c - family.y3.c1 * s;
    const double M3 = X * X + Y * Y;
    b.a3 = fast_atan2(Y, X);
    b.d3 = (X * dY - Y * dX) / M3;
    b.e3 = (X * family.y3.c0 - Y * family.x3.c0 - b.d3 * 2 * (X * dX + Y * dY)) / M3;
    return b;
}
Base eval_base(const Family& family, double psi) {
    double s, c;
    fast::sincos(psi, s, c);
    return eval_base(family, psi, c, s);
}

// One family member: branch `branch` (bit 0: θ2 < 0, bit 1: θ4 < 0) at a swivel.
struct Member {
    std::array<double, 4> th;  // θ1..θ4 [rad], the representatives nearest the seed
    std::array<double, 3> f;   // (θi - si)² for i = 1..3 (outside the limits: at the limit)
    double D;                  // squared distance to the seed over θ1..θ4, inf outside
    double dD, ddD;            // dD/dψ, d²D/dψ²
};

void eval_member(const Family& family, const Base& b, int branch, Member& m) {
    const bool neg2 = branch & 1, neg4 = branch & 2;
    double t[3];
    if (b.pole) {
        // s2 = 0: θ1 and θ3 turn about the base axis; the pair nearest the seed
        // (docs/kinematics.md). θ3 = λ - θ1 at the top, π - λ + θ1 at the bottom.
        t[1] = b.pole > 0 ? 0.0 : (neg2 ? -kPi : kPi);
        const double c = (b.pole > 0 ? b.lam : kPi - b.lam) + (neg4 ? kPi : 0.0);
        if (!split_aligned(c, b.pole > 0 ? -1.0 : 1.0, family.s[0], family.s[2], family.lim.lo[0], family.lim.hi[0],
                           family.lim.lo[2], family.lim.hi[2], t[0], t[2])) {
            t[0] = clamp_to(family.s[0], family.lim.lo[0], family.lim.hi[0]);
            t[2] = c + (b.pole > 0 ? -t[0] : t[0]);
        }
    } else {
        t[0] = b.a1 + (neg2 ? kPi : 0.0);
        t[1] = neg2 ? -b.a2 : b.a2;
        t[2] = b.a3 + (neg2 != neg4 ? kPi : 0.0);
    }
    const double rate[3] = {b.d1, neg2 ? -b.d2 : b.d2, b.d3};
    const double accel[3] = {b.e1, neg2 ? -b.e2 : b.e2, b.e3};
    m.D = family.f4[branch];
    m.th[3] = family.t4[branch];
    m.dD = 0;
    m.ddD = 0;
    for (int i = 0; i < 3; ++i) {
        double v;
        const bool inside = nearest_rep(t[i], family.s[i], family.lim.lo[i], family.lim.hi[i], v);
        m.th[i] = v;
        m.f[i] = (v - family.s[i]) * (v - family.s[i]);  // outside: at the nearer limit (a lower bound)
        m.D += inside ? m.f[i] : kInf;
        m.dD += 2 * (v - family.s[i]) * rate[i];
        m.ddD += 2 * (rate[i] * rate[i] + (v - family.s[i]) * accel[i]);
    }
}

struct Best {
    double D = kInf;
    double psi = 0;
    int branch = 0;
    Member m;
    bool pole = false;
    void offer(const Base& b, int branch_, const Member& member) {
        if (member.D < D) {
            D = member.D;
            psi = b.psi;
            branch = branch_;
            m = member;
            pole = b.pole != 0;
        }
    }
};

// Where the cubic through dD/dψ's values g and slopes h at both ends of [a, b] crosses zero
// (ga < 0 < gb): a start for Newton's method that costs no evaluation. Newton's method on the
// cubic itself, kept in its sign bracket; the secant's root if anything is not finite.
double hermite_root(double a, double ga, double ha, double b, double gb, double hb) {
    const double w = b - a, secant = ga / (ga - gb);
    double lo = 0, hi = 1, t = secant;
    for (int it = 0; it < 8; ++it) {
        const double t2 = t * t, t3 = t2 * t;
        const double p = (2 * t3 - 3 * t2 + 1) * ga + w * (t3 - 2 * t2 + t) * ha +
                         (3 * t2 - 2 * t3) * gb + w * (t3 - t2) * hb;
        const double dp = 6 * (t2 - t) * (ga - gb) +
                          w * ((3 * t2 - 4 * t + 1) * ha + (3 * t2 - 2 * t) * hb);
        if (!std::isfinite(p)) return a + w * secant;
        (p < 0 ? lo : hi) = t;
        double next = t - p / dp;
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
        const bool done = std::abs(next - t) < 1e-13;
        t = next;
        if (done) break;
    }
    return a + w * t;
}

// The minimum of branch `branch`'s distance inside (a, b), where dD/dψ goes from negative to positive:
// the root of dD/dψ by Newton's method (d²D/dψ² is known), kept inside the shrinking bracket:
// a step that would leave it (or D'' <= 0) is a bisection instead, and so is every step after
// the 12th (against cycling; Newton from the cubic's root takes one or two).
void refine_piece(const Family& family, int branch, double a, double ga, double ha, double b, double gb,
                  double hb, Best& best) {
    double x = hermite_root(a, ga, ha, b, gb, hb);
    for (int it = 0; it < 70; ++it) {
        if (!(x > a && x < b)) x = 0.5 * (a + b);
        const Base bx = eval_base(family, x);
        Member mx;
        eval_member(family, bx, branch, mx);
        best.offer(bx, branch, mx);
        const double gx = mx.dD;
        if (!std::isfinite(mx.D) || bx.pole || gx == 0) return;
        if (gx < 0)
            a = x;
        else
            b = x;
        if (b - a < 1e-14) return;
        const double h = mx.ddD, step = gx / h;
        // Newton's step would lower D by about gx² / (2 D''): done when that is at D's
        // rounding, or the step at ψ's. (Near a pole D'' reaches ~1e9, so a tolerance in ψ
        // alone would leave D ~1e-12 above the minimum.)
        if (h > 0 &&
            (gx * step <= 2e-16 * mx.D + 2e-24 || std::abs(step) <= 4e-16 * (1 + std::abs(x))))
            return;
        const double newton = x - step;
        x = h > 0 && newton > a && newton < b && it < 12 ? newton : 0.5 * (a + b);
    }
}

Family make_family(const Chain& lim, const JointVector& seed, const Vec3& p, double rho,
                   double cb, double sb, double gamma) {
    Family family;
    family.lim = lim;
    for (int i = 0; i < kThesisJointCount; ++i) family.s[i] = seed[i] + lim.off[i];
    family.p = p;
    family.rho = rho;
    family.gamma = gamma;
    family.frame = swivel_frame(p);
    const Vec3 u0 = cb * family.frame.ph, u1 = sb * family.frame.e1, u2 = sb * family.frame.e2;
    family.ux = {u0.x(), u1.x(), u2.x()};
    family.uy = {u0.y(), u1.y(), u2.y()};
    family.uz = {u0.z(), u1.z(), u2.z()};
    auto y3 = [&](const Vec3& uk) { return uk.x() * p.y() - uk.y() * p.x(); };
    family.y3 = {y3(u0), y3(u1), y3(u2)};
    family.x3 = {rho * cb * u0.z() - p.z(), rho * cb * u1.z(), rho * cb * u2.z()};
    family.n1 = atan2_numerator(family.ux, family.uy);
    family.n3 = atan2_numerator(family.x3, family.y3);
    for (int branch = 0; branch < 4; ++branch) {
        const double t4 = (branch & 2) ? -gamma : gamma;
        double v;
        const bool inside = nearest_rep(t4, family.s[3], lim.lo[3], lim.hi[3], v);
        family.t4[branch] = v;
        family.f4[branch] = inside ? (v - family.s[3]) * (v - family.s[3]) : kInf;
    }
    return family;
}

// A pole (the upper arm on the base axis) splits the family: these swivels stand beside it.
constexpr double kBesidePole = 1e-7;  // [rad]

// The swivels where joints 1-3 meet their seed values or their limits (through the caller's
// level functions, which may filter them), the poles, and two points when nothing broke the
// circle. Shared by the full collection and the staged search.
template <class Levels1, class Levels2, class Levels3, class Out>
inline void add_level_and_pole_breaks(const Family& family, Levels1&& levels1, Levels2&& levels2,
                                      Levels3&& levels3, Out& breaks) {
    levels1(family.s[0]);
    levels2(family.s[1]);
    levels3(family.s[2]);
    if (family.lim.hi[1] - family.lim.lo[1] > kTwoPi) levels2(family.s[1] + kPi);
    levels1(family.lim.lo[0]);
    levels1(family.lim.hi[0]);
    levels2(family.lim.lo[1]);
    levels2(family.lim.hi[1]);
    levels3(family.lim.lo[2]);
    levels3(family.lim.hi[2]);
    // The poles can only be where uz is extreme: ψ = 0 or π (e2 is horizontal).
    for (double psi : {0.0, kPi}) {
        const double c = std::cos(psi);
        if (std::sqrt(sq(family.ux.at(c, 0)) + sq(family.uy.at(c, 0))) <= kAligned) {  // unit scale
            breaks.add(psi);
            breaks.add(psi - kBesidePole);
            breaks.add(psi + kBesidePole);
        }
    }
    if (breaks.n < 2) {
        breaks.add(0);
        breaks.add(kPi);
    }
}

// Every swivel where some joint turns, meets its seed value (or its opposite) or meets a limit,
// sorted in [0, 2π).
void collect_breaks(const Family& family, Breaks& breaks) {
    const double rho = family.rho;
    atan2_turning_points(family.ux, family.uy, 1.0, breaks);
    atan2_turning_points(family.x3, family.y3, rho, breaks);
    solve_sinusoid(family.uz.c2, -family.uz.c1, 0.0, 1.0, breaks);  // uz' = 0: θ2 turns
    auto levels1 = [&](double lambda) { atan2_level_points(family.ux, family.uy, lambda, 1.0, breaks); };
    auto levels3 = [&](double lambda) { atan2_level_points(family.x3, family.y3, lambda, rho, breaks); };
    auto levels2 = [&](double lambda) {  // |θ2| = λ: uz = cos λ
        if (std::isfinite(lambda))
            solve_sinusoid(family.uz.c1, family.uz.c2, std::cos(lambda) - family.uz.c0, 1.0, breaks);
    };
    add_level_and_pole_breaks(family, levels1, levels2, levels3, breaks);
    for (int i = 0; i < breaks.n; ++i) {
        double x = std::fmod(breaks.v[i], kTwoPi);
        if (x < 0) x += kTwoPi;
        breaks.v[i] = x;
    }
    std::sort(breaks.v.begin(), breaks.v.begin() + breaks.n);
}

// Each term (θi - si)² is monotone on a piece between breaks, so its minimum over any part
// [x, y] of the piece is at x or y; their sum bounds the distance there from below.
double piece_bound(const Family& family, int branch, const Member& start, const Member& end) {
    double bound = family.f4[branch];
    for (int i = 0; i < 3; ++i) bound += std::min(start.f[i], end.f[i]);
    return bound;
}

struct End {
    double psi;
    Member m;
};

// ---- The shape of D over a part of a piece -------------------------------------------------
//
// A part [x, y] of a piece is settled when D is proven to have no minimum inside it (monotone or
// concave: its least value is at an end, and both ends are offered) or at most one (convex: where
// dD/dψ turns from negative to positive). The proof is interval arithmetic over the part:
// enclosures of the joint rates θi' and θi'' (from the sinusoids, swivel_interval.hpp) and of
// θi - si (between its values at the ends: every joint is monotone on a piece) give enclosures of
//     dD/dψ = 2 Σ (θi - si) θi'   and   d²D/dψ² = 2 Σ (θi'² + (θi - si) θi''),
// and D is monotone when the first excludes 0 (or the second keeps the ends' slopes from reaching
// 0), concave when the second is negative, convex when it is positive. Otherwise the part is
// split. Where q1 swings fast (the upper arm near the base axis, θ1' ~ 1/sin θ2) the enclosures
// are wide until the parts are narrow, so the split is adaptive: narrow there, wide elsewhere.

// Enclosures over a span of θ1..θ3's rates (dθ/dψ, before the branch's sign of θ2) and second
// rates.
struct SpanRates {
    swivel::Interval d[3], e[3];
};

// Below this X² + Y² [the unit of X, squared] the rates are not bounded: the span may hold a
// pole (θ1, or θ3, undefined). Far below any value a part can have without holding one (unit
// vectors, mm), and far above 1/max double, so no bound overflows.
constexpr double kRateFloor = 1e-60;

// α' = N / M and α'' = (N' - α' M') / M, M = X² + Y², for α = atan2(Y, X) (eval_base's formulas);
// `inv_m` gets 1 / M's enclosure. False when M may vanish on the span.
bool atan2_rates_over(const Sinusoid& X, const Sinusoid& Y, const Sinusoid& N,
                      const swivel::Span& sp, swivel::Interval& inv_m, swivel::Interval& d,
                      swivel::Interval& e) {
    const swivel::Enclosure x = enclose(X, sp), y = enclose(Y, sp), n = enclose(N, sp);
    const swivel::Interval m = square(x.value) + square(y.value);
    if (!(m.lo > kRateFloor)) return false;
    inv_m = reciprocal(m);
    const swivel::Interval dm = 2.0 * (x.value * x.rate + y.value * y.rate);
    d = n.value * inv_m;
    e = (n.rate - d * dm) * inv_m;
    return true;
}

bool rates_over(const Family& family, const swivel::Span& sp, SpanRates& r) {
    swivel::Interval inv_m1, inv_m3;
    if (!atan2_rates_over(family.ux, family.uy, family.n1, sp, inv_m1, r.d[0], r.e[0]) ||
        !atan2_rates_over(family.x3, family.y3, family.n3, sp, inv_m3, r.d[2], r.e[2]))
        return false;
    // θ2 = acos uz: θ2' = -uz' / ρ, θ2'' = -(uz'' + uz'² uz / ρ²) / ρ with ρ² = ux² + uy² (the
    // M of θ1) and uz'' = uz0 - uz.
    const swivel::Enclosure uz = enclose(family.uz, sp);
    const swivel::Interval inv_rho = sqrt_of(inv_m1);
    r.d[1] = -(uz.rate * inv_rho);
    r.e[1] = -(((family.uz.c0 - uz.value) + square(uz.rate) * uz.value * inv_m1) * inv_rho);
    return true;
}

// Whether dD/dψ keeps the sign of its values gx, gy at both ends of a part of width w, given the
// enclosure dd of d²D/dψ² on it: D'(ψ) >= gx + dd.lo (ψ - x) and D'(ψ) >= gy - dd.hi (y - ψ), so
// for positive ends D' > 0 throughout when the two bounds, each positive from its own end, cover
// the part between them (for negative ends likewise, with the upper bounds). It uses the exact
// slopes at the ends, so it proves what the direct enclosure of D' (wide by about the part's
// width times |D''|) often cannot.
bool slope_keeps_sign(double gx, double gy, swivel::Interval dd, double w) {
    if (gx > 0 && gy > 0) return dd.lo >= 0 || dd.hi <= 0 || w < gx / -dd.lo + gy / dd.hi;
    if (gx < 0 && gy < 0) return dd.hi <= 0 || dd.lo >= 0 || w < -gx / dd.hi + gy / dd.lo;
    return false;
}

// What a part can hold: no minimum inside (D monotone or concave there: its least value is at an
// end, and both ends are offered), at most one (D convex), or not proven.
enum class PartShape { no_inner_minimum, convex, unproven };

PartShape part_shape(const Family& family, int branch, const End& x, const End& y) {
    SpanRates r;
    if (!rates_over(family, swivel::span_of(x.psi, y.psi), r)) return PartShape::unproven;
    const double sign2 = (branch & 1) ? -1.0 : 1.0;  // θ2 = -α2 on the branches with θ2 < 0
    swivel::Interval dD{0, 0}, ddD{0, 0};
    for (int i = 0; i < 3; ++i) {
        const swivel::Interval t = swivel::hull(x.m.th[i] - family.s[i], y.m.th[i] - family.s[i]);
        const swivel::Interval d = (i == 1 ? sign2 : 1.0) * r.d[i];
        const swivel::Interval e = (i == 1 ? sign2 : 1.0) * r.e[i];
        dD = dD + 2.0 * (t * d);
        ddD = ddD + 2.0 * (square(d) + t * e);
    }
    if (!(std::isfinite(dD.lo) && std::isfinite(dD.hi) && std::isfinite(ddD.lo) && std::isfinite(ddD.hi)))
        return PartShape::unproven;
    if (dD.lo > 0 || dD.hi < 0 || ddD.hi < 0 ||
        slope_keeps_sign(x.m.dD, y.m.dD, ddD, y.psi - x.psi))
        return PartShape::no_inner_minimum;
    return ddD.lo > 0 ? PartShape::convex : PartShape::unproven;
}

// Parts narrower than this [rad of swivel] are not split further: there the slope test alone
// decides (search the part if its slope turns from falling to rising); over such a part D
// changes by at most 1e-12 |dD/dψ|.
constexpr double kMinPart = 1e-12;

// Branch and bound over one piece: a part is dropped when its bound cannot beat the best or D is
// proven monotone on it, searched for the root of dD/dψ when D is proven convex there and its
// slope turns from falling to rising, and split otherwise.
void search_piece(const Family& family, int branch, const End& a, const End& b, Best& best) {
    struct Part {
        End x, y;
    };
    // Depth-first, so at most one pending part per halving: 2π / 2^43 < kMinPart.
    std::array<Part, 64> stack;  // (uninitialised: only pushed parts are read)
    int top = 0;
    stack[top++] = {a, b};
    while (top > 0) {
        const auto [x, y] = stack[--top];
        if (!(piece_bound(family, branch, x.m, y.m) < best.D)) continue;
        const PartShape shape = part_shape(family, branch, x, y);
        if (shape == PartShape::no_inner_minimum) continue;
        if (shape == PartShape::convex || !(y.psi - x.psi > kMinPart) ||
            top + 2 > static_cast<int>(stack.size())) {
            if (x.m.dD < 0 && y.m.dD > 0)
                refine_piece(family, branch, x.psi, x.m.dD, x.m.ddD, y.psi, y.m.dD, y.m.ddD, best);
            continue;
        }
        End mid;
        mid.psi = 0.5 * (x.psi + y.psi);
        const Base bm = eval_base(family, mid.psi);
        eval_member(family, bm, branch, mid.m);
        best.offer(bm, branch, mid.m);
        if (bm.pole || !std::isfinite(mid.m.D)) continue;
        // The part with the lower bound is searched first (it is popped first).
        const bool left_first =
            piece_bound(family, branch, x.m, mid.m) <= piece_bound(family, branch, mid.m, y.m);
        if (left_first) {
            stack[top++] = {mid, y};
            stack[top++] = {x, mid};
        } else {
            stack[top++] = {x, mid};
            stack[top++] = {mid, y};
        }
    }
}

// Whether angle x lies on the arc from lo turning `span` (>= 0) radians counterclockwise.
inline bool on_arc(double x, double lo, double span) {
    double d = std::fmod(x - lo, kTwoPi);
    if (d < 0) d += kTwoPi;
    return d <= span + 1e-9 || d >= kTwoPi - 1e-9;
}

// The arc an angle atan2(Y, X) of the family sweeps: from its two turning points (an ellipse
// that does not enclose the origin is seen under less than π), or everything.
struct Arc {
    double lo = 0, span = kTwoPi;
    bool has(double x) const { return span >= kTwoPi || on_arc(x, lo, span); }
    bool has_mod_pi(double x) const { return has(x) || has(x + kPi); }
};
Arc arc_between(double a, double b) {
    double d = std::fmod(b - a, kTwoPi);
    if (d < 0) d += kTwoPi;
    return d <= kPi ? Arc{a, d} : Arc{b, kTwoPi - d};
}

// ---- The staged search's points and windows ------------------------------------------------

// Where a branch could still hold a member nearer the seed than the member the search starts
// from (squared distance D0): there every joint is within r = √(D0 - (θ4 - s4)²) of its seed
// value modulo 2π, since a joint's term is at least that distance squared. Each joint's
// condition is two sinusoids in ψ being positive (r < π/2), so the window is an intersection of
// arcs, whose ends are roots of those sinusoids. Outside it no piece needs to be searched, nor
// any break evaluated.
struct Window {
    struct Term {  // c0 + c1 cos ψ + c2 sin ψ (Sinusoid without initialisers)
        double c0, c1, c2;
        double at(double c, double s) const { return c0 + c1 * c + c2 * s; }
    };
    std::array<Term, swivel::kWindowConstraints> g;      // inside where every g > 0
    std::array<double, swivel::kWindowConstraints> tol;  // rounding allowance of each g [its units]
    int n = 0;
    bool empty = false;
    // c0 + c1 cos ψ + c2 sin ψ > 0. One that holds everywhere to rounding adds nothing.
    void require(double c0, double c1, double c2) {
        const double R = std::sqrt(c1 * c1 + c2 * c2), t = 1e-12 * (R + std::abs(c0));
        if (c0 - R >= -t) return;
        if (c0 + R < -t) {
            empty = true;
            return;
        }
        assert(n < swivel::kWindowConstraints && "a window requires at most two per joint");
        g[n] = {c0, c1, c2};
        tol[n] = t;
        ++n;
    }
    // |atan2(Y, X) - t| < r (mod 2π) for r < π/2, with (ct, st) = (cos t, sin t) and (cr, sr) =
    // (cos r, sin r): with along + i·across = (X + iY) e^{-it} = ρ e^{iβ} (the components along
    // and across the direction t), along sin r ± across cos r = ρ sin(r ± β) are both positive
    // exactly when |β| < r.
    void require_angle_near(const Sinusoid& X, const Sinusoid& Y, double ct, double st, double cr,
                            double sr) {
        const Sinusoid along{X.c0 * ct + Y.c0 * st, X.c1 * ct + Y.c1 * st, X.c2 * ct + Y.c2 * st};
        const Sinusoid across{Y.c0 * ct - X.c0 * st, Y.c1 * ct - X.c1 * st, Y.c2 * ct - X.c2 * st};
        require(along.c0 * sr + across.c0 * cr, along.c1 * sr + across.c1 * cr, along.c2 * sr + across.c2 * cr);
        require(along.c0 * sr - across.c0 * cr, along.c1 * sr - across.c1 * cr, along.c2 * sr - across.c2 * cr);
    }
    // Whether a point of branch `branch`'s list lies in the window (its own constraint, if it is an
    // edge, is zero there by construction and not tested).
    bool has(const swivel::Point& q, int branch) const {
        for (int j = 0; j < n; ++j) {
            if (q.branch == branch && q.condition == j) continue;
            if (g[j].at(q.c, q.s) < -tol[j]) return false;
        }
        return true;
    }
};

// Below this window radius [rad] the joint conditions are arcs (r < π/2); above it a branch is
// searched over the whole circle.
constexpr double kWindowMax = 1.5;

// The nearest member over the whole family (or at a pinned swivel).
//
// The breaks are found in stages so that most need not be computed or evaluated: first the
// member at the seed's own swivel bounds the answer (in a stream it is nearly the answer) and
// rules out branches whose θ4 and θ2 ranges alone are farther; that bound also gives each
// branch its window (above), and only breaks inside a window are used, a seed level or limit
// farther from the seed than the window's radius not even computed. Where the bound is loose
// (a branch's radius above kWindowMax, or the family passes near a pole) the branch's window
// is the whole circle: then the turning points give each joint's range over the family, and a
// joint's seed value or limit outside that range cannot be met, and its breaks are not computed.
//
// The stages share one FamilySearch; each is one function below.
struct FamilySearch {
    explicit FamilySearch(const Family& f) : family(f) {}
    bool any_live() const { return live[0] || live[1] || live[2] || live[3]; }

    const Family& family;
    Best best;
    std::array<bool, 4> live;                // branches that may still beat best
    std::array<double, 3> seed_cos, seed_sin;  // of θ1..θ3 of the seed
    double theta2_lo = 0, theta2_hi = 0;     // |θ2|'s range over the family [rad]
    std::array<Window, 4> windows;
    bool whole = false;  // some live branch's window is the whole circle
    double r_max = 0;    // the largest radius of the other windows [rad]
    swivel::Points points;
    int turning1_end = 0, turning3_end = 0;  // points[0, turning1_end): θ1's turning points, ...
    // (Uninitialised: base_of and the stage of step 4 fill each one used.)
    std::array<Base, swivel::kMaxPoints> bases;
    int base_count = 0;
    std::array<std::array<int, swivel::kMaxPoints>, 4> list;    // each branch's points, by ψ
    std::array<std::array<Member, swivel::kMaxPoints>, 4> members;  // members[b][j]: at list[b][j]
    std::array<int, 4> list_length{};
};

// acos x as atan2(√((1 - x)(1 + x)), x), accurate near ±1.
ARM_INLINE double acos_accurate(double x) {
    x = std::clamp(x, -1.0, 1.0);
    return fast_atan2(std::sqrt((1 - x) * (1 + x)), x);
}

// Squared distance from the seed's θ2 (mod 2π) to branch `branch`'s θ2 range over the family.
ARM_INLINE double theta2_gap_squared(const FamilySearch& search, int branch) {
    const double lo = (branch & 1) ? -search.theta2_hi : search.theta2_lo;
    const double hi = (branch & 1) ? -search.theta2_lo : search.theta2_hi;
    double gap_squared = kInf;
    for (double k = -1; k <= 1; ++k) {
        const double x = search.family.s[1] - kTwoPi * k;
        const double gap = x < lo ? lo - x : (x > hi ? x - hi : 0.0);
        gap_squared = std::min(gap_squared, gap * gap);
    }
    return gap_squared;
}

// 1. The seed's swivel: the seed's elbow direction seen about the shoulder-target axis.
// First the seed's own branch (the signs of its θ2 and θ4): its member bounds the answer, and
// with each branch's θ2 range and θ4 that rules out most others before they are evaluated there.
ARM_INLINE void search_seed_swivel(FamilySearch& search) {
    const Family& family = search.family;
    for (int i = 0; i < 3; ++i) fast::sincos(family.s[i], search.seed_sin[i], search.seed_cos[i]);
    const Vec3 us(search.seed_cos[0] * search.seed_sin[1], search.seed_sin[0] * search.seed_sin[1],
                  search.seed_cos[1]);
    const double seed_psi =
        fast_atan2(us.dot(family.frame.e2), us.dot(family.frame.e1));  // swivel_of
    const Base seed_base = eval_base(family, seed_psi);
    const int seed_branch =
        (wrap_pi_approx(family.s[1]) < 0 ? 1 : 0) | (wrap_pi_approx(family.s[3]) < 0 ? 2 : 0);
    if (search.live[seed_branch]) {
        Member m;
        eval_member(family, seed_base, seed_branch, m);
        search.best.offer(seed_base, seed_branch, m);
    }
    // θ2 ranges over the family (uz is a sinusoid): with θ4, a lower bound per branch.
    const double zr = std::sqrt(family.uz.c1 * family.uz.c1 + family.uz.c2 * family.uz.c2);
    search.theta2_lo = acos_accurate(family.uz.c0 + zr);
    search.theta2_hi = acos_accurate(family.uz.c0 - zr);
    for (int branch = 0; branch < 4; ++branch) {
        if (!search.live[branch]) continue;
        search.live[branch] = family.f4[branch] + theta2_gap_squared(search, branch) < search.best.D;
        if (search.live[branch] && branch != seed_branch) {
            Member m;
            eval_member(family, seed_base, branch, m);
            search.best.offer(seed_base, branch, m);
        }
    }
}

// Branch `branch`'s window of radius r (< kWindowMax) about the seed.
ARM_INLINE void open_window(FamilySearch& search, int branch, double r) {
    const Family& family = search.family;
    double sr, cr;
    fast::sincos(r, sr, cr);
    Window& w = search.windows[branch];
    const auto& cs = search.seed_cos;
    const auto& ss = search.seed_sin;
    const bool neg2 = branch & 1, neg4 = branch & 2;
    // θ1 = α1 (+ π when θ2 < 0), θ3 = α3 (+ π when the signs of θ2 and θ4 differ).
    const double k1 = neg2 ? -1.0 : 1.0, k3 = neg2 != neg4 ? -1.0 : 1.0;
    w.require_angle_near(family.ux, family.uy, k1 * cs[0], k1 * ss[0], cr, sr);
    w.require_angle_near(family.x3, family.y3, k3 * cs[2], k3 * ss[2], cr, sr);
    // θ2 = ±a with a = acos(uz) in [0, π]: a within r of t = ±s2 (mod 2π) is one interval
    // (L, H) of [0, π] (r < π/2), so uz in (cos H, cos L).
    const Sinusoid& uz = family.uz;
    const double t = wrap_pi_approx(neg2 ? -family.s[1] : family.s[1]), st = neg2 ? -ss[1] : ss[1];
    const double cos_minus = cs[1] * cr + st * sr, cos_plus = cs[1] * cr - st * sr;  // cos(t ∓ r)
    if (t + r > 0 && t - r < kPi) {
        if (t - r > 0) w.require(cos_minus - uz.c0, -uz.c1, -uz.c2);  // uz < cos(t - r)
        if (t + r < kPi) w.require(uz.c0 - cos_plus, uz.c1, uz.c2);   // uz > cos(t + r)
    } else if (t < r - kPi) {
        w.require(cos_minus - uz.c0, -uz.c1, -uz.c2);  // a > t + 2π - r
    } else {
        w.empty = true;
    }
}

// 2. The windows. Near a pole θ1 and θ3 turn fast and the pole's own member stands apart:
// there every window is the whole circle.
ARM_INLINE void open_windows(FamilySearch& search) {
    const Family& family = search.family;
    bool near_pole = false;
    for (double c : {1.0, -1.0})
        near_pole = near_pole || std::sqrt(sq(family.ux.c0 + c * family.ux.c1) +
                                           sq(family.uy.c0 + c * family.uy.c1)) <= 1e-9;
    for (int branch = 0; branch < 4; ++branch) {
        if (!search.live[branch]) continue;
        // A relative allowance keeps the window a superset under rounding.
        const double r =
            std::sqrt(std::max(0.0, search.best.D - family.f4[branch])) * (1 + 1e-6) + 1e-9;
        if (near_pole || !(r < kWindowMax)) {
            search.whole = true;
            continue;
        }
        search.r_max = std::max(search.r_max, r);
        open_window(search, branch, r);
        if (search.windows[branch].empty) search.live[branch] = false;
    }
}

// The roots of one window constraint, added to the points marked as that window's edges.
struct WindowEdges {
    swivel::Points& points;
    const Window::Term& condition;
    int branch, index;
    void add_root(double c, double s) {
        swivel::Point& q = points.add_root(c, s);
        q.branch = branch, q.condition = index;
        q.leaving = condition.c2 * c - condition.c1 * s < 0;  // g' < 0: g falls through zero
    }
};

// The arc an angle atan2(Y, X) sweeps, from its two turning points points[from, to) (for
// whole-circle windows); everything when there are not two, or at a pole.
ARM_INLINE Arc swept_arc(const FamilySearch& search, int from, int to, const Sinusoid& X,
                         const Sinusoid& Y) {
    if (!search.whole || to - from != 2) return Arc{};
    double ends[2];
    for (int k = 0; k < 2; ++k) {
        const swivel::Point& q = search.points.p[from + k];
        if (std::sqrt(sq(search.family.ux.at(q.c, q.s)) + sq(search.family.uy.at(q.c, q.s))) <=
            kAligned)
            return Arc{};  // a pole
        ends[k] = fast_atan2(Y.at(q.c, q.s), X.at(q.c, q.s));
    }
    return arc_between(ends[0], ends[1]);
}

// 3. The breaks: turning points, the windows' edges, then the levels that can lie in a window
// (or in a joint's range, for a whole-circle window).
ARM_INLINE void collect_window_breaks(FamilySearch& search) {
    const Family& family = search.family;
    swivel::Points& points = search.points;
    atan2_turning_points(family.ux, family.uy, 1.0, points);
    search.turning1_end = points.n;
    atan2_turning_points(family.x3, family.y3, family.rho, points);
    search.turning3_end = points.n;
    solve_sinusoid(family.uz.c2, -family.uz.c1, 0.0, 1.0, points);  // uz' = 0: θ2 turns
    for (int branch = 0; branch < 4; ++branch) {
        if (!search.live[branch]) continue;
        const Window& w = search.windows[branch];
        for (int j = 0; j < w.n; ++j) {
            WindowEdges edges{points, w.g[j], branch, j};
            solve_sinusoid(w.g[j].c1, w.g[j].c2, -w.g[j].c0, std::abs(w.g[j].c0) + 1, edges);
        }
    }
    const Arc arc1 = swept_arc(search, 0, search.turning1_end, family.ux, family.uy);
    const Arc arc3 = swept_arc(search, search.turning1_end, search.turning3_end, family.x3, family.y3);
    // A level λ of joint i is needed when it can lie in some window: in a joint's range (whole
    // circle), or within r_max of the seed value. (The seed levels are needed in a window too:
    // they keep every term monotone on a piece, which the search of a piece relies on.)
    auto wanted = [&](int i, double lambda, bool in_range) {
        return std::isfinite(lambda) && ((search.whole && in_range) ||
                                          std::abs(wrap_pi_approx(lambda - family.s[i])) < search.r_max);
    };
    auto levels1 = [&](double lambda) {
        if (wanted(0, lambda, arc1.has_mod_pi(lambda)))
            atan2_level_points(family.ux, family.uy, lambda, 1.0, points);
    };
    auto levels3 = [&](double lambda) {
        if (wanted(2, lambda, arc3.has_mod_pi(lambda)))
            atan2_level_points(family.x3, family.y3, lambda, family.rho, points);
    };
    auto levels2 = [&](double lambda) {  // |θ2| = λ: uz = cos λ
        if (!std::isfinite(lambda)) return;
        const double a = std::abs(wrap_pi_approx(lambda));
        if (wanted(1, lambda, a >= search.theta2_lo - 1e-9 && a <= search.theta2_hi + 1e-9)) {
            double sl, cl;
            fast::sincos(lambda, sl, cl);
            solve_sinusoid(family.uz.c1, family.uz.c2, cl - family.uz.c0, 1.0, points);
        }
    };
    add_level_and_pole_breaks(family, levels1, levels2, levels3, points);
}

// The swivel of point k in [0, 2π), computed on first use.
ARM_INLINE double psi_of(FamilySearch& search, int k) {
    swivel::Point& q = search.points.p[k];
    if (std::isnan(q.psi)) {
        const double x = fast_atan2(q.s, q.c);
        q.psi = x < 0 ? x + kTwoPi : x;
    }
    return q.psi;
}

// The branch-independent angles at point k, evaluated on first use.
ARM_INLINE const Base& base_of(FamilySearch& search, int k) {
    swivel::Point& q = search.points.p[k];
    if (q.base < 0) {
        q.base = search.base_count;
        search.bases[search.base_count++] = eval_base(search.family, psi_of(search, k), q.c, q.s);
    }
    return search.bases[q.base];
}

// 4. Branch `branch`'s points in its window, sorted by swivel in [0, 2π), evaluated.
ARM_INLINE void evaluate_window_points(FamilySearch& search, int branch) {
    swivel::Points& points = search.points;
    const Window& w = search.windows[branch];
    auto& list = search.list[branch];
    int m = 0;
    for (int k = 0; k < points.n; ++k) {
        const swivel::Point& q = points.p[k];
        if ((q.branch < 0 || q.branch == branch) && w.has(q, branch)) list[m++] = k;
    }
    if (m < 2) {
        // Nothing broke a whole-circle window: two points split it. (A window with a
        // constraint has both its edges, or is a sliver no member can be in.)
        if (w.n > 0) return;
        for (double psi : {0.0, kPi}) {
            points.add(psi);
            list[m++] = points.n - 1;
        }
    }
    for (int j = 0; j < m; ++j) psi_of(search, list[j]);
    std::sort(list.begin(), list.begin() + m,
              [&](int x, int y) { return points.p[x].psi < points.p[y].psi; });
    for (int j = 0; j < m; ++j) {
        const Base& base = base_of(search, list[j]);
        eval_member(search.family, base, branch, search.members[branch][j]);
        search.best.offer(base, branch, search.members[branch][j]);
    }
    search.list_length[branch] = m;
}

// A piece of one branch between consecutive points of its list, and the lower bound of the
// distance on it.
struct Candidate {
    double bound;
    int branch, j;
};

// 5. Pieces that may hold a smaller distance inside, by their lower bound.
ARM_INLINE void search_candidate_pieces(FamilySearch& search) {
    const Family& family = search.family;
    const auto& p = search.points.p;
    std::array<Candidate, 4 * swivel::kMaxPoints> candidates;
    int count = 0;
    for (int branch = 0; branch < 4; ++branch) {
        const int m = search.list_length[branch];
        const auto& list = search.list[branch];
        for (int j = 0; j < m; ++j) {
            const int next = j + 1 < m ? j + 1 : 0;
            const swivel::Point &q = p[list[j]], &q_next = p[list[next]];
            if (q.branch == branch && q.leaving) continue;  // outside the window up to the next point
            const double lo = q.psi, hi = j + 1 < m ? q_next.psi : q_next.psi + kTwoPi;
            if (!(hi - lo > 1e-12) || search.bases[q.base].pole || search.bases[q_next.base].pole)
                continue;
            const Member& start = search.members[branch][j];
            const Member& end = search.members[branch][next];
            // Limits hold throughout a piece or nowhere in it (its ends include every limit
            // crossing in the window), so a piece with an end outside is outside.
            if (!std::isfinite(start.D) || !std::isfinite(end.D)) continue;
            const double bound = piece_bound(family, branch, start, end);
            if (bound < search.best.D) candidates[count++] = {bound, branch, j};
        }
    }
    std::sort(candidates.begin(), candidates.begin() + count,
              [](const Candidate& x, const Candidate& y) { return x.bound < y.bound; });
    for (int c = 0; c < count; ++c) {
        if (!(candidates[c].bound < search.best.D)) break;
        const int branch = candidates[c].branch, j = candidates[c].j, m = search.list_length[branch];
        const int next = j + 1 < m ? j + 1 : 0;
        const auto& list = search.list[branch];
        const double lo = p[list[j]].psi, hi = p[list[next]].psi + (j + 1 < m ? 0.0 : kTwoPi);
        search_piece(family, branch, {lo, search.members[branch][j]},
                     {hi, search.members[branch][next]}, search.best);
    }
}

Best search_family(const Family& family, const std::optional<double>& swivel) {
    FamilySearch search(family);
    for (int branch = 0; branch < 4; ++branch) search.live[branch] = std::isfinite(family.f4[branch]);
    if (swivel) {
        const Base base = eval_base(family, *swivel);
        for (int branch = 0; branch < 4; ++branch) {
            if (!search.live[branch]) continue;
            Member m;
            eval_member(family, base, branch, m);
            search.best.offer(base, branch, m);
        }
        return search.best;
    }
    search_seed_swivel(search);
    if (!search.any_live()) return search.best;
    open_windows(search);
    if (!search.any_live()) return search.best;
    collect_window_breaks(search);
    for (int branch = 0; branch < 4; ++branch)
        if (search.live[branch]) evaluate_window_points(search, branch);
    search_candidate_pieces(search);
    return search.best;
}

JointVector to_q(const Chain& lim, const std::array<double, 4>& th, double q5) {
    JointVector q(kThesisJointCount);
    for (int i = 0; i < 4; ++i) q[i] = th[i] - lim.off[i];
    q[4] = q5;
    return q;
}

// The reach check and the degenerate families shared by position and approach targets.
struct Reach {
    double rho = 0, cb = 1, sb = 0, gamma = 0;
    Vec3 p = Vec3::Zero();
};

std::optional<std::string> reach(const Chain& lim, const Vec3& target, Reach& r) {
    r.p = target;
    r.rho = target.norm();
    const double near = std::abs(lim.d3 - lim.d5), far = lim.d3 + lim.d5;
    if (r.rho > far + kReachSlack || r.rho < near - kReachSlack)
        return fmt::format("{} is out of reach: {:.1f} mm from the shoulder, the arm reaches {:.1f} "
                           "to {:.1f} mm",
                           fmt_point(target), r.rho, near, far);
    // Points within the slack are moved onto the shell along the ray from the shoulder.
    if (r.rho > far || r.rho < near) {
        const double rho2 = std::clamp(r.rho, near, far);
        r.p = r.rho > 0 ? Vec3(target * (rho2 / r.rho)) : Vec3(0, 0, rho2);
        r.rho = rho2;
    }
    const double c4 = std::clamp((r.rho * r.rho - lim.d3 * lim.d3 - lim.d5 * lim.d5) /
                                     (2 * lim.d3 * lim.d5), -1.0, 1.0);
    r.gamma = fast_atan2(std::sqrt((1 - c4) * (1 + c4)), c4);  // acos, accurate near ±1
    r.cb = r.rho > 0 ? std::clamp((lim.d3 * lim.d3 + r.rho * r.rho - lim.d5 * lim.d5) /
                                      (2 * lim.d3 * r.rho), -1.0, 1.0)
                     : 1.0;
    r.sb = std::sqrt(std::max(0.0, 1 - r.cb * r.cb));
    return std::nullopt;
}

// θ5: the roll if given (its representative inside the limits nearest the seed), else the
// seed's value, moved inside the limits.
bool pick_q5(const Model& model, const JointVector& seed, const PositionIkOptions& opt, double& q5) {
    const Joint& j = model.joints[4];
    if (opt.roll) return nearest_rep(*opt.roll, seed[4], j.min, j.max, q5);  // (nearest_rep adds the slack)
    q5 = std::clamp(seed[4], j.min, j.max);
    return true;
}

// A degenerate family: the straight or folded arm (sin β = 0), where u = ±p̂ and θ3 is free, or
// the target at the shoulder with d3 = d5, where u is free as well. Free joints keep the seed's
// values (inside the limits).
bool degenerate_member(const Chain& lim, const JointVector& seed, const Reach& r, JointVector& best_q,
                       double& best_d) {
    std::array<double, kThesisJointCount> s;
    for (int i = 0; i < kThesisJointCount; ++i) s[i] = seed[i] + lim.off[i];
    best_d = kInf;
    const bool anywhere = r.rho <= 1e-12;
    const Vec3 u = anywhere ? Vec3::UnitZ() : Vec3(r.cb * r.p / r.rho);
    const double ru = std::hypot(u.x(), u.y());
    for (int s2 = 1; s2 >= -1; s2 -= 2) {
        double t[4];
        if (anywhere) {
            if (s2 < 0) break;
            t[0] = clamp_to(s[0], lim.lo[0], lim.hi[0]);
            t[1] = clamp_to(s[1], lim.lo[1], lim.hi[1]);
        } else if (ru <= kAligned) {
            if (s2 < 0) break;
            t[0] = clamp_to(s[0], lim.lo[0], lim.hi[0]);
            t[1] = u.z() > 0 ? 0.0 : kPi;
        } else {
            t[0] = std::atan2(s2 * u.y(), s2 * u.x());
            t[1] = std::atan2(s2 * ru, u.z());
        }
        t[2] = clamp_to(s[2], lim.lo[2], lim.hi[2]);
        t[3] = r.gamma;
        std::array<double, 4> th;
        double d = 0;
        bool ok = true;
        for (int i = 0; i < 4 && ok; ++i) {
            ok = nearest_rep(t[i], s[i], lim.lo[i], lim.hi[i], th[i]);
            d += (th[i] - s[i]) * (th[i] - s[i]);
        }
        if (ok && d < best_d) {
            best_d = d;
            best_q = to_q(lim, th, 0);
        }
    }
    return best_d < kInf;
}

IkResult finish_position(const Chain& lim, const Best& b, double q5) {
    IkResult res;
    res.q = to_q(lim, b.m.th, q5);
    res.swivel = wrap_pi(b.psi);
    double s4, c4;
    fast::sincos(b.m.th[3], s4, c4);
    res.singular = b.pole || std::abs(s4) <= kAligned;
    return res;
}

// The angle [rad] between the tool's approach at q and the wanted approach direction.
double approach_error(const Model& model, const JointVector& q, const Vec3& approach) {
    const Eigen::Isometry3d T = forward_kinematics(model, q);
    return std::acos(std::clamp(T.linear().col(2).dot(approach.normalized()), -1.0, 1.0));
}

IkResult roll_outside_limits(const Model& model, const Vec3& target, double roll) {
    const Joint& j = model.joints[4];
    IkResult res;
    res.status = IkStatus::outside_limits;
    res.message = fmt::format("{} is reachable, but the roll {:.1f} deg is outside joint 5 ({})'s "
                              "limits {:.1f} to {:.1f} deg",
                              fmt_point(target), rad_to_deg(roll), j.name, rad_to_deg(j.min),
                              rad_to_deg(j.max));
    return res;
}

// The straight or folded arm: one elbow position, θ3 free.
IkResult degenerate_position(const Model& model, const Chain& lim, const Vec3& target,
                             const JointVector& seed, const Reach& r, double q5,
                             const Vec3* approach) {
    IkResult res;
    JointVector q = JointVector::Zero(kThesisJointCount);
    double d;
    if (!degenerate_member(lim, seed, r, q, d)) {
        const Chain free = chain_of(model, false);
        degenerate_member(free, seed, r, q, d);
        q[4] = q5;
        res.status = IkStatus::outside_limits;
        res.q = q;
        res.message = fmt::format("{} is reachable only outside the joint limits: {}",
                                  fmt_point(target), limit_message(model, q));
        return res;
    }
    q[4] = q5;
    res.q = q;
    res.singular = true;
    if (approach) res.approach_error = approach_error(model, q, *approach);
    return res;
}

// The member whose approach is nearest `approach`: a(ψ) = (p - d3 u(ψ)) / d5, so a·w is largest
// where u·w is smallest, one sinusoid. Where that swivel is outside the limits, the feasible
// swivels nearest it are limit points.
Best search_approach(const Family& family, const Reach& r, const Vec3& approach) {
    const Vec3 w = approach.normalized();
    const double k1 = r.sb * family.frame.e1.dot(w), k2 = r.sb * family.frame.e2.dot(w);
    if (!(std::hypot(k1, k2) > 1e-12))
        return search_family(family, std::nullopt);  // every member has the same approach
    const double psi_opt = std::atan2(-k2, -k1);
    Best best = search_family(family, psi_opt);
    if (best.D < kInf) return best;
    Breaks breaks;
    collect_breaks(family, breaks);
    double best_gap = kInf;
    for (int k = 0; k < breaks.n; ++k) {
        const Best c = search_family(family, breaks.v[k]);
        if (c.D == kInf) continue;
        const double gap = std::abs(wrap_pi(breaks.v[k] - psi_opt));
        if (gap < best_gap - 1e-12 || (gap < best_gap + 1e-12 && c.D < best.D)) {
            best_gap = gap;
            best = c;
        }
    }
    return best;
}

// No member inside the limits: the nearest member without limits, and which joint it breaks.
IkResult position_outside_limits(const Model& model, const Chain& lim, const Vec3& target,
                                 const JointVector& seed, const Reach& r, double q5,
                                 const std::optional<double>& swivel) {
    const Family free_family =
        make_family(chain_of(model, false), seed, r.p, r.rho, r.cb, r.sb, r.gamma);
    const Best any = search_family(free_family, swivel);
    IkResult res;
    res.status = IkStatus::outside_limits;
    res.q = to_q(lim, any.m.th, q5);
    res.message =
        swivel ? fmt::format("{} at swivel {:.1f} deg is reachable only outside the joint limits: {}",
                             fmt_point(target), rad_to_deg(*swivel), limit_message(model, res.q))
               : fmt::format("{} is reachable only outside the joint limits: {}", fmt_point(target),
                             limit_message(model, res.q));
    return res;
}

IkResult position_impl(const Model& model, const Vec3& target, const JointVector& seed,
                       const PositionIkOptions& opt, const Vec3* approach) {
    if (!closed_form_applies(model, seed)) return wrong_structure(model, seed);
    const Chain lim = chain_of(model, true);
    Reach r;
    if (auto msg = reach(lim, target, r)) {
        IkResult res;
        res.status = IkStatus::out_of_reach;
        res.message = *msg;
        return res;
    }
    double q5 = 0;
    if (!pick_q5(model, seed, opt, q5)) return roll_outside_limits(model, target, *opt.roll);
    if (r.sb <= kAligned || r.rho <= 1e-12)
        return degenerate_position(model, lim, target, seed, r, q5, approach);
    const Family family = make_family(lim, seed, r.p, r.rho, r.cb, r.sb, r.gamma);
    const Best best = approach && !opt.swivel ? search_approach(family, r, *approach)
                                              : search_family(family, opt.swivel);
    if (best.D == kInf) return position_outside_limits(model, lim, target, seed, r, q5, opt.swivel);
    IkResult res = finish_position(lim, best, q5);
    if (approach) res.approach_error = approach_error(model, res.q, *approach);
    return res;
}

}  // namespace

IkResult ik_position(const Model& model, const Eigen::Vector3d& target, const JointVector& seed,
                     const PositionIkOptions& options) {
    return position_impl(model, target, seed, options, nullptr);
}

IkResult ik_approach(const Model& model, const Eigen::Vector3d& target,
                     const Eigen::Vector3d& approach, const JointVector& seed,
                     const PositionIkOptions& options) {
    if (!(approach.norm() > 0)) {
        IkResult res;
        res.status = IkStatus::out_of_reach;
        res.message = "the approach direction is zero";
        return res;
    }
    return position_impl(model, target, seed, options, &approach);
}

}  // namespace arm
