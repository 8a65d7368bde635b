// arm-plot: motion-command or joint records in, an SVG picture out: the poses in front, side
// and top views with the platform's obstacles and the target (a tray plan's two arms each from
// its own base), or (records with t=, as arm-traj writes them) the joint angles against time.
#include <cstdio>

#include "arm/plot/svg_plot.hpp"
#include "arm/protocol/command.hpp"
#include "calibration_cli.hpp"
#include "cli.hpp"
#include "record_loop.hpp"
#include "records.hpp"

namespace {

constexpr const char* kTool = "arm-plot";

struct Options {
    armcli::ModelOptions model;
    std::string calib, left_model = "dc-arm-left", left_calib, output, title, arm_side, mode = "auto";
    std::vector<double> target, target_base;
    bool no_obstacles = false, rad = false;
    int max_poses = 40;
    std::vector<std::string> record;
};

// One arm's records as they come: the pose each motion record reaches (from home, all 0, of the
// model's n joints), and its time.
struct ArmRecords {
    arm::JointVector q;
    std::vector<arm::JointVector> poses;
    std::vector<double> times;  // [s]
};

// The records read: the right arm's (untagged ones too, and every one kept by --arm) and the
// left arm's.
struct Records {
    ArmRecords right, left;
    bool timed = false;
};

// Takes one record into the arm it belongs to; a record of no known syntax is reported.
void take_record(const Options& opt, const arm::Model& model, armcli::Reporter& report, std::string_view rec,
                 long line, Records& r) {
    arm::motion::Command c;
    if (auto e = arm::motion::parse_command(rec, opt.rad, c, arm::motion::record_shape(model))) {
        report.bad_record(line, *e);
        return;
    }
    const bool is_left = c.arm == arm::motion::Side::left;
    if (!opt.arm_side.empty() && c.arm != arm::motion::Side::unspecified && is_left != (opt.arm_side == "left"))
        return;
    ArmRecords& a = is_left && opt.arm_side.empty() ? r.left : r.right;
    if (a.q.size() == 0) a.q = arm::JointVector::Zero(arm::joint_count(model));
    if (c.kind == arm::motion::Kind::move) {
        for (int j = 0; j < c.q.size(); ++j) a.q[j] = c.q[static_cast<size_t>(j)];
    } else if (c.kind == arm::motion::Kind::joint) {
        a.q[c.joint - 1] = c.angle;
    } else {
        return;  // gripper and raw commands do not move the drawn arm
    }
    a.poses.push_back(a.q);
    a.times.push_back(c.t_ms ? *c.t_ms / 1000.0 : static_cast<double>(a.poses.size() - 1));
    r.timed = r.timed || c.t_ms.has_value();
}

// The pose scene, drawn in the base frame of --model: its arm at the origin, the left arm (with
// --left-model) where the two calibrations put its base. nullopt after a message when a model
// or a calibration it needs does not load.
std::optional<arm::PoseScene> pose_scene(const Options& opt, const Records& r, const arm::Model& model,
                                         const std::optional<arm::Calibration>& calib,
                                         std::optional<arm::Model>& left_model) {
    arm::PoseScene sc;
    const size_t keep = static_cast<size_t>(opt.max_poses);
    const bool two = !r.left.poses.empty();
    if (!r.right.poses.empty()) sc.arms.push_back({&model, two ? "right" : "", Eigen::Isometry3d::Identity(), arm::evenly_chosen(r.right.poses, keep)});
    if (two) {
        // Where the left arm's base is follows from the two arms' camera-to-base transforms.
        left_model = armcli::load_model(kTool, opt.left_model, armcli::ModelNeed::records);
        if (!left_model || armcli::refuse_model(kTool, *left_model, armcli::ModelNeed::records)) return std::nullopt;
        if (arm::joint_count(*left_model) != arm::joint_count(model)) {
            // Both arms' records are read as records of --model's joints.
            fmt::print(stderr, "{}: --left-model {} has {} joints, --model {} has {}: arm=left records are read as "
                               "records of --model's joints\n",
                       kTool, left_model->name, arm::joint_count(*left_model), model.name, arm::joint_count(model));
            return std::nullopt;
        }
        auto left_calib = armcli::load_calibration(kTool, opt.left_calib, *left_model);
        auto right_calib = calib ? calib : armcli::load_calibration(kTool, opt.calib, model);
        if (!left_calib || !right_calib) return std::nullopt;
        sc.arms.push_back({&*left_model, "left", arm::base_in_frame_of(*right_calib, *left_calib),
                           arm::evenly_chosen(r.left.poses, keep)});
    }
    const size_t n = r.right.poses.size() + r.left.poses.size();
    std::string names;
    for (const arm::SceneArm& a : sc.arms) names += (names.empty() ? "" : " + ") + a.model->name;
    sc.title = opt.title.empty() ? fmt::format("{}: {} pose{}", names, n, n == 1 ? "" : "s") : opt.title;
    if (calib) {
        if (!opt.no_obstacles) sc.obstacles = calib->obstacles;
        sc.lateral = calib->left();
        sc.forward = calib->forward();
        sc.up = calib->up();
        if (!opt.target.empty()) sc.target = calib->camera_to_base * Eigen::Vector3d(opt.target[0], opt.target[1], opt.target[2]);
    }
    if (!opt.target_base.empty()) sc.target = Eigen::Vector3d(opt.target_base[0], opt.target_base[1], opt.target_base[2]);
    return sc;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{
        "Draws records as an SVG picture. Poses (motion-command records: move / q1..qn, joint J "
        "DEG; gripper records are skipped) are drawn in front, side and top views (as the "
        "thesis's figures 5.3-5.5) with coordinate ticks in mm, the calibration's obstacles and "
        "the target: earlier poses faint, the last one solid. A tray plan's arm=left records are "
        "drawn with --left-model from the left arm's own base, which the two calibrations place. "
        "Records with t= (arm-traj's samples) are drawn as joint angles against time. Reads "
        "standard input (or one record as arguments), writes SVG to standard output or -o FILE.",
        kTool};
    armcli::configure_app(app, kTool);
    Options opt;
    armcli::add_urdf_model_options(app, opt.model);
    app.add_option("--calib", opt.calib, "Calibration file: obstacles and the up direction (default: the model's built-in)")
        ->type_name("FILE");
    app.add_option("--left-model", opt.left_model, "The arm of arm=left records, drawn from its own base")
        ->capture_default_str()->type_name("NAME|FILE");
    app.add_option("--left-calib", opt.left_calib,
                   "The left arm's calibration file, which places its base (default: its model's built-in)")
        ->type_name("FILE");
    app.add_flag("--no-obstacles", opt.no_obstacles, "Leave the obstacles out");
    auto* tc = app.add_option("--target", opt.target, "Mark a target given in camera mm")->expected(3)->type_name("X Y Z")
                   ->check(armcli::in_range(arm::records::kLengthMm));
    app.add_option("--target-base", opt.target_base, "Mark a target given in base mm")->expected(3)->type_name("X Y Z")->excludes(tc)
        ->check(armcli::in_range(arm::records::kLengthMm));
    app.add_option("--mode", opt.mode, "auto (time plot when records carry t=), views, or joints")
        ->capture_default_str()->check(CLI::IsMember({"auto", "views", "joints"}));
    app.add_option("--arm", opt.arm_side, "Only records tagged arm=right or arm=left (and untagged ones), drawn with --model")
        ->check(CLI::IsMember({"right", "left"}));
    app.add_option("--max-poses", opt.max_poses, "Views: draw at most this many poses of each arm (evenly chosen, always the last)")
        ->capture_default_str()->check(CLI::Range(1, 10000));
    app.add_option("--title", opt.title, "Title of the picture");
    app.add_option("-o,--output", opt.output, "Write the SVG to FILE instead of standard output")->type_name("FILE");
    app.add_flag("--rad", opt.rad, "Angles in radians (default degrees)");
    app.add_option("record", opt.record, "One joint record as arguments: q1 .. qn (the model's n joints)");
    if (int rc = armcli::parse(app, argc, argv); rc >= 0) return rc;
    int status = 0;
    auto model = armcli::model_prelude(kTool, opt.model, status, armcli::ModelNeed::records);
    if (!model) return status;
    std::optional<arm::Calibration> calib;
    if (!opt.calib.empty() || arm::builtin_calibration(model->name) || !opt.target.empty()) {
        calib = armcli::load_calibration(kTool, opt.calib, *model);
        if (!calib) return armcli::kExitUsage;
    }

    armcli::Reporter report(kTool);
    Records r;
    if (!armcli::read_records(report, opt.record, [&](std::string_view rec, long line) {
            take_record(opt, *model, report, rec, line, r);
            return true;
        }))
        return armcli::kExitIo;
    if (r.right.poses.empty() && r.left.poses.empty()) {
        report.error("no poses to draw (expected joint or motion-command records)");
        return armcli::kExitBadRecord;
    }
    std::string svg;
    if (opt.mode == "joints" || (opt.mode == "auto" && r.timed)) {
        if (!r.right.poses.empty() && !r.left.poses.empty()) {
            report.error("the records hold both arms' poses and a time plot draws one arm: choose it with --arm right|left");
            return armcli::kExitUsage;
        }
        const ArmRecords& a = r.right.poses.empty() ? r.left : r.right;
        arm::JointSeries s{a.times, a.poses, &*model, opt.title.empty() ? model->name + ": joint angles against time" : opt.title};
        svg = arm::joint_series_svg(s);
    } else {
        std::optional<arm::Model> left_model;
        auto sc = pose_scene(opt, r, *model, calib, left_model);
        if (!sc) return armcli::kExitUsage;
        svg = arm::pose_views_svg(*sc);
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
