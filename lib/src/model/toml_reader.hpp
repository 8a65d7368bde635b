// Reading a TOML file of the model part (model files, calibration files): the file's tree, and
// typed access to its fields that names the file, line and field of anything wrong. Each file
// format turns TomlError into its own error type (ModelError, CalibrationError).
#pragma once

#include <Eigen/Core>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>
#include <toml++/toml.h>
#include <utility>

#include "arm/base/number_range.hpp"

namespace arm {

//! A field of a TOML file that is missing, of the wrong type or out of range, or a file that is
//! not TOML. what() is "origin:line: field: problem" ("origin: field: problem" when the line is
//! unknown; "origin:line: not valid TOML: ..." for a syntax error).
class TomlError : public std::runtime_error {
public:
    TomlError(std::string origin, int line, std::string field, const std::string& what)
        : std::runtime_error(what), origin(std::move(origin)), line(line), field(std::move(field)) {}
    std::string origin;  //!< the file (or the name the text was given)
    int line;            //!< 1-based, 0 when unknown
    std::string field;   //!< e.g. "joint[2].dh.d_mm"; empty for a syntax error
};

//! The tree of a TOML text; throws TomlError on a syntax error.
toml::table parse_toml_text(std::string_view text, const std::string& origin);

//! The whole content of a file, or false when it cannot be opened.
bool read_text_file(const std::string& path, std::string& text);

//! Typed, checked access to the fields of one TOML file. `field` arguments are the field's
//! path, as messages show it.
class TomlReader {
public:
    explicit TomlReader(std::string origin) : origin_(std::move(origin)) {}

    //! Throws TomlError at the line of `node` (the file's name alone when node is null).
    [[noreturn]] void fail(const toml::node* node, const std::string& field,
                           const std::string& what) const;
    //! t[key]; "missing" at the parent's line when absent.
    const toml::node* need(const toml::table& t, std::string_view key, const std::string& field,
                           const toml::node* parent) const;
    //! A number within `range` (docs/cli.md "Numbers"): "FIELD: V is outside RANGE" if not.
    double number(const toml::node* n, const std::string& field, const NumberRange& range) const;
    //! An integer within `range`, which must lie within ±2^31.
    int integer(const toml::node* n, const std::string& field, const NumberRange& range) const;
    std::string string(const toml::node* n, const std::string& field) const;
    const toml::table& table(const toml::node* n, const std::string& field) const;
    //! [min, max]: a list of two numbers, each within `range`.
    std::pair<double, double> range(const toml::node* n, const std::string& field,
                                    const NumberRange& range) const;
    //! [x, y, z]: a list of three numbers, each within `range`.
    Eigen::Vector3d vec3(const toml::node* n, const std::string& field, const NumberRange& range) const;
    //! Rejects keys the format does not know: a typo must not silently fall back to a default.
    void only_keys(const toml::table& t, std::initializer_list<std::string_view> keys,
                   const std::string& path) const;

private:
    std::string origin_;
};

}  // namespace arm
