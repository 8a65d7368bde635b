// How many error lines one input stream shows. A binary file read as records (arm-ik < /bin/ls)
// is thousands of bad lines whose first few say all there is to say, so a stream shows the first
// kErrorsShown and counts the rest in one line at its end (docs/cli.md "Error messages"); the
// exit status still counts them all.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace arm::records {

inline constexpr long kErrorsShown = 20;  //!< error lines shown per input stream

class ErrorLimit {
public:
    //! Counts one error on the current stream; true while it is one of the first kErrorsShown.
    bool admit() { return ++errors_ <= kErrorsShown; }
    long errors() const { return errors_; }  //!< on the current stream, shown or not
    long hidden() const { return errors_ > kErrorsShown ? errors_ - kErrorsShown : 0; }
    //! Ends the current stream, named `stream` ("standard input", a file name): "... N more
    //! errors on STREAM not shown" when some were hidden, else nullopt. The next stream starts
    //! with none.
    std::optional<std::string> end_stream(std::string_view stream);

private:
    long errors_ = 0;
};

//! "line N: MESSAGE" with the message made printable (printable_text): what a tool prints after
//! its name for a rejected line.
std::string line_error(long line, std::string_view message);

}  // namespace arm::records
