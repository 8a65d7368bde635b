// The one rule for a number that comes from outside (an option, a record, a model or calibration
// file): it is a finite double within a stated range, or it is rejected with a message naming it
// and the range (docs/cli.md "Numbers"). NaN and the infinities lie in no range, so a check that
// says "in range" also says "finite".
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace arm {

//! Whether an end of a range belongs to it.
enum class End { closed, open };

//! An interval of finite numbers in a unit, e.g. (0, 10000] Hz.
struct NumberRange {
    double lo = 0;
    double hi = 0;
    std::string_view unit = {};  //!< printed after the interval ("mm", "deg/s"); empty: none
    End lo_end = End::closed;
    End hi_end = End::closed;

    //! Whether `v` is finite and within the range (false for NaN and the infinities).
    bool contains(double v) const;
    //! The interval as messages and --help show it: "[0, 500] mm", "(0, 1e+06] s".
    std::string str() const;
};

//! A range open at its low end: (lo, hi]. For quantities that must be positive.
constexpr NumberRange above(double lo, double hi, std::string_view unit) {
    return {lo, hi, unit, End::open, End::closed};
}

//! Parses the whole `text` as a finite decimal number ("-2.5", "+3", "3e2"; not "nan", "inf",
//! "1x", nor a number too large for a double). A refused text leaves `value` as it was.
bool parse_finite(std::string_view text, double& value);

//! Why `value` is not acceptable as `name`: nullopt when `range` contains it, else
//! "NAME: VALUE is outside RANGE" ("NAME: nan is not a finite number in RANGE"); without the
//! "NAME: " when `name` is empty (CLI11 names the option itself).
std::optional<std::string> range_error(std::string_view name, double value, const NumberRange& range);

//! Parses `text` into `value` when it is a number within `range`; else the message
//! "NAME: 'TEXT' is not a number in RANGE" (or range_error's, for a number outside it).
std::optional<std::string> parse_in_range(std::string_view name, std::string_view text,
                                          const NumberRange& range, double& value);

//! `text` in single quotes for a message, printable whatever it holds: a control or non-ASCII
//! byte shows as \xNN, and a text longer than 40 bytes is cut there ("...").
std::string printable_quote(std::string_view text);

//! `text` as one printable line for a message, whole: every control byte (tab, CR, LF, DEL, the
//! C1 controls U+0080..U+009F) and every byte of malformed UTF-8 shows as \xNN; printable ASCII
//! and well-formed UTF-8 letters (the "θ" of a joint name) stay as they are.
std::string printable_text(std::string_view text);

//! The shortest text that reads back as `v` ("0.5", "1e+06"; "nan", "inf" for those).
std::string shortest_text(double v);

}  // namespace arm
