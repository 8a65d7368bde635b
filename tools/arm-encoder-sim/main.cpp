// arm-encoder-sim: what a joint's quadrature encoder and its decoders do during a motion
// (thesis 4.1). Parse options, build the drive and the motion, stream the edges through the
// decoders and the chosen writers, print a summary. See arm-encoder-sim(1).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "arm/sim/encoder.hpp"
#include "arm/sim/vcd.hpp"
#include "cli.hpp"
#include "records.hpp"

namespace {

constexpr const char* kTool = "arm-encoder-sim";

// The ranges of the options (docs/cli.md "Numbers"); the work of a run is bounded apart
// (arm::kMaxEncoderWork, arm::kMaxEncoderLines).
constexpr arm::NumberRange kGear{0.01, 1e5, {}};
constexpr arm::NumberRange kMotorRpm = arm::above(0, 1e5, "rpm");
constexpr arm::NumberRange kRpm{-kMotorRpm.hi, kMotorRpm.hi, "rpm"};
constexpr arm::NumberRange kDurationS = arm::above(0, 1e6, "s");
constexpr arm::NumberRange kSpeedDegS = arm::above(0, 1e6, "deg/s");
constexpr arm::NumberRange kAccelDegS2 = arm::above(0, 1e8, "deg/s^2");
constexpr arm::NumberRange kRateHz = arm::above(0, 1e9, "Hz");
constexpr arm::NumberRange kGlitchRate{0, 1e9, "1/s"};
constexpr arm::NumberRange kPhaseErrorDeg{-80, 80, "deg"};
constexpr arm::NumberRange kStepUs = arm::above(0, 1e6, "us");

// Why a run would take too long or write too much: each count of its work against its bound,
// with the options that lower it; nullopt when the run is within them.
std::optional<std::string> too_much_work(const arm::EncoderWork& w, double csv_rows, double edge_lines) {
    struct Count {
        double n, bound;
        const char* what;
        const char* how;
    };
    const Count counts[] = {
        {w.steps, arm::kMaxEncoderWork, "time steps", "a larger --step-us or a shorter motion"},
        {w.edges, arm::kMaxEncoderWork, "encoder edges", "a shorter motion, a lower --rpm or --gear"},
        {w.glitches, arm::kMaxEncoderWork, "glitches", "a lower --glitch-rate or a shorter motion"},
        {w.samples, arm::kMaxEncoderWork, "decoder samples", "a lower --sample-rate or a shorter motion"},
        {csv_rows, arm::kMaxEncoderLines, "CSV rows", "a lower --csv-rate, a shorter motion or --counts-only"},
        {edge_lines, arm::kMaxEncoderLines, "edge or VCD lines", "a shorter motion or --counts-only"},
    };
    for (const Count& c : counts)
        if (!(c.n <= c.bound))  // NaN counts as too much
            return fmt::format("the run needs {:.3g} {}, more than the {:.0e} one run does; ask for "
                               "fewer: {}",
                               c.n, c.what, c.bound, c.how);
    return std::nullopt;
}

struct Options {
    armcli::ModelOptions model{"dc-arm", false};
    std::string joint = "shoulder-pitch";
    std::string encoder;
    double gear = 0, motor_rpm = 0;
    double rpm = 0;
    bool rpm_set = false;
    double duration = 1.0;
    std::vector<double> move;
    double speed = 0, accel = 0;
    std::string profile;
    std::string decoders = "x1,x2,x4,thesis,sampled";
    double sample_rate = 0;
    std::string csv, vcd, edges;
    double csv_rate = 0;
    bool counts_only = false;
    double glitch_rate = 0, phase_error = 0;
    uint64_t seed = 1;
    double step_us = 0;
    bool json = false;
    int precision = 3;
};

// A profile file: "t_ms angle_deg" per line; '#' comments, blank lines skipped.
bool read_profile(const std::string& path, std::vector<std::pair<double, double>>& pts, armcli::Reporter& rep) {
    std::ifstream in(path);
    if (!in) {
        rep.error(fmt::format("cannot open profile {}", path));
        return false;
    }
    std::string line;
    long n = 0;
    std::vector<double> v;
    while (std::getline(in, line)) {
        ++n;
        auto rec = armcli::strip_comment(line);
        if (rec.find_first_not_of(" \t\r") == std::string_view::npos) continue;
        if (auto err = armcli::parse_numbers(rec, v)) {
            rep.bad_record(n, fmt::format("{} (expected 't_ms angle_deg')", *err));
            return false;
        }
        if (v.size() != 2) {
            rep.bad_record(n, fmt::format("{} numbers (expected 2: t_ms angle_deg)", v.size()));
            return false;
        }
        auto bad = arm::range_error("t_ms", v[0], arm::records::kTimeMs);
        if (!bad) bad = arm::range_error("angle_deg", v[1], arm::records::kAngleDeg);
        if (bad) {
            rep.bad_record(n, *bad);
            return false;
        }
        const double t = v[0] / 1000.0;
        if (!pts.empty() && t <= pts.back().first) {
            rep.bad_record(n, fmt::format("time {} ms is not after the previous line (expected increasing t_ms)", v[0]));
            return false;
        }
        pts.emplace_back(t, v[1]);
    }
    if (pts.size() < 2) {
        rep.error(fmt::format("{}: {} point(s) (expected at least 2 lines 't_ms angle_deg')", path, pts.size()));
        return false;
    }
    return true;
}

// Writes what the VCD writer holds to f (stdio buffers it), after every edge: the VCD may share
// standard output with the CSV and the edge lines, in time order.
void drain_vcd(arm::EncoderVcd& vcd, std::FILE* f) {
    std::fwrite(vcd.text().data(), 1, vcd.text().size(), f);
    vcd.clear();
}

struct Files {
    std::FILE* csv = nullptr;
    std::FILE* vcd = nullptr;
    std::FILE* edges = nullptr;
    ~Files() {
        for (auto* f : {csv, vcd, edges})
            if (f && f != stdout) std::fclose(f);
    }
};

std::FILE* open_out(const std::string& path, armcli::Reporter& rep) {
    if (path == "-") return stdout;
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (!f) rep.error(fmt::format("cannot write {}", path));
    return f;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Simulate a joint's quadrature encoder: edges, A/B/index samples, VCD, and the counts of "
                 "ideal x1/x2/x4, the thesis's CW/CCW 16-bit counters, and a sampled software decoder.",
                 kTool};
    armcli::configure_app(app, kTool);
    Options o;
    armcli::add_model_options(app, o.model);
    app.add_option("--joint", o.joint, "Joint of the model whose motor, gear and encoder are used")->capture_default_str();
    app.add_option("--encoder", o.encoder, "Encoder type instead of the joint's: HEDS-5500 or IE2-512");
    app.add_option("--gear", o.gear, "Gear ratio instead of the joint's (motor turns per joint turn)")->check(armcli::in_range(kGear));
    app.add_option("--motor-rpm", o.motor_rpm, "Motor no-load speed instead of the joint's [rpm]")->check(armcli::in_range(kMotorRpm));
    auto* rpm = app.add_option("--rpm", o.rpm, "Motion: constant motor speed [rpm], signed")->check(armcli::in_range(kRpm));
    app.add_option("--duration", o.duration, "Length of a --rpm motion [s]")->capture_default_str()->check(armcli::in_range(kDurationS));
    auto* move = app.add_option("--move", o.move, "Motion: trapezoidal move from FROM to TO [joint deg]")->expected(2)->type_name("FROM TO")->check(armcli::in_range(arm::records::kAngleDeg));
    app.add_option("--speed", o.speed, "Speed limit of --move [joint deg/s] (default: the motor's no-load speed)")->check(armcli::in_range(kSpeedDegS));
    app.add_option("--accel", o.accel, "Acceleration of --move [joint deg/s^2] (default: reach the speed in 50 ms)")->check(armcli::in_range(kAccelDegS2));
    auto* prof = app.add_option("--profile", o.profile, "Motion: a file of 't_ms angle_deg' lines, linear in between");
    rpm->excludes(move)->excludes(prof);
    move->excludes(prof);
    app.add_option("--decoder", o.decoders, "Decoders to report, comma-separated: x1,x2,x4,thesis,sampled")->capture_default_str();
    app.add_option("--sample-rate", o.sample_rate, "Sampled decoder's rate [Hz] (default twice the peak edge rate)")->check(armcli::in_range(kRateHz));
    app.add_option("--csv", o.csv, "Write sampled A,B,index as CSV (t_s,A,B,Z) to FILE ('-' = stdout)");
    app.add_option("--csv-rate", o.csv_rate, "CSV sample rate [Hz] (default the --sample-rate)")->check(armcli::in_range(kRateHz));
    app.add_option("--vcd", o.vcd, "Write a VCD (A, B, Z, CW, CCW; GTKWave, PulseView, sigrok-cli) to FILE");
    app.add_option("--edges", o.edges, "Write one line per edge, 't_s channel level', to FILE ('-' = stdout)");
    app.add_flag("--counts-only", o.counts_only, "Count only: no CSV, VCD or edge output (fastest)");
    app.add_option("--glitch-rate", o.glitch_rate, "Random 50 ns glitches on A or B [per s]")->check(armcli::in_range(kGlitchRate));
    app.add_option("--phase-error-deg", o.phase_error, "B's error from 90 electrical degrees behind A [deg]")->check(armcli::in_range(kPhaseErrorDeg));
    app.add_option("--seed", o.seed, "Seed of the glitch generator")->capture_default_str();
    app.add_option("--step-us", o.step_us, "Time step following the motion [us] (default 10; 1000 for --rpm)")->check(armcli::in_range(kStepUs));
    app.add_flag("--json", o.json, "Write the summary as one JSON object");
    app.add_option("--precision", o.precision, "Decimals printed")->capture_default_str()->check(CLI::Range(0, 17));
    if (int rc = armcli::parse(app, argc, argv); rc >= 0) return rc;
    int status = 0;
    auto model = armcli::model_prelude(kTool, o.model, status, armcli::ModelNeed::bus);
    if (!model) return status;
    armcli::Reporter rep(kTool);
    auto drive = arm::drive_of_joint(*model, o.joint);
    if (!drive) {
        rep.error(arm::no_drive_message(*model, o.joint));
        return armcli::kExitUsage;
    }
    if (!o.encoder.empty()) {
        auto t = arm::find_encoder(o.encoder);
        if (!t) {
            rep.error(fmt::format("unknown encoder '{}' (expected HEDS-5500 or IE2-512)", o.encoder));
            return armcli::kExitUsage;
        }
        drive->encoder = *t;
    }
    if (o.gear > 0) drive->gear_ratio = o.gear;
    if (o.motor_rpm > 0) drive->motor_rpm = o.motor_rpm;

