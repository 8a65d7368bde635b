#include "cli.hpp"

#include <fmt/ranges.h>
#include <poll.h>
#include <unistd.h>

#include <cerrno>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <system_error>

#include <fmt/ranges.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "arm/base/units.hpp"
#include "arm/kinematics/chain.hpp"
#include "arm/urdf/urdf_read.hpp"

namespace armcli {

std::string version_string(std::string_view tool) {
    return fmt::format("{} (armkit) {}", tool, ARMKIT_VERSION);
}

void configure_app(CLI::App& app, std::string_view tool) {
    app.set_version_flag("--version", version_string(tool), "Print the version and exit");
    app.footer(fmt::format("{}\nSee {}(1): man {}", exit_status_footer(tool), tool, tool));
    app.get_formatter()->column_width(30);
}

int parse(CLI::App& app, int argc, char** argv) {
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
        fmt::print(stderr, "{}: {} (run '{} --help')\n", app.get_name(), e.what(), app.get_name());
        return kExitUsage;
    }
    return -1;
}

void add_link_options(CLI::App& app, int& retries, double& latency_ms, bool& echo) {
    static constexpr arm::NumberRange kLatencyMs{0, 10000, "ms"};
    app.add_option("--retries", retries, "Resend a packet N times after a timeout or a corrupt reply")
        ->check(CLI::Range(0, 100))->type_name("N")->capture_default_str();
    app.add_option("--latency-ms", latency_ms,
                   "Latency margin added to every reply timeout [ms]; FTDI USB adapters hold bytes up to their "
                   "latency timer (16 ms by default)")
        ->check(in_range(kLatencyMs))->type_name("MS")->capture_default_str();
    app.add_flag("--echo", echo, "The adapter echoes what it sends (some RS-485 converters): skip and check the echo");
}

CLI::Validator in_range(const arm::NumberRange& range) {
    return CLI::Validator(
        [range](std::string& text) {
            double value = 0;
            return arm::parse_in_range("", text, range, value).value_or(std::string());
        },
        "in " + range.str());
}

namespace {

void add_model_option(CLI::App& app, ModelOptions& opts, const std::string& description) {
    opts.option = app.add_option("-m,--model", opts.model, description)->type_name("NAME|FILE");
    app.add_flag("--list-models", opts.list_models,
                 "Print the built-in models, one a line: name, joints (+ gripper), protocol, IK "
                 "(closed form or numeric), description; and exit");
}

}  // namespace

void add_model_options(CLI::App& app, ModelOptions& opts) {
    add_model_option(app, opts,
                     fmt::format("Arm model: a built-in name ({}) or "
                                 "a TOML model file; default ${}, else {}",
                                 fmt::join(arm::builtin_model_names(), ", "), kModelVariable,
                                 opts.model.empty() ? "none (both protocols, ids as ids)" : opts.model));
}

void add_urdf_model_options(CLI::App& app, ModelOptions& opts) {
    opts.urdf = true;
    add_model_option(app, opts,
                     fmt::format("Arm model: a built-in name (see --list-models), a TOML model file, or a URDF "
                                 "file (NAME.urdf) with --tip; default ${}, else {}",
                                 kModelVariable, opts.model));
    app.add_option("--tip", opts.tip, "A URDF model: the link whose frame is the tool (one of its leaf links)")
        ->type_name("LINK");
    app.add_option("--base", opts.base, "A URDF model: the link the chain starts from (default its root link)")
        ->type_name("LINK");
}

bool is_urdf_path(std::string_view name) { return name.size() > 5 && name.substr(name.size() - 5) == ".urdf"; }

arm::Model urdf_model(const std::string& path, const std::string& base, const std::string& tip) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    if (!in || in.bad()) throw arm::ModelError(path, 0, "", fmt::format("{}: cannot read the URDF file", path));
    const std::string xml = text.str();
    const arm::UrdfLinks links = arm::urdf_links(xml, path);
    if (tip.empty())
        throw arm::ModelError(path, 0, "tip",
                              fmt::format("{}: a URDF model needs --tip LINK, the tool's link: one of its leaf links {}",
                                          path, fmt::join(links.leaves, ", ")));
    const std::string from = base.empty() ? links.root : base;
    const std::filesystem::path p(path);
    return arm::model_of_chain(arm::chain_from_urdf(xml, from, tip, path), p.stem().string(),
                               fmt::format("the chain of {} from link {} to link {}", p.filename().string(), from, tip));
}

ModelChoice model_choice(const ModelOptions& opts) {
    if (opts.option && opts.option->count() > 0) return {opts.model, false};
    const char* value = std::getenv(kModelVariable);
    if (value && *value) return {value, true};
    return {opts.model, false};
}

bool model_named(const ModelOptions& opts) {
    return (opts.option && opts.option->count() > 0) || model_choice(opts).from_variable;
}

