// Part `records`: the one lexer of line-based text input.
//
// What it is: lines read from a file through a large buffer (line_reader.hpp), a line cut into
// its record and tokens, numbers and key=value options (tokens.hpp, docs/cli.md "Records"), and
// a line of hex text read as bytes (hex_line.hpp) and the time a timed packet line carries
// (time_field.hpp), for the tools' records, the motion-command
// parser and the capture readers alike; the ranges of the numbers records hold
// (record_ranges.hpp); how many errors a stream shows, printable (error_limit.hpp).
//
// What it may include: base (its number ranges) and the C++ standard library. It reads files (LineReader) but knows no
// port or terminal.
#pragma once

#include "arm/records/error_limit.hpp"
#include "arm/records/hex_line.hpp"
#include "arm/records/line_reader.hpp"
#include "arm/records/record_ranges.hpp"
#include "arm/records/time_field.hpp"
#include "arm/records/tokens.hpp"