    const double full_deg_s = drive->motor_rpm / 60.0 * 360.0 / drive->gear_ratio;
    arm::Motion m;
    if (!o.move.empty()) {
        double v = o.speed > 0 ? o.speed : full_deg_s;
        if (v <= 0) {
            rep.error("--move needs --speed: the drive has no motor speed");
            return armcli::kExitUsage;
        }
        m = arm::trapezoid_move(o.move[0], o.move[1], v, o.accel > 0 ? o.accel : v / 0.05);
    } else if (!o.profile.empty()) {
        m.kind = arm::Motion::Kind::profile;
        if (!read_profile(o.profile, m.points, rep)) return rep.rejected() ? armcli::kExitBadRecord : armcli::kExitUsage;
        m.duration_s = m.points.back().first;
    } else {
        double r = rpm->count() ? o.rpm : drive->motor_rpm;
        m = arm::constant_rpm(r, drive->gear_ratio, o.duration);
    }
    const double step = o.step_us > 0 ? o.step_us * 1e-6 : (m.kind == arm::Motion::Kind::constant_rpm ? 1e-3 : 10e-6);

    auto sum = arm::summarize(*drive, m);
    const double sample_rate = o.sample_rate > 0 ? o.sample_rate : std::max(1.0, 2.0 * sum.peak_edge_rate_hz);
    arm::Impairments imp;
    imp.glitch_rate_hz = o.glitch_rate;
    imp.phase_error_deg = o.phase_error;
    imp.seed = o.seed;

