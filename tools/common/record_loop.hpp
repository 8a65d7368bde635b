// The record loops of the computing tools (docs/cli.md): records come as arguments (one, as
// line 1) or one a line on standard input, '#' comments and blank lines skipped.
#pragma once

#include <unistd.h>

#include <string>
#include <string_view>
#include <vector>

#include "cli.hpp"
#include "records.hpp"

namespace armcli {

//! Visits the records given as arguments (argument_records: lines 1, 2, ...), or else every record on standard input,
//! through `visit(record, line) -> bool`; false stops the reading there. Returns false (after
//! "TOOL: error reading standard input") when reading standard input failed. At the end of standard
//! input, the count of the errors not shown (Reporter::end_stream). `out`, when given, is written
//! out whenever standard input has nothing more ready (Output::flush_before_waiting).
template <class Visit>
bool read_records(Reporter& report, const std::vector<std::string>& args, Visit&& visit, Output* out = nullptr) {
    if (!args.empty()) {
        report.set_stream("the arguments");
        long line = 0;
        for (const std::string& record : argument_records(args))
            if (!visit(std::string_view(record), ++line)) break;
        return true;
    }
    LineReader reader = stdin_line_reader(out);
    std::string_view line;
    while (reader.next(line)) {
        std::string_view record = strip_comment(line);
        if (record.empty()) continue;
        if (!visit(record, reader.line_number())) return true;
    }
    if (reader.failed()) {
        report.error("error reading standard input");
        return false;
    }
    report.end_stream();
    return true;
}

//! The read-answer-report loop: answers each record (read_records) through
//! `answer(record, error) -> bool`, which appends its output to `out.buf()` and on false sets
//! `error` for "TOOL: line N: error", and goes on. Standard input read by a person (a
//! terminal) sees each answer at once, and a pipeline partner whatever was answered when the
//! input pauses. Returns the exit status: 0, 1 when a record was
//! rejected, 3 when reading or writing failed.
template <class Answer>
int answer_records(Reporter& report, Output& out, const std::vector<std::string>& args,
                   Answer&& answer) {
    std::string error;
    if (args.empty()) out.set_line_buffered(isatty(STDIN_FILENO));
    bool written = true;
    const bool read = read_records(report, args, [&](std::string_view record, long line) {
        if (!answer(record, error)) report.bad_record(line, error);
        written = out.end_record();
        return written;
    }, &out);
    if (!read) return kExitIo;
    if (!written || !out.flush()) {
        report.error("cannot write to standard output");
        return kExitIo;
    }
    return report.rejected() ? kExitBadRecord : kExitOk;
}

}  // namespace armcli
