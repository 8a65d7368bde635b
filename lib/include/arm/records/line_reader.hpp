// Lines from a FILE* through a large buffer: fast enough for a million records a second.
#pragma once

#include <cstdio>
#include <functional>
#include <string_view>
#include <vector>

namespace arm::records {

//! Reads lines from a FILE*; a line is valid until the next call.
class LineReader {
public:
    explicit LineReader(std::FILE* in);
    //! Fills `into` with at most `size` bytes; 0 at the end of the input, `failed` set on an error.
    using Source = std::function<size_t(char* into, size_t size, bool& failed)>;
    //! Lines from `source` (tools/common's stdin_line_reader: read(2) on a pipe, which returns
    //! what a live partner wrote at once, where fread waits until its whole request is filled).
    explicit LineReader(Source source);
    //! Next line without its newline (and without a trailing '\r'); false at end of input.
    bool next(std::string_view& line);
    long line_number() const { return line_number_; }  //!< 1-based number of the last line
    bool failed() const { return failed_; }             //!< a read error (not end of file)

private:
    Source source_;
    std::vector<char> buf_;
    size_t begin_ = 0, end_ = 0;
    long line_number_ = 0;
    bool eof_ = false;
    bool failed_ = false;
};

}  // namespace arm::records
