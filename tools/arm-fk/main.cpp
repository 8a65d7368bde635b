// arm-fk: joint records in, tool positions (or poses, or every frame origin) out.

#include "arm/kinematics/fk.hpp"
#include "cli.hpp"
#include "record_loop.hpp"
#include "records.hpp"

namespace {

struct Options {
    armcli::ModelOptions model;
    armcli::FormatOptions format;
    bool pose = false;
    bool frames = false;
    bool check_limits = false;
    std::string print_model;
    std::vector<std::string> record;
};

void append_vec(fmt::memory_buffer& out, const Eigen::Vector3d& v, int precision, bool json) {
    for (int i = 0; i < 3; ++i) {
        if (i) out.push_back(json ? ',' : ' ');
        armcli::append_number(out, v[i], precision);
    }
}

// Rotation entries are unitless cosines: printed with six more decimals than mm so that a pose
// record read back by arm-ik is exact to well below the printed position precision.
void append_pose(fmt::memory_buffer& out, const Eigen::Isometry3d& T, int precision, bool json) {
    const char sep = json ? ',' : ' ';
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) {
            if (r || c) out.push_back(sep);
            armcli::append_number(out, T.linear()(r, c), precision + 6);
        }
        out.push_back(sep);
        armcli::append_number(out, T.translation()[r], precision);
    }
}

// Formats one record's answer; returns false with `error` set for a bad record.
bool answer(const arm::Model& model, const Options& opt, std::string_view record,
            std::vector<double>& values, fmt::memory_buffer& out, std::string& error) {
    if (auto e = armcli::parse_numbers(record, values)) {
        error = *e + " (expected 5 joint angles q1 q2 q3 q4 q5)";
        return false;
    }
    if (values.size() != arm::kJointCount) {
        error = fmt::format("expected 5 joint angles q1 q2 q3 q4 q5, got {} number{}",
                            values.size(), values.size() == 1 ? "" : "s");
        return false;
    }
    if (auto e = arm::records::values_outside(values, arm::records::angle_range(opt.format.rad))) {
        error = *e + " (expected 5 joint angles q1 q2 q3 q4 q5)";
        return false;
    }
    arm::JointVector q;
    for (int i = 0; i < arm::kJointCount; ++i)
        q[i] = opt.format.rad ? values[i] : arm::deg_to_rad(values[i]);
    if (opt.check_limits) {
        if (auto j = arm::first_joint_outside_limits(model, q)) {
            const arm::Joint& jt = model.joints[*j];
            error = fmt::format("joint {} ({}) = {:.3f} deg is outside its limits {:.1f}..{:.1f} deg",
                                *j + 1, jt.name, arm::rad_to_deg(q[*j]), arm::rad_to_deg(jt.min),
                                arm::rad_to_deg(jt.max));
            return false;
        }
    }
    const int prec = opt.format.precision;
    const bool json = opt.format.json;
    auto it = std::back_inserter(out);
    if (json) {
        fmt::format_to(it, "{{\"q\":[");
        for (int i = 0; i < arm::kJointCount; ++i) {
            if (i) out.push_back(',');
            armcli::append_number(out, values[i], prec);
        }
        fmt::format_to(it, "],\"position\":[");
        append_vec(out, arm::fk_position(model, q), prec, true);
        out.push_back(']');
        if (opt.pose) {
            fmt::format_to(it, ",\"pose\":[");
            append_pose(out, arm::forward_kinematics(model, q), prec, true);
            out.push_back(']');
        }
        if (opt.frames) {
            fmt::format_to(it, ",\"frames\":[");
            auto origins = arm::frame_origins(model, q);
            for (size_t i = 0; i < origins.size(); ++i) {
                if (i) out.push_back(',');
                out.push_back('[');
                append_vec(out, origins[i], prec, true);
                out.push_back(']');
            }
            out.push_back(']');
        }
        fmt::format_to(it, "}}\n");
        return true;
    }
    if (opt.frames) {
        auto origins = arm::frame_origins(model, q);
        for (size_t i = 0; i < origins.size(); ++i) {
            if (i) out.push_back(' ');
            append_vec(out, origins[i], prec, false);
        }
    } else if (opt.pose) {
        append_pose(out, arm::forward_kinematics(model, q), prec, false);
    } else {
        append_vec(out, arm::fk_position(model, q), prec, false);
    }
    out.push_back('\n');
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{
        "Forward kinematics: reads joint records (q1 q2 q3 q4 q5, degrees unless --rad) and "
        "writes the tool position 'x y z' in mm, or with --pose the 12-number pose record, or "
        "with --frames the origins of frames 0..5. One record may be given as arguments.",
        "arm-fk"};
    armcli::configure_app(app, "arm-fk");
    Options opt;
    armcli::add_model_options(app, opt.model);
    armcli::add_format_options(app, opt.format);
    auto* pose = app.add_flag("--pose", opt.pose,
                              "Write the pose record: r11 r12 r13 x r21 r22 r23 y r31 r32 r33 z");
    app.add_flag("--frames", opt.frames,
                 "Write the origins of frames 0 (base) to 5 (tool): 18 numbers, x y z each")
        ->excludes(pose);
    app.add_flag("--check-limits", opt.check_limits,
                 "Reject records with a joint outside the model's limits");
    app.add_option("--print-model", opt.print_model,
                   "Print a built-in model (or a model file) as a TOML model file and exit")
        ->type_name("NAME|FILE");
    app.add_option("joints", opt.record, "One joint record as arguments: q1 q2 q3 q4 q5");
    if (int rc = armcli::parse(app, argc, argv); rc >= 0) return rc;

    if (!opt.print_model.empty() && !opt.model.list_models) {
        auto m = armcli::load_model("arm-fk", opt.print_model);
        if (!m) return armcli::kExitUsage;
        fmt::print("{}", arm::model_to_toml(*m));
        return armcli::kExitOk;
    }
    int status = 0;
    auto model = armcli::model_prelude("arm-fk", opt.model, status);
    if (!model) return status;

    armcli::Reporter report("arm-fk");
    armcli::Output out;
    std::vector<double> values;
    return armcli::answer_records(report, out, opt.record, [&](std::string_view record, std::string& error) {
        return answer(*model, opt, record, values, out.buf(), error);
    });
}
