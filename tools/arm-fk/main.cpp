// arm-fk: joint records in, tool positions (or poses, or every frame origin) out.

#include "arm/kinematics/chain.hpp"
#include "arm/kinematics/fk.hpp"
#include "arm/urdf/ros2_control.hpp"
#include "arm/urdf/urdf_write.hpp"
#include "cli.hpp"
#include "record_loop.hpp"
#include "records.hpp"

namespace {

struct Options {
    armcli::ModelOptions model;
    armcli::FormatOptions format;
    bool pose = false;
    bool frames = false;
    bool jacobian = false;
    bool check_limits = false;
    std::string print_model;
    std::string model_format = "toml";
    std::optional<std::string> ros2_port;  //!< --ros2-control DEVICE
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

// The base-frame Jacobian (6 x n, row by row) and then the manipulability: of all six rows for
// six joints or more, of the three position rows for fewer (chain.hpp's manipulability).
void append_jacobian(fmt::memory_buffer& out, const arm::ChainJacobian& J, int precision, bool json) {
    const char sep = json ? ',' : ' ';
    for (int r = 0; r < 6; ++r) {
        if (json) out.push_back(r ? ',' : '[');
        if (json) out.push_back('[');
        for (int c = 0; c < J.cols(); ++c) {
            if (c || (!json && r)) out.push_back(sep);
            armcli::append_number(out, J(r, c), precision + 6);
        }
        if (json) out.push_back(']');
    }
    if (json) fmt::format_to(std::back_inserter(out), "],\"manipulability\":");
    else out.push_back(' ');
    armcli::append_number(out, arm::manipulability(J, J.cols() >= 6 ? 6 : 3), precision + 6);
}

// The joint record's numbers, one per joint, inside the record ranges: a revolute joint's in
// degrees (radians with --rad), a prismatic joint's in mm.
bool read_joints(const arm::Model& model, const Options& opt, std::string_view record,
                 std::vector<double>& values, arm::JointVector& q, std::string& error) {
    const std::string wanted = armcli::joint_record_text(model);
    if (auto e = armcli::parse_numbers(record, values)) {
        error = *e + " (expected " + wanted + ")";
        return false;
    }
    if (values.size() != model.joints.size()) {
        error = fmt::format("expected {}, got {} number{}", wanted, values.size(), values.size() == 1 ? "" : "s");
        return false;
    }
    for (size_t i = 0; i < values.size(); ++i) {
        const bool mm = model.joints[i].type == arm::JointType::prismatic;
        if (auto e = arm::range_error("value " + std::to_string(i + 1), values[i],
                                      mm ? arm::records::kLengthMm : arm::records::angle_range(opt.format.rad))) {
            error = *e + " (expected " + wanted + ")";
            return false;
        }
    }
    q = armcli::joint_values(model, values, opt.format.rad);
    return true;
}

// Formats one record's answer; returns false with `error` set for a bad record.
bool answer(const arm::Model& model, const Options& opt, std::string_view record,
            std::vector<double>& values, fmt::memory_buffer& out, std::string& error) {
    arm::JointVector q;
    if (!read_joints(model, opt, record, values, q, error)) return false;
    if (opt.check_limits) {
        if (auto j = arm::first_joint_outside_limits(model, q)) {
            const arm::Joint& jt = model.joints[static_cast<size_t>(*j)];
            const bool mm = jt.type == arm::JointType::prismatic;
            auto v = [&](double x) { return mm ? x : arm::rad_to_deg(x); };
            error = fmt::format("joint {} ({}) = {:.3f} {} is outside its limits {:.1f}..{:.1f} {}",
                                *j + 1, jt.name, v(q[*j]), mm ? "mm" : "deg", v(jt.min), v(jt.max),
                                mm ? "mm" : "deg");
            return false;
        }
    }
    const int prec = opt.format.precision;
    const bool json = opt.format.json;
    auto it = std::back_inserter(out);
    if (json) {
        fmt::format_to(it, "{{\"q\":[");
        for (size_t i = 0; i < values.size(); ++i) {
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
            for (int i = 0; i < origins.size(); ++i) {
                if (i) out.push_back(',');
                out.push_back('[');
                append_vec(out, origins[i], prec, true);
                out.push_back(']');
            }
            out.push_back(']');
        }
        if (opt.jacobian) {
            fmt::format_to(it, ",\"jacobian\":");
            append_jacobian(out, arm::chain_jacobian(arm::chain_of_model(model), q), prec, true);
        }
        fmt::format_to(it, "}}\n");
        return true;
    }
    if (opt.jacobian) {
        append_jacobian(out, arm::chain_jacobian(arm::chain_of_model(model), q), prec, false);
    } else if (opt.frames) {
        auto origins = arm::frame_origins(model, q);
        for (int i = 0; i < origins.size(); ++i) {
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

// --print-model: the model (a URDF's chain with --tip) as a TOML model file or as a URDF.
int print_model(const Options& opt) {
    std::optional<arm::Model> m;
    if (armcli::is_urdf_path(opt.print_model)) {
        try {
            m = armcli::urdf_model(opt.print_model, opt.model.base, opt.model.tip);
        } catch (const arm::ModelError& e) {
            fmt::print(stderr, "arm-fk: {}\n", arm::printable_text(e.what()));
        }
    } else {
        m = armcli::load_model("arm-fk", opt.print_model);
    }
    if (!m) return armcli::kExitUsage;
    if (opt.model_format == "toml") {
        fmt::print("{}", arm::model_to_toml(*m));
        return armcli::kExitOk;
    }
    const arm::SerialChain chain = arm::chain_of_model(*m);
    std::string elements;
    if (opt.ros2_port) {
        if (const std::string why = arm::ros2_control_problem(*m); !why.empty()) {
            fmt::print(stderr, "arm-fk: --ros2-control: {}\n", arm::printable_text(why));
            return armcli::kExitUsage;
        }
        elements = arm::ros2_control_xml(*m, arm::urdf_joint_names(chain), *opt.ros2_port);
    }
    fmt::print("{}", arm::urdf_of_chain(chain, m->name, elements));
    return armcli::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{
        "Forward kinematics of any model: reads joint records (q1 .. qn, one per joint of the "
        "model; degrees unless --rad, mm for a prismatic joint) and writes the tool position "
        "'x y z' in mm, or with --pose the 12-number pose record, or with --frames the origins "
        "of frames 0..n (and the tool's, given a tool offset), or with --jacobian the 6 x n "
        "Jacobian and the manipulability. One record may be given as arguments.",
        "arm-fk"};
    armcli::configure_app(app, "arm-fk");
    Options opt;
    armcli::add_urdf_model_options(app, opt.model);
    armcli::add_format_options(app, opt.format);
    auto* pose = app.add_flag("--pose", opt.pose,
                              "Write the pose record: r11 r12 r13 x r21 r22 r23 y r31 r32 r33 z");
    auto* frames = app.add_flag("--frames", opt.frames,
                                "Write the origins of frames 0 (base) to n, then the tool's when "
                                "the model has a tool offset: x y z each (18 numbers for the thesis arms)")
                       ->excludes(pose);
    app.add_flag("--jacobian", opt.jacobian,
                 "Write the base-frame Jacobian of the tool origin, 6 rows of n (vx vy vz in mm per "
                 "rad or per mm, wx wy wz in rad per rad, 0 for a prismatic joint), then the "
                 "manipulability sqrt(det(J J^T)) (of the 3 position rows for fewer than 6 joints)")
        ->excludes(pose)
        ->excludes(frames);
    app.add_flag("--check-limits", opt.check_limits,
                 "Reject records with a joint outside the model's limits");
    auto* print = app.add_option("--print-model", opt.print_model,
                   "Print a built-in model (or a model file, a URDF with --tip) as a model file of --format and exit")
        ->type_name("NAME|FILE");
    app.add_option("--format", opt.model_format,
                   "--print-model's format: toml (an armkit model file) or urdf (its chain as a URDF, the tool "
                   "frame the link 'tool', for ROS tools)")
        ->check(CLI::IsMember({"toml", "urdf"}))
        ->capture_default_str();
    app.add_option("--ros2-control", opt.ros2_port,
                   "With --print-model NAME --format urdf: add the <ros2_control> block of the model's Dynamixel "
                   "servos (plugin dynamixel_hardware/DynamixelHardware on serial DEVICE at the model's baud rate, "
                   "each joint's servo id, command position, state position and velocity)")
        ->type_name("DEVICE")
        ->needs(print);
    app.add_option("joints", opt.record, "One joint record as arguments: q1 .. qn");
    if (int rc = armcli::parse(app, argc, argv); rc >= 0) return rc;

    if (opt.ros2_port && (opt.model_format != "urdf" || opt.ros2_port->empty())) {
        fmt::print(stderr, "arm-fk: --ros2-control: {} (run 'arm-fk --help')\n",
                   opt.ros2_port->empty() ? "the serial device is empty" : "the block goes into a URDF: give --format urdf");
        return armcli::kExitUsage;
    }
    if (!opt.print_model.empty() && !opt.model.list_models) return print_model(opt);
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