    const double csv_rate = o.csv_rate > 0 ? o.csv_rate : sample_rate;
    const bool writes = !o.counts_only;
    const arm::EncoderWork work = arm::encoder_work(m, *drive, imp, step, sample_rate);
    if (auto e = too_much_work(work, writes && !o.csv.empty() ? csv_rate * m.duration_s : 0,
                               writes && (!o.edges.empty() || !o.vcd.empty()) ? work.edges + 2 * work.glitches : 0)) {
        rep.error(*e);
        return armcli::kExitUsage;
    }
    Files files;
    if (!o.counts_only) {
        if (!o.csv.empty() && !(files.csv = open_out(o.csv, rep))) return armcli::kExitIo;
        if (!o.vcd.empty() && !(files.vcd = open_out(o.vcd, rep))) return armcli::kExitIo;
        if (!o.edges.empty() && !(files.edges = open_out(o.edges, rep))) return armcli::kExitIo;
    }
    const arm::QuadState s0 = arm::start_state(m, *drive, imp);
    std::unique_ptr<arm::EncoderVcd> vcd;
    if (files.vcd) {
        vcd = std::make_unique<arm::EncoderVcd>(s0, arm::EncoderVcd::timescale_ns_for(imp));
        drain_vcd(*vcd, files.vcd);
    }
    if (files.csv) fmt::print(files.csv, "t_s,A,B,Z\n");
    const double csv_period = 1.0 / csv_rate;
    uint64_t csv_n = 0;
    uint8_t lv[3] = {s0.a, s0.b, s0.z};
    auto csv_until = [&](double t) {
        while (files.csv && static_cast<double>(csv_n) * csv_period < t) {
            fmt::print(files.csv, "{:.9f},{},{},{}\n", static_cast<double>(csv_n) * csv_period, lv[0], lv[1], lv[2]);
            ++csv_n;
        }
    };

