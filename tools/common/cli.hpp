// What every armkit tool shares: the common options of docs/cli.md, option-parse errors as exit 2,
// the model lookup, the "TOOL: line N: ..." messages, and buffered output.
#pragma once

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <string>
#include <string_view>

#include "arm/base/number_range.hpp"
#include "arm/model/model.hpp"
#include "arm/records/error_limit.hpp"
#include "arm/records/line_reader.hpp"
#include "exit_codes.hpp"

namespace armcli {

//! "armkit 0.1.0": what --version prints after the tool's name.
std::string version_string(std::string_view tool);

//! A CLI11 app with armkit's conventions: --version, the description, the footer listing the
//! exit statuses the tool can return (tool_exit_statuses) and pointing at the man page, and
//! positional negative numbers accepted as record values.
void configure_app(CLI::App& app, std::string_view tool);

//! Parses argv; on --help/--version prints and returns 0, on a bad option prints
//! "TOOL: what (run 'TOOL --help')" and returns 2; returns -1 when the tool should go on.
int parse(CLI::App& app, int argc, char** argv);

//! The check of every number option (docs/cli.md "Numbers"): the value is a finite number
//! within `range`, else parsing fails with "--OPT: 'TEXT' is not a number in RANGE" (exit 2).
//! --help shows the range after the option's type.
CLI::Validator in_range(const arm::NumberRange& range);

//! How a tool that talks to devices on a line waits for them (arm-send, arm-servo): --retries,
//! --latency-ms (the margin for an adapter's latency timer) and --echo.
void add_link_options(CLI::App& app, int& retries, double& latency_ms, bool& echo);

//! The environment variable that names the model of a whole pipeline: what every tool that
//! takes --model uses when --model is absent (docs/cli.md "Options every tool shares").
inline constexpr const char* kModelVariable = "ARMKIT_MODEL";

//! Options every model-aware tool takes (docs/cli.md "Options every tool shares"). `model`
//! starts as the tool's default.
struct ModelOptions {
    std::string model = "ai-arm";
    bool list_models = false;
    const CLI::Option* option = nullptr;  //!< --model, set by add_model_options
    //! The tool reads URDF models (add_urdf_options): --tip and --base name the chain.
    bool urdf = false;
    std::string tip = {}, base = {};  // initialised, so that tools may brace-initialise the options
};
void add_model_options(CLI::App& app, ModelOptions& opts);
//! --model as add_model_options, and a model file ending in .urdf read as the chain from --base
//! LINK (default the URDF's root link) to --tip LINK: a kinematics-only model (urdf_model). For the
//! tools that compute with any chain (arm-fk, arm-ik, arm-traj, arm-plot).
void add_urdf_model_options(CLI::App& app, ModelOptions& opts);

//! Whether a --model value names a URDF file (it ends in .urdf).
bool is_urdf_path(std::string_view name);
//! The URDF file's chain from `base` (empty: the root link) to `tip` as a kinematics-only model
//! (model_of_chain, named by the file's stem). Throws ModelError naming the file: unreadable, not a
//! URDF, no such link, or `tip` empty (the message lists the URDF's leaf links, the tips to choose).
arm::Model urdf_model(const std::string& path, const std::string& base, const std::string& tip);

//! Which model a tool uses, and where that came from: --model when given, else $ARMKIT_MODEL
//! when set and not empty (an empty value counts as unset), else the tool's default.
struct ModelChoice {
    std::string name;
    bool from_variable = false;
};
ModelChoice model_choice(const ModelOptions& opts);

//! Whether the user named a model, by --model or by $ARMKIT_MODEL (for tools whose default is
//! no model at all: arm-packet-decode).
bool model_named(const ModelOptions& opts);

//! "5 joints + gripper", "6 joints": a model's joints and whether it has a gripper.
std::string model_dof_text(const arm::Model& model);
//! The IK a model gets: "closed form" (the thesis's joint structure, arm::has_thesis_structure),
//! else "numeric" (any serial chain).
std::string_view model_ik_text(const arm::Model& model);
//! Prints the built-in models, one a line (what --list-models shows): name, model_dof_text,
//! protocol, model_ik_text, description, in columns of 18, 18, 11 and 12 characters.
void print_model_list(std::FILE* out);

//! What a tool can do with a model: any (kinematics), one of the thesis's joint structure (the
//! grasp planner, the calibration fits), one of revolute joints (the motion-command records of
//! its n joints: arm-traj, arm-plot), or one the bus code drives (arm::bus_motion_problem: a bus).
enum class ModelNeed { any, thesis, records, bus };

//! Why a tool that needs `need` refuses the URDF file `path` where it reads no URDF: a URDF is
//! only links and joints, so it names no servos (ids, protocol, baud rate) for a tool on a bus
//! (`bus`, and `any`: the tools that read models that way talk to a bus), and gives no thesis
//! structure's gripper and calibration (`thesis`); the message names the tools that read one.
std::string urdf_refusal(std::string_view tool, const std::string& path, ModelNeed need);

//! Resolves a model name or file; on failure prints "TOOL: message" and returns nullopt (the tool
//! exits 2). A URDF file is refused (urdf_refusal for `need`): only load_model(tool, ModelOptions)
//! with `urdf` reads one.
std::optional<arm::Model> load_model(std::string_view tool, const std::string& name_or_path,
                                     ModelNeed need = ModelNeed::bus);
//! Resolves model_choice(opts); a bad $ARMKIT_MODEL is reported as "TOOL: ARMKIT_MODEL: message".
std::optional<arm::Model> load_model(std::string_view tool, const ModelOptions& opts,
                                     ModelNeed need = ModelNeed::bus);

//! What a model-aware tool does first, after parsing its options: with --list-models, prints
//! the list and returns nullopt with `exit_status` 0; else the model of model_choice, or nullopt
//! with `exit_status` 2 (after load_model's message, or "TOOL: why" when the model is not one
//! `need` allows).
std::optional<arm::Model> model_prelude(std::string_view tool, const ModelOptions& opts,
                                        int& exit_status, ModelNeed need = ModelNeed::any);
//! Why `need` refuses the model ("" when it does not).
std::string model_refusal(const arm::Model& model, ModelNeed need);
//! Prints "TOOL: why" and returns true when `need` refuses the model (the tool exits 2).
bool refuse_model(std::string_view tool, const arm::Model& model, ModelNeed need);

//! The joint record a model reads, for messages: "5 joint angles q1 q2 q3 q4 q5" (or "N joint
//! values q1 .. qN, mm for a prismatic joint").
std::string joint_record_text(const arm::Model& model);
//! A joint record's numbers as joint values: degrees (radians with `rad`) for revolute joints,
//! mm for prismatic ones. `values` has one per joint.
arm::JointVector joint_values(const arm::Model& model, const std::vector<double>& values, bool rad);
//! A joint value for output: degrees (radians with `rad`) for a revolute joint, mm for a prismatic one.
double joint_value_out(const arm::Model& model, int joint, double q, bool rad);

//! Output format options shared by the computing tools.
struct FormatOptions {
    bool json = false;
    bool rad = false;
    int precision = 3;
};
void add_format_options(CLI::App& app, FormatOptions& opts, bool with_rad = true);

//! Counts rejected records and prints them as "TOOL: line N: message" (made printable), the
//! first arm::records::kErrorsShown of each input stream; the stream's end prints "TOOL: ... N
//! more errors on STREAM not shown" for the rest (at set_stream, end_stream, or destruction).
class Reporter {
public:
    explicit Reporter(std::string tool) : tool_(std::move(tool)) {}
    ~Reporter() { end_stream(); }
    Reporter(const Reporter&) = delete;
    Reporter& operator=(const Reporter&) = delete;
    void bad_record(long line, std::string_view message);
    //! A message not tied to a record: "TOOL: message".
    void error(std::string_view message) const;
    //! Ends the current stream and names the next ("standard input" until this is called).
    void set_stream(std::string name);
    //! Ends the current stream: the count of the errors not shown, if any.
    void end_stream();
    long rejected() const { return rejected_; }
    const std::string& tool() const { return tool_; }

private:
    std::string tool_;
    std::string stream_ = "standard input";
    arm::records::ErrorLimit limit_;
    long rejected_ = 0;
};

//! Buffered standard output: records are formatted into memory and written in large blocks.
class Output {
public:
    explicit Output(std::FILE* out = stdout) : out_(out) {}
    ~Output() { flush(); }
    fmt::memory_buffer& buf() { return buf_; }
    //! Writes the buffer when it is large (or always, when `interactive`). False on write error.
    bool maybe_flush() { return buf_.size() < (1 << 16) ? true : flush(); }
    bool flush();
    //! Flush after every record so a person (or a pipeline partner) sees answers at once.
    void set_line_buffered(bool on) { line_buffered_ = on; }
    bool end_record() { return !failed_ && (line_buffered_ ? flush() : maybe_flush()); }
    //! Writes what is held because the input has paused: a live pipeline (arm-record |
    //! arm-packet-encode | arm-send) gets each answer when its record came, while a file or a
    //! fast producer still gets large blocks. A failure shows at the next end_record or flush.
    void flush_before_waiting() { failed_ = !flush() || failed_; }

private:
    std::FILE* out_;
    fmt::memory_buffer buf_;
    bool line_buffered_ = false;
    bool failed_ = false;  //!< a write failed (glibc then drops what it held)
};

//! Standard input's lines (LineReader) read with read(2), which returns what a live pipeline
//! partner has written (arm-record | arm-packet-encode | arm-send) at once, where fread waits for
//! 64 KiB. With `out`, what is held there is written out whenever standard input has nothing
//! ready (Output::flush_before_waiting): a partner gets each answer when its record came, a fast
//! producer or a file still large blocks.
arm::records::LineReader stdin_line_reader(Output* out = nullptr);

//! Appends a number with `precision` decimals, never "-0.000".
void append_number(fmt::memory_buffer& buf, double value, int precision);

//! Appends a JSON string literal.
void append_json_string(fmt::memory_buffer& buf, std::string_view s);

}  // namespace armcli
