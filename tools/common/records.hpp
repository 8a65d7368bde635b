// Reading records (docs/cli.md "Records"): the library's lexer (arm/records/records.hpp) under
// the names the tools have always used.
#pragma once

#include "arm/records/records.hpp"

namespace armcli {

using arm::records::argument_records;
using arm::records::join_args;
using arm::records::LineReader;
using arm::records::parse_number;
using arm::records::parse_numbers;
using arm::records::split_key_value;
using arm::records::split_tokens;
using arm::records::strip_comment;

}  // namespace armcli