std::string model_dof_text(const arm::Model& model) {
    return fmt::format("{} joints{}", arm::joint_count(model), model.has_gripper ? " + gripper" : "");
}

std::string_view model_ik_text(const arm::Model& model) {
    return arm::has_thesis_structure(model) ? "closed form" : "numeric";
}

void print_model_list(std::FILE* out) {
    for (auto& name : arm::builtin_model_names()) {
        const arm::Model m = *arm::builtin_model(name);
        fmt::print(out, "{:<18} {:<18} {:<11} {:<12} {}\n", name, model_dof_text(m), arm::to_string(m.protocol),
                   model_ik_text(m), m.description);
    }
}

std::string urdf_refusal(std::string_view tool, const std::string& path, ModelNeed need) {
    std::string why;
    switch (need) {
        case ModelNeed::thesis:
            why = fmt::format("{} needs the thesis's joint structure with its gripper and calibration, which a URDF "
                              "(links and joints only) does not give: use a built-in model or a TOML model file",
                              tool);
            break;
        case ModelNeed::records: why = fmt::format("{} reads a URDF only as --model, with --tip", tool); break;
        case ModelNeed::any:
        case ModelNeed::bus:
            why = fmt::format("a URDF names no servos (no ids, protocol or baud rate), which {} needs for the "
                              "arm's bus: use a built-in model or a TOML model file with the joints' actuators",
                              tool);
            break;
    }
    return fmt::format("{}: {} reads no URDF model here: {} (arm-fk, arm-ik, arm-traj and arm-plot read a URDF "
                       "with --model and --tip)",
                       path, tool, why);
}

std::optional<arm::Model> load_model(std::string_view tool, const std::string& name_or_path, ModelNeed need) {
    try {
        if (is_urdf_path(name_or_path)) throw arm::ModelError(name_or_path, 0, "", urdf_refusal(tool, name_or_path, need));
        return arm::resolve_model(name_or_path);
    } catch (const arm::ModelError& e) {
        fmt::print(stderr, "{}: {}\n", tool, e.what());
        return std::nullopt;
    }
}

std::optional<arm::Model> load_model(std::string_view tool, const ModelOptions& opts, ModelNeed need) {
    const ModelChoice choice = model_choice(opts);
    if (opts.urdf && is_urdf_path(choice.name)) {
        try {
            return urdf_model(choice.name, opts.base, opts.tip);
        } catch (const arm::ModelError& e) {
            fmt::print(stderr, "{}: {}{}\n", tool, choice.from_variable ? "ARMKIT_MODEL: " : "", arm::printable_text(e.what()));
            return std::nullopt;
        }
    }
    if (!choice.from_variable) return load_model(tool, choice.name, need);
    try {
        if (is_urdf_path(choice.name)) return load_model(tool, choice.name, need);
        return arm::resolve_model(choice.name);
    } catch (const arm::ModelError& e) {
        fmt::print(stderr, "{}: {}: {}\n", tool, kModelVariable, e.what());
        return std::nullopt;
    }
}

std::string model_refusal(const arm::Model& model, ModelNeed need) {
    switch (need) {
        case ModelNeed::any: return {};
        case ModelNeed::thesis:
            if (arm::has_thesis_structure(model)) return {};
            return fmt::format("model {} is not of the thesis's joint structure, which this tool needs ({})",
                               model.name, arm::thesis_structure_problem(model));
        case ModelNeed::records:
            // Motion records carry joint angles [deg]: a slide's mm have no place in them.
            for (int j = 0; j < arm::joint_count(model); ++j)
                if (model.joints[static_cast<size_t>(j)].type == arm::JointType::prismatic)
                    return fmt::format("motion-command records carry joint angles; joint[{}] of model {} is "
                                       "prismatic, which this tool does not support",
                                       j + 1, model.name);
            return {};
        case ModelNeed::bus: return arm::bus_motion_problem(model);
    }
    return {};
}

bool refuse_model(std::string_view tool, const arm::Model& model, ModelNeed need) {
    const std::string why = model_refusal(model, need);
    if (why.empty()) return false;
    fmt::print(stderr, "{}: {}\n", tool, arm::printable_text(why));
    return true;
}

std::optional<arm::Model> model_prelude(std::string_view tool, const ModelOptions& opts,
                                        int& exit_status, ModelNeed need) {
    if (opts.list_models) {
        print_model_list(stdout);
        exit_status = kExitOk;
        return std::nullopt;
    }
    auto model = load_model(tool, opts, need);
    if (!model) {
        exit_status = kExitUsage;
        return model;
    }
    if (refuse_model(tool, *model, need)) {
        exit_status = kExitUsage;
        return std::nullopt;
    }
    return model;
}