    arm::DecoderBank bank(*drive, sample_rate);
    bank.start(s0);
    const uint64_t n = arm::generate_edges(m, *drive, imp, step, [&](const arm::Edge& e) {
        int before = static_cast<int>(bank.thesis().cw_pulses - bank.thesis().ccw_pulses);
        csv_until(e.t);
        bank.on_edge(e);
        lv[e.channel] = e.level;
        if (files.edges) fmt::print(files.edges, "{:.9f} {} {}\n", e.t, "ABZ"[e.channel], e.level);
        if (vcd) {
            int after = static_cast<int>(bank.thesis().cw_pulses - bank.thesis().ccw_pulses);
            vcd->edge(e, e.channel < 2 ? after - before : 0);
            drain_vcd(*vcd, files.vcd);
        }
    });
    csv_until(m.duration_s + 1e-12);
    if (vcd) {
        vcd->finish(m.duration_s);
        drain_vcd(*vcd, files.vcd);
    }
    bank.finish(m.duration_s);

    // The summary.
    auto has = [&](const char* d) { return ("," + o.decoders + ",").find(std::string(",") + d + ",") != std::string::npos; };
    const auto& id = bank.ideal();
    const auto& th = bank.thesis();
    const auto& sd = bank.sampled();
    const bool keeps_up = sd.illegal == 0 && sd.missed == 0;
    // Each figure: its key, its text, and (when it is no plain number or word) its JSON.
    struct Figure {
        std::string key, text, json;
    };
    std::vector<Figure> kv;
    auto add = [&](std::string key, std::string text, std::string json = "") {
        kv.push_back({std::move(key), std::move(text), std::move(json)});
    };
    auto num = [&](double v) {
        fmt::memory_buffer b;
        armcli::append_number(b, v, o.precision);
        return fmt::to_string(b);
    };
    add("joint", o.joint);
    add("encoder", drive->encoder.name);
    add("encoder_cpr", std::to_string(drive->encoder.cpr));
    add("gear_ratio", num(drive->gear_ratio));
    add("motor_rpm", num(drive->motor_rpm));
    add("duration_s", num(m.duration_s));
    add("counts_per_motor_rev", std::to_string(sum.counts_per_motor_rev));
    add("counts_per_joint_rev", std::to_string(std::llround(sum.counts_per_joint_deg * 360.0)));
    add("counts_per_joint_deg", num(sum.counts_per_joint_deg));
    add("resolution_deg", fmt::format("{:.{}g}", sum.resolution_deg, std::max(3, o.precision)));
    add("peak_edge_rate_hz", num(sum.peak_edge_rate_hz));
    add("full_speed_edge_rate_hz", num(sum.full_speed_edge_rate_hz));
    add("wrap16_time_s", num(sum.wrap_time_s));
    add("edges", std::to_string(n));
    if (has("x1")) add("x1", std::to_string(id.x1));
    if (has("x2")) add("x2", std::to_string(id.x2));
    if (has("x4")) add("x4", std::to_string(id.x4));
    if (has("thesis")) {
        add("thesis_cw_pulses", std::to_string(th.cw_pulses));
        add("thesis_ccw_pulses", std::to_string(th.ccw_pulses));
        add("thesis_cw_counter", std::to_string(th.cw));
        add("thesis_ccw_counter", std::to_string(th.ccw));
        add("thesis_cw_wraps", std::to_string(th.cw_wraps));
        add("thesis_ccw_wraps", std::to_string(th.ccw_wraps));
        add("thesis_net", std::to_string(th.net()));
        // Every wrap of either counter, in time order: a comma list ("-" for none), a JSON array.
        std::string w;
        for (size_t i = 0; i < th.wrap_times.size(); ++i) w += (i ? "," : "") + num(th.wrap_times[i]);
        add("thesis_wrap_times_s", w.empty() ? "-" : w, "[" + w + "]");
    }
    if (vcd) add("vcd_lost_pulses", std::to_string(vcd->lost_pulses()));
    if (has("sampled")) {
        add("sampled_rate_hz", num(sd.sample_rate_hz));
        add("sampled_count", std::to_string(sd.count));
        add("sampled_illegal", std::to_string(sd.illegal));
        add("sampled_missed", std::to_string(sd.missed));
        add("sampled_keeps_up", keeps_up ? "yes" : "no");
    }
    fmt::memory_buffer out;
    if (o.json) {
        out.push_back('{');
        for (size_t i = 0; i < kv.size(); ++i) {
            if (i) out.push_back(',');
            armcli::append_json_string(out, kv[i].key);
            out.push_back(':');
            const auto& v = kv[i].text;
            bool numeric = !v.empty() && v.find_first_not_of("-0123456789.e+") == std::string::npos && v != "-";
            if (!kv[i].json.empty())
                fmt::format_to(std::back_inserter(out), "{}", kv[i].json);
            else if (numeric)
                fmt::format_to(std::back_inserter(out), "{}", v);
            else
                armcli::append_json_string(out, v);
        }
        out.push_back('}');
        out.push_back('\n');
    } else {
        for (auto& f : kv) fmt::format_to(std::back_inserter(out), "{} {}\n", f.key, f.text);
    }
    std::fwrite(out.data(), 1, out.size(), stdout);
    return std::fflush(stdout) == 0 ? armcli::kExitOk : armcli::kExitIo;
}
