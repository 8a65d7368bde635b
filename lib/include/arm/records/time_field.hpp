// The time of a timed packet line (docs/cli.md "Timed packets"): the hex bytes of one packet
// followed by a `t=MS` field, "FF FF FE 0A 83 1E 04 01 00 02 02 00 02 28 t=40", as
// arm-packet-encode writes the packets of a record with t= and as arm-send and
// arm-packet-decode read them. The one reader and the one writer of that field.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace arm::records {

//! A line split into its bytes' text and its time.
struct TimeField {
    std::string_view rest;       //!< the line without the t= field (nor its comment)
    std::optional<double> t_ms;  //!< the time [ms], in kTimeMs; none without a t= field
    std::string error;           //!< a t= field that is no time: what is wrong
};

//! Splits a trailing `t=MS` token off `line` (after its '#' comment is dropped). A line without
//! one is all `rest`; `t=` with no number in kTimeMs sets `error` ("t: 'x' is not a number in
//! [0, 1e+12] ms").
TimeField split_time_field(std::string_view line);

//! The field as written after a packet's bytes: "t=" and the time [ms] in the fewest digits
//! that read back as the same double (shortest_text: "t=40", "t=33.333").
std::string time_field(double t_ms);

}  // namespace arm::records
