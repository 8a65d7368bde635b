// What went wrong with a recording's samples, by kind (a sample's problem text, position_reader.hpp):
// each kind counted, so that the tool says the first of each kind at once and the summary counts
// them, without a line per sample at 100 Hz (a dead servo's samples all fail alike). At most
// kMaxProblemKinds kinds are kept; the samples of any later kind are counted together.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace arm::monitor {

//! The kinds ProblemLog keeps; later ones are counted as "other".
inline constexpr std::size_t kMaxProblemKinds = 8;

class ProblemLog {
public:
    //! Counts one sample's `problem` ("" = none: not counted); true when it is the first of its
    //! kind that is kept (the caller says it then).
    bool add(const std::string& problem);
    //! Samples with a problem.
    std::int64_t count() const { return count_; }
    //! "none", or each kind with its samples: "no reply from id 2 (3 samples)", "; "-separated,
    //! then "other problems (N samples)" for the kinds past kMaxProblemKinds.
    std::string text() const;

private:
    struct Kind {
        std::string text;
        std::int64_t samples = 0;
    };
    std::vector<Kind> kinds_;
    std::int64_t count_ = 0, other_ = 0;
};

}  // namespace arm::monitor
