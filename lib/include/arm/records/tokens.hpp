// A record line cut into tokens (docs/cli.md "Records"): '#' starts a comment, blank lines are
// skipped, tokens are separated by spaces, tabs or commas.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace arm::records {

//! The line without its comment and surrounding blanks.
std::string_view strip_comment(std::string_view line);

//! Whether `c` separates two tokens of a record: space, tab, comma or a stray '\r'.
constexpr bool is_separator(char c) { return c == ' ' || c == '\t' || c == ',' || c == '\r'; }

//! Splits a record into tokens at separators. Returns the count.
size_t split_tokens(std::string_view record, std::vector<std::string_view>& tokens);

//! Parses a whole token as a finite decimal number ("1", "-2.5", "3e2"; not "nan", "1x"): the
//! base part's parse_finite, the one number syntax of every record and option.
bool parse_number(std::string_view token, double& value);

//! Parses every token as a number; on failure returns the message naming the bad token.
std::optional<std::string> parse_numbers(std::string_view record, std::vector<double>& values);

//! Joins positional arguments into one record line.
std::string join_args(const std::vector<std::string>& args);

//! The records positional arguments hold, as lines 1, 2, ...: one record of all of them joined
//! (`arm-fk 10 20 30 40 50`), or, when there are several and each is quoted with blanks inside
//! (`arm-packet-encode 'ping 1' 'read 1 present_position'`), one record each.
std::vector<std::string> argument_records(const std::vector<std::string>& args);

//! Whether a name as a person writes it (any case, words joined by spaces, dashes or
//! underscores: "Goal Position", "goal-position") names the snake_case `canonical` one.
bool same_name(std::string_view given, std::string_view canonical);

//! Whether a token is a `key=value` option token (e.g. `speed=30`).
bool split_key_value(std::string_view token, std::string_view& key, std::string_view& value);

}  // namespace arm::records