std::string joint_record_text(const arm::Model& model) {
    const int n = arm::joint_count(model);
    bool prismatic = false;
    std::string names;
    for (int i = 0; i < n; ++i) {
        names += fmt::format(" q{}", i + 1);
        prismatic |= model.joints[static_cast<size_t>(i)].type == arm::JointType::prismatic;
    }
    return fmt::format("{} joint {}{}{}", n, prismatic ? "values" : n == 1 ? "angle" : "angles", names,
                       prismatic ? ", mm for a prismatic joint" : "");
}

arm::JointVector joint_values(const arm::Model& model, const std::vector<double>& values, bool rad) {
    const int n = std::min(arm::joint_count(model), static_cast<int>(values.size()));
    arm::JointVector q(n);
    for (int i = 0; i < n; ++i) {
        const bool mm = model.joints[static_cast<size_t>(i)].type == arm::JointType::prismatic;
        const double v = values[static_cast<size_t>(i)];
        q[i] = mm || rad ? v : arm::deg_to_rad(v);
    }
    return q;
}

double joint_value_out(const arm::Model& model, int joint, double q, bool rad) {
    const bool mm = model.joints[static_cast<size_t>(joint)].type == arm::JointType::prismatic;
    return mm || rad ? q : arm::rad_to_deg(q);
}

void add_format_options(CLI::App& app, FormatOptions& opts, bool with_rad) {
    app.add_flag("--json", opts.json, "Write JSON Lines, one object per record");
    if (with_rad) app.add_flag("--rad", opts.rad, "Angles in radians, in and out (default degrees)");
    app.add_option("--precision", opts.precision, "Decimals printed for mm and angles")
        ->capture_default_str()
        ->check(CLI::Range(0, 17));
}

void Reporter::bad_record(long line, std::string_view message) {
    ++rejected_;
    if (limit_.admit()) fmt::print(stderr, "{}: {}\n", tool_, arm::records::line_error(line, message));
}

void Reporter::set_stream(std::string name) {
    end_stream();
    stream_ = std::move(name);
}

void Reporter::end_stream() {
    if (auto summary = limit_.end_stream(stream_)) error(*summary);
}

void Reporter::error(std::string_view message) const {
    fmt::print(stderr, "{}: {}\n", tool_, arm::printable_text(message));
}

bool Output::flush() {
    if (failed_) return false;
    if (buf_.size() == 0) return true;
    size_t wrote = std::fwrite(buf_.data(), 1, buf_.size(), out_);
    bool ok = wrote == buf_.size() && std::fflush(out_) == 0;
    buf_.clear();
    return ok;
}

arm::records::LineReader stdin_line_reader(Output* out) {
    return arm::records::LineReader([out](char* into, size_t size, bool& failed) -> size_t {
        if (out) {
            pollfd p{STDIN_FILENO, POLLIN, 0};
            if (::poll(&p, 1, 0) == 0) out->flush_before_waiting();  // nothing ready: it will wait
        }
        for (;;) {
            const ssize_t got = ::read(STDIN_FILENO, into, size);
            if (got >= 0) return static_cast<size_t>(got);
            if (errno == EINTR) continue;
            failed = true;
            return 0;
        }
    });
}

void append_number(fmt::memory_buffer& buf, double value, int precision) {
    // Values that round to zero print as 0, not -0.
    static constexpr double kScale[] = {1e0, 1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,
                                        1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17};
    const double scale =
        precision >= 0 && precision < 18 ? kScale[precision] : std::pow(10.0, precision);
    if (std::abs(value) * scale < 0.5) value = 0.0;
    // std::to_chars prints the correctly rounded decimal, as fmt's "{:.Nf}" does, without parsing
    // a format string per number (the tools print millions of them).
    char text[400];  // fixed notation of any double: up to 309 integer digits, the fraction
    const auto [end, ec] =
        std::to_chars(text, text + sizeof text, value, std::chars_format::fixed, precision);
    if (ec == std::errc()) {
        buf.append(text, end);
    } else {
        fmt::format_to(std::back_inserter(buf), "{:.{}f}", value, precision);
    }
}

void append_json_string(fmt::memory_buffer& buf, std::string_view s) {
    buf.push_back('"');
    for (char c : s) {
        switch (c) {
            case '"': fmt::format_to(std::back_inserter(buf), "\\\""); break;
            case '\\': fmt::format_to(std::back_inserter(buf), "\\\\"); break;
            case '\n': fmt::format_to(std::back_inserter(buf), "\\n"); break;
            case '\t': fmt::format_to(std::back_inserter(buf), "\\t"); break;
            default:
                if (static_cast<unsigned char>(c) < 0x20)
                    fmt::format_to(std::back_inserter(buf), "\\u{:04x}", c);
                else
                    buf.push_back(c);
        }
    }
    buf.push_back('"');
}

}  // namespace armcli
