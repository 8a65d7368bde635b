// arm-plot: motion-command or joint records in, an SVG picture out: the poses in front, side
// and top views with the platform's obstacles and the target, or (records with t=, as arm-traj
// writes them) the joint angles against time.
#include <cstdio>

#include "arm/plot/svg_plot.hpp"
#include "arm/protocol/command.hpp"
#include "calibration_cli.hpp"
#include "cli.hpp"
#include "record_loop.hpp"
#include "records.hpp"

namespace {

struct Options {
    armcli::ModelOptions model;
    std::string calib, output, title, arm_side, mode = "auto";
    std::vector<double> target, target_base;
    bool no_obstacles = false, rad = false;
    int max_poses = 40;
    std::vector<std::string> record;
};

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{
        "Draws records as an SVG picture. Poses (motion-command records: move / q1..q5, joint J "
        "DEG; gripper records are skipped) are drawn in front, side and top views (as the "
        "thesis's figures 5.3-5.5) with the calibration's obstacles and the target: earlier poses "
        "faint, the last one solid. Records with t= (arm-traj's samples) are drawn as joint "
        "angles against time. Reads standard input (or one record as arguments), writes SVG to "
        "standard output or -o FILE.",
        "arm-plot"};
    armcli::configure_app(app, "arm-plot");
    Options opt;
    armcli::add_model_options(app, opt.model);
    app.add_option("--calib", opt.calib, "Calibration file: obstacles and the up direction (default: the model's built-in)")
        ->type_name("FILE");
    app.add_flag("--no-obstacles", opt.no_obstacles, "Leave the obstacles out");
    auto* tc = app.add_option("--target", opt.target, "Mark a target given in camera mm")->expected(3)->type_name("X Y Z")
                   ->check(armcli::in_range(arm::records::kLengthMm));
    app.add_option("--target-base", opt.target_base, "Mark a target given in base mm")->expected(3)->type_name("X Y Z")->excludes(tc)
        ->check(armcli::in_range(arm::records::kLengthMm));
    app.add_option("--mode", opt.mode, "auto (time plot when records carry t=), views, or joints")
        ->capture_default_str()->check(CLI::IsMember({"auto", "views", "joints"}));
    app.add_option("--arm", opt.arm_side, "Only records tagged arm=right or arm=left (and untagged ones)")
        ->check(CLI::IsMember({"right", "left"}));
    app.add_option("--max-poses", opt.max_poses, "Views: draw at most this many poses (evenly chosen, always the last)")
        ->capture_default_str()->check(CLI::Range(1, 10000));
    app.add_option("--title", opt.title, "Title of the picture");
    app.add_option("-o,--output", opt.output, "Write the SVG to FILE instead of standard output")->type_name("FILE");
    app.add_flag("--rad", opt.rad, "Angles in radians (default degrees)");
    app.add_option("record", opt.record, "One joint record as arguments: q1 q2 q3 q4 q5");
    if (int rc = armcli::parse(app, argc, argv); rc >= 0) return rc;
    const char* tool = "arm-plot";
    int status = 0;
    auto model = armcli::model_prelude(tool, opt.model, status);
    if (!model) return status;
    std::optional<arm::Calibration> calib;
    if (!opt.calib.empty() || arm::builtin_calibration(model->name) || !opt.target.empty()) {
        calib = armcli::load_calibration(tool, opt.calib, *model);
        if (!calib) return armcli::kExitUsage;
    }

    armcli::Reporter report(tool);
    std::vector<arm::JointVector> poses;
    std::vector<double> times;
    bool timed = false;
    arm::JointVector q = arm::JointVector::Zero();
    auto take = [&](std::string_view rec, long line) {
        arm::motion::Command c;
        if (auto e = arm::motion::parse_command(rec, opt.rad, c)) {
            report.bad_record(line, *e);
            return;
        }
        if (!opt.arm_side.empty() && c.arm != arm::motion::Side::unspecified &&
            (c.arm == arm::motion::Side::right) != (opt.arm_side == "right"))
            return;
        if (c.kind == arm::motion::Kind::move) {
            for (int j = 0; j < arm::kJointCount; ++j) q[j] = c.q[j];
        } else if (c.kind == arm::motion::Kind::joint) {
            q[c.joint - 1] = c.angle;
        } else {
            return;  // gripper and raw commands do not move the drawn arm
        }
        poses.push_back(q);
        times.push_back(c.t_ms ? *c.t_ms / 1000.0 : static_cast<double>(poses.size() - 1));
        timed = timed || c.t_ms.has_value();
    };
    if (!armcli::read_records(report, opt.record, [&](std::string_view rec, long line) {
            take(rec, line);
            return true;
        }))
        return armcli::kExitIo;
    if (poses.empty()) {
        report.error("no poses to draw (expected joint or motion-command records)");
        return armcli::kExitBadRecord;
    }
    std::string svg;
    const bool joints = opt.mode == "joints" || (opt.mode == "auto" && timed);
    if (joints) {
        arm::JointSeries s{times, poses, &*model, opt.title.empty() ? model->name + ": joint angles against time" : opt.title};
        svg = arm::joint_series_svg(s);
    } else {
        arm::PoseScene sc;
        sc.model = &*model;
        const size_t n = poses.size(), keep = static_cast<size_t>(opt.max_poses);
        // Evenly spread poses, always the first and the last.
        if (n <= keep) {
            sc.poses = poses;
        } else if (keep == 1) {
            sc.poses.push_back(poses.back());
        } else {
            for (size_t k = 0; k < keep; ++k) sc.poses.push_back(poses[k * (n - 1) / (keep - 1)]);
        }
        sc.title = opt.title.empty() ? fmt::format("{}: {} pose{}", model->name, n, n == 1 ? "" : "s") : opt.title;
        if (calib) {
            if (!opt.no_obstacles) sc.obstacles = calib->obstacles;
            sc.lateral = calib->left();
            sc.forward = calib->forward();
            sc.up = calib->up();
            if (!opt.target.empty()) sc.target = calib->camera_to_base * Eigen::Vector3d(opt.target[0], opt.target[1], opt.target[2]);
        }
        if (!opt.target_base.empty()) sc.target = Eigen::Vector3d(opt.target_base[0], opt.target_base[1], opt.target_base[2]);
        svg = arm::pose_views_svg(sc);
    }
    std::FILE* f = opt.output.empty() ? stdout : std::fopen(opt.output.c_str(), "wb");
    if (!f) {
        report.error(fmt::format("cannot open '{}' for writing", opt.output));
        return armcli::kExitIo;
    }
    bool ok = std::fwrite(svg.data(), 1, svg.size(), f) == svg.size();
    ok = (f == stdout ? std::fflush(f) : std::fclose(f)) == 0 && ok;
    if (!ok) {
        report.error("cannot write the SVG");
        return armcli::kExitIo;
    }
    return report.rejected() ? armcli::kExitBadRecord : armcli::kExitOk;
}
