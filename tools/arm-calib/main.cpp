// arm-calib: fits the camera-to-base transform from point pairs (Umeyama) and writes it as a
// calibration file; or fits per-joint zero offsets from commanded and measured joint angles.
#include <algorithm>
#include <fstream>

#include "arm/kinematics/calibration_fit.hpp"
#include "arm/kinematics/fk.hpp"
#include "arm/model/calibration.hpp"
#include "calibration_cli.hpp"
#include "cli.hpp"
#include "record_loop.hpp"
#include "records.hpp"

namespace {

// --min-spread [mm]: a micrometre is still far above the rounding of millimetre coordinates.
constexpr arm::NumberRange kMinSpreadMm{0.001, arm::records::kLengthMm.hi, "mm"};

struct Options {
    armcli::ModelOptions model;
    std::string output, obstacles_from, name;
    double min_spread = 1.0;
    bool rad = false;
    int precision = 3;
};

// Why the numbers of a record are not acceptable: the first `mm` values are lengths, the others
// joint angles (docs/cli.md "Numbers").
std::optional<std::string> values_outside(const std::vector<double>& v, size_t mm, bool rad) {
    const size_t n = std::min(mm, v.size());
    if (auto e = arm::records::values_outside(std::span(v).first(n), arm::records::kLengthMm)) return e;
    if (auto e = arm::records::values_outside(std::span(v).subspan(n), arm::records::angle_range(rad)))
        return e;
    return std::nullopt;
}

// Reads every record of standard input as numbers, the first lengths_of(count) of each lengths
// and the others angles; stops at the first bad one.
bool read_all(armcli::Reporter& report, std::vector<std::vector<double>>& rows, std::vector<long>& lines,
              const std::vector<size_t>& counts, const std::string& expected,
              size_t (*lengths_of)(size_t count), bool rad) {
    std::vector<double> v;
    bool all_good = true;
    const bool read = armcli::read_records(report, {}, [&](std::string_view rec, long line) {
        if (auto e = armcli::parse_numbers(rec, v)) {
            report.bad_record(line, *e + " (expected " + expected + ")");
            all_good = false;
        } else if (auto r = values_outside(v, lengths_of(v.size()), rad)) {
            report.bad_record(line, *r + " (expected " + expected + ")");
            all_good = false;
        } else if (std::find(counts.begin(), counts.end(), v.size()) == counts.end()) {
            report.bad_record(line, fmt::format("{} numbers (expected {})", v.size(), expected));
            all_good = false;
        }
        if (!all_good) return false;
        rows.push_back(v);
        lines.push_back(line);
        return true;
    });
    return read && all_good;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{
        "Calibrates the camera to an arm. 'fit' reads point pairs, one a line: 'cx cy cz bx by "
        "bz' (a point in camera mm and the same point in base mm) or 'cx cy cz q1 q2 q3 q4 q5' "
        "(the base point is FK of the joints, e.g. while the gripper touches a marker the cameras "
        "see); needs 3 or more pairs not on one line. It fits the rigid transform (Eigen's "
        "Umeyama, no scale) and writes a calibration file with the residual of every pair and "
        "the RMS as comments. 'offsets' reads 'c1..c5 m1..m5' (commanded and measured joint "
        "angles) and prints each joint's zero offset (measured = commanded + offset), its "
        "scatter, and the corrected zero_units for the model file.",
        "arm-calib"};
    armcli::configure_app(app, "arm-calib");
    app.require_subcommand(1);
    app.fallthrough();  // common options may follow the subcommand: arm-calib fit --model dc-arm
    Options opt;
    armcli::add_model_options(app, opt.model);
    // --list-models needs no subcommand: it lists while the options are parsed, before CLI11
    // checks for the required subcommand, and ends the run as --help does.
    app.get_option("--list-models")->each([](const std::string&) {
        armcli::print_model_list(stdout);
        throw CLI::Success();
    });
    app.add_flag("--rad", opt.rad, "Joint angles in radians, in and out (default degrees)");
    app.add_option("--precision", opt.precision, "Decimals printed")->capture_default_str()->check(CLI::Range(0, 17));
    CLI::App* fit = app.add_subcommand("fit", "Fit the camera-to-base transform from point pairs");
    fit->add_option("-o,--output", opt.output, "Write the calibration file here instead of standard output")->type_name("FILE");
    fit->add_option("--obstacles-from", opt.obstacles_from,
                    "Copy the obstacles from this calibration file (default: the model's built-in default)")
        ->type_name("FILE");
    fit->add_option("--name", opt.name, "The calibration's name (default: MODEL-fitted)");
    fit->add_option("--min-spread", opt.min_spread, "Reject pairs within this RMS distance of a line [mm]")
        ->capture_default_str()->check(armcli::in_range(kMinSpreadMm));
    CLI::App* offsets = app.add_subcommand("offsets", "Fit per-joint zero offsets from commanded and measured angles");
    if (int rc = armcli::parse(app, argc, argv); rc >= 0) return rc;
    const char* tool = "arm-calib";
    int status = 0;
    auto model = armcli::model_prelude(tool, opt.model, status, armcli::ModelNeed::thesis);
    if (!model) return status;
    armcli::Reporter report(tool);
    auto angle = [&](double v) { return opt.rad ? v : arm::deg_to_rad(v); };
    std::vector<std::vector<double>> rows;
    std::vector<long> lines;

    if (offsets->parsed()) {
        if (!read_all(report, rows, lines, {10}, "commanded c1..c5 then measured m1..m5",
                      [](size_t) -> size_t { return 0; }, opt.rad)) return armcli::kExitBadRecord;
        std::vector<arm::JointVector> cmd, meas;
        for (auto& r : rows) {
            arm::JointVector c(arm::kThesisJointCount), m(arm::kThesisJointCount);
            for (int j = 0; j < arm::kThesisJointCount; ++j) {
                c[j] = angle(r[j]);
                m[j] = angle(r[j + arm::kThesisJointCount]);
            }
            cmd.push_back(c);
            meas.push_back(m);
        }
        arm::JointOffsetFit f = arm::fit_joint_offsets(cmd, meas);
        if (!f.ok) {
            report.error(f.message);
            return armcli::kExitBadRecord;
        }
        const int p = opt.precision;
        const char* unit = opt.rad ? "rad" : "deg";
        fmt::print("# arm-calib offsets: {} samples of {}; measured = commanded + offset.\n"
                   "# To correct, command (wanted - offset), or put zero_units in the model file.\n",
                   f.samples, model->name);
        fmt::print("# joint  name  offset_{0}  rms_{0}  zero_units  (was)\n", unit);
        for (int j = 0; j < arm::kThesisJointCount; ++j) {
            const arm::Actuator& a = model->joints[j].actuator;
            const double off_deg = arm::rad_to_deg(f.offset[j]);
            // Raw r moves the joint to (r - zero)/(dir·u) + offset: shifting zero by dir·u·offset
            // cancels it (for the first device; a tandem pair shifts each by its direction).
            const double zero = a.zero_units + a.devices[0].direction * a.units_per_degree * off_deg;
            fmt::print("{} {} {:.{}f} {:.{}f} {:.{}f} ({:.{}f})\n", j + 1, model->joints[j].name,
                       opt.rad ? f.offset[j] : off_deg, p, opt.rad ? f.rms_residual[j] : arm::rad_to_deg(f.rms_residual[j]),
                       p, zero, p, a.zero_units, p);
        }
        return armcli::kExitOk;
    }

    // fit
    if (!read_all(report, rows, lines, {6, 8}, "'cx cy cz bx by bz' or 'cx cy cz q1 q2 q3 q4 q5'",
                  [](size_t count) -> size_t { return count == 6 ? 6 : 3; }, opt.rad))
        return armcli::kExitBadRecord;
    std::vector<Eigen::Vector3d> cam, base;
    for (auto& r : rows) {
        cam.emplace_back(r[0], r[1], r[2]);
        if (r.size() == 6) {
            base.emplace_back(r[3], r[4], r[5]);
        } else {
            arm::JointVector q(arm::kThesisJointCount);
            for (int j = 0; j < arm::kThesisJointCount; ++j) q[j] = angle(r[3 + j]);
            base.push_back(arm::fk_position(*model, q));
        }
    }
    arm::RigidFit f = arm::fit_rigid_transform(cam, base, opt.min_spread);
    if (f.status != arm::FitStatus::ok) {
        report.error(f.message);
        return armcli::kExitBadRecord;
    }
    arm::Calibration c;
    if (!opt.obstacles_from.empty() || arm::builtin_calibration(model->name)) {
        auto src = armcli::load_calibration(tool, opt.obstacles_from, *model);
        if (!src) return armcli::kExitUsage;
        c.obstacles = src->obstacles;
    }
    c.name = opt.name.empty() ? model->name + "-fitted" : opt.name;
    c.model = model->name;
    c.note = fmt::format("Fitted by arm-calib from {} point pairs, RMS residual {:.3f} mm. Obstacles copied from {}.",
                         cam.size(), f.rms,
                         opt.obstacles_from.empty() ? (c.obstacles.empty() ? "nowhere (none)" : "the built-in default (ASSUMED sizes)")
                                                    : opt.obstacles_from);
    c.camera_to_base = f.transform;
    std::string text = arm::calibration_to_toml(c);
    text += fmt::format("\n# Residuals |T * camera - base| per pair (mm), by input line:\n");
    for (size_t i = 0; i < f.residuals.size(); ++i)
        text += fmt::format("#   line {}: {:.{}f}\n", lines[i], f.residuals[i], opt.precision);
    text += fmt::format("# RMS: {:.{}f} mm over {} pairs\n", f.rms, opt.precision, f.residuals.size());
    if (opt.output.empty()) {
        fmt::print("{}", text);
        if (std::fflush(stdout) != 0) return armcli::kExitIo;
    } else {
        std::ofstream out(opt.output, std::ios::binary);
        out << text;
        if (!out) {
            report.error(fmt::format("cannot write '{}'", opt.output));
            return armcli::kExitIo;
        }
    }
    fmt::print(stderr, "arm-calib: {} pairs, RMS residual {:.{}f} mm, largest {:.{}f} mm\n", f.residuals.size(), f.rms,
               opt.precision, *std::max_element(f.residuals.begin(), f.residuals.end()), opt.precision);
    return armcli::kExitOk;
}
