// arm-ik: position, approach or pose records in, joint records out (docs/kinematics.md).

#include <cmath>

#include "arm/kinematics/fk.hpp"
#include "arm/kinematics/ik.hpp"
#include "cli.hpp"
#include "record_loop.hpp"
#include "records.hpp"

namespace {

struct Options {
    armcli::ModelOptions model;
    armcli::FormatOptions format;
    std::vector<double> seed;
    bool all = false;
    std::optional<double> swivel, roll;
    std::vector<std::string> record;
};

// Everything one record needs, set up once.
struct Context {
    const arm::Model& model;
    const Options& opt;
    arm::PositionIkOptions ik;
    double angle_scale;  // printed angle per radian: 180/π, or 1 with --rad
};

void append_joints(fmt::memory_buffer& out, const arm::JointVector& q, const Context& c, bool json) {
    for (int i = 0; i < arm::kThesisJointCount; ++i) {
        if (i) out.push_back(json ? ',' : ' ');
        armcli::append_number(out, q[i] * c.angle_scale, c.opt.format.precision);
    }
}

void append_values(fmt::memory_buffer& out, const std::vector<double>& v, int precision) {
    for (size_t i = 0; i < v.size(); ++i) {
        if (i) out.push_back(',');
        armcli::append_number(out, v[i], precision);
    }
}

// A pose record's rotation must be one (to 1e-6: printed records are rounded).
std::optional<std::string> check_rotation(const Eigen::Matrix3d& R) {
    const double off = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (off > 1e-6 || R.determinant() < 0)
        return fmt::format("the 3x3 part is not a rotation (RᵀR differs from I by {:.2g}, det {:.3f}; "
                           "expected r11 r12 r13 x r21 r22 r23 y r31 r32 r33 z)",
                           off, R.determinant());
    return std::nullopt;
}

// Answers one record; on success moves the seed to the answer. False with `error` set for a
// bad or unreachable record.
bool answer(const Context& c, std::string_view record, std::vector<double>& v,
            arm::JointVector& seed, fmt::memory_buffer& out, std::string& error) {
    const bool json = c.opt.format.json;
    if (auto e = armcli::parse_numbers(record, v)) {
        error = *e + " (expected x y z, x y z ax ay az, or a 12-number pose record)";
        return false;
    }
    if (v.size() != 3 && v.size() != 6 && v.size() != 12) {
        error = fmt::format("expected 3 numbers (x y z), 6 (x y z ax ay az) or 12 (a pose record), "
                            "got {}",
                            v.size());
        return false;
    }
    // Positions in mm, direction and rotation components alike: one bound keeps their squares
    // and products finite.
    if (auto e = arm::records::values_outside(v, arm::records::kLengthMm)) {
        error = *e;
        return false;
    }
    auto it = std::back_inserter(out);
    const int prec = c.opt.format.precision;
    if (v.size() == 12) {
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        for (int r = 0; r < 3; ++r) {
            for (int k = 0; k < 3; ++k) T.linear()(r, k) = v[4 * r + k];
            T.translation()[r] = v[4 * r + 3];
        }
        if (auto e = check_rotation(T.linear())) {
            error = *e;
            return false;
        }
        const arm::IkResult best = arm::ik_pose(c.model, T, seed);
        if (best.status == arm::IkStatus::out_of_reach) {
            error = best.message;
            return false;
        }
        if (c.opt.all) {
            std::array<arm::JointVector, 4> sols;
            const int n = arm::ik_pose_all(c.model, T, seed, sols);
            if (json) {
                fmt::format_to(it, "{{\"pose\":[");
                append_values(out, v, prec + 6);
                fmt::format_to(it, "],\"solutions\":[");
            }
            for (int k = 0; k < n; ++k) {
                const auto outside = arm::first_joint_outside_limits(c.model, sols[k]);
                if (json) {
                    if (k) out.push_back(',');
                    fmt::format_to(it, "{{\"q\":[");
                    append_joints(out, sols[k], c, true);
                    fmt::format_to(it, "],\"within_limits\":{}}}", outside ? "false" : "true");
                } else {
                    append_joints(out, sols[k], c, false);
                    if (outside)
                        fmt::format_to(it, "  # outside the limits of joint {} ({})", *outside + 1,
                                       c.model.joints[*outside].name);
                    out.push_back('\n');
                }
            }
            if (json) fmt::format_to(it, "]}}\n");
            if (best.status == arm::IkStatus::ok) seed = best.q;
            return true;
        }
        if (best.status != arm::IkStatus::ok) {
            error = best.message;
            return false;
        }
        seed = best.q;
        if (json) {
            fmt::format_to(it, "{{\"pose\":[");
            append_values(out, v, prec + 6);
            fmt::format_to(it, "],\"q\":[");
            append_joints(out, best.q, c, true);
            fmt::format_to(it, "],\"singular\":{}}}\n", best.singular ? "true" : "false");
        } else {
            append_joints(out, best.q, c, false);
            out.push_back('\n');
        }
        return true;
    }
    const Eigen::Vector3d p(v[0], v[1], v[2]);
    const bool approach = v.size() == 6;
    arm::IkResult r;
    if (approach) {
        const Eigen::Vector3d a(v[3], v[4], v[5]);
        if (!(a.norm() > 0)) {
            error = "the approach direction (ax ay az) is zero (expected a direction, any length)";
            return false;
        }
        r = arm::ik_approach(c.model, p, a, seed, c.ik);
    } else {
        r = arm::ik_position(c.model, p, seed, c.ik);
    }
    if (r.status != arm::IkStatus::ok) {
        error = r.message;
        return false;
    }
    seed = r.q;
    if (json) {
        fmt::format_to(it, "{{\"target\":[");
        append_values(out, v, prec);
        fmt::format_to(it, "],\"q\":[");
        append_joints(out, r.q, c, true);
        fmt::format_to(it, "],\"swivel\":");
        armcli::append_number(out, r.swivel * c.angle_scale, prec);
        if (approach) {
            fmt::format_to(it, ",\"approach_error\":");
            armcli::append_number(out, r.approach_error * c.angle_scale, prec);
        }
        fmt::format_to(it, ",\"singular\":{}}}\n", r.singular ? "true" : "false");
    } else {
        append_joints(out, r.q, c, false);
        if (approach) {
            // A comment, so the line stays a joint record for the next tool in the pipe.
            fmt::format_to(it, "  # approach error ");
            armcli::append_number(out, r.approach_error * c.angle_scale, prec);
            fmt::format_to(it, "{}", c.opt.format.rad ? " rad" : " deg");
        }
        out.push_back('\n');
    }
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{
        "Inverse kinematics: reads position records 'x y z' (mm), approach records "
        "'x y z ax ay az' or 12-number pose records, and writes joint records 'q1 q2 q3 q4 q5' "
        "(degrees unless --rad), each the solution nearest the seed within the joint limits "
        "(least sum of squared joint changes). A point leaves the elbow's swivel and q5 free: "
        "the answer is the nearest member of the whole family, q5 the seed's. The seed is "
        "--seed for the first record and then each previous answer, so a stream of points gives "
        "a continuous path. One record may be given as arguments.",
        "arm-ik"};
    armcli::configure_app(app, "arm-ik");
    Options opt;
    armcli::add_model_options(app, opt.model);
    armcli::add_format_options(app, opt.format);
    app.add_option("--seed", opt.seed,
                   "Joint angles the first record's answer should be nearest to (default 0 0 0 0 0)")
        ->expected(arm::kThesisJointCount)
        ->allow_extra_args(false)
        ->type_name("Q1..Q5")
        ->check(armcli::in_range(arm::records::kAngleOption));
    app.add_flag("--all", opt.all,
                 "Pose records: write every exact solution (up to four), nearest the seed first");
    app.add_option("--swivel", opt.swivel,
                   "Position and approach records: pin the elbow's swivel about the shoulder-to-"
                   "target line (0 = elbow highest)")
        ->type_name("DEG")
        ->check(armcli::in_range(arm::records::kAngleOption));
    app.add_option("--roll", opt.roll,
                   "Position and approach records: set q5 (default: keep the seed's q5)")
        ->type_name("DEG")
        ->check(armcli::in_range(arm::records::kAngleOption));
    app.add_option("target", opt.record,
                   "One record as arguments: x y z, x y z ax ay az, or a 12-number pose");
    if (int rc = armcli::parse(app, argc, argv); rc >= 0) return rc;

    int status = 0;
    auto model = armcli::model_prelude("arm-ik", opt.model, status, armcli::ModelNeed::thesis);
    if (!model) return status;

    const double to_rad = opt.format.rad ? 1.0 : arm::kPi / 180.0;
    Context ctx{*model, opt, {}, 1.0 / to_rad};
    if (opt.swivel) ctx.ik.swivel = *opt.swivel * to_rad;
    if (opt.roll) ctx.ik.roll = *opt.roll * to_rad;
    arm::JointVector seed = arm::JointVector::Zero(arm::kThesisJointCount);
    for (size_t i = 0; i < opt.seed.size(); ++i) seed[static_cast<int>(i)] = opt.seed[i] * to_rad;

    armcli::Reporter report("arm-ik");
    armcli::Output out;
    std::vector<double> values;
    return armcli::answer_records(report, out, opt.record, [&](std::string_view record, std::string& error) {
        return answer(ctx, record, values, seed, out.buf(), error);
    });
}
