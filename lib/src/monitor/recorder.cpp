#include "arm/monitor/recorder.hpp"

#include <fmt/format.h>

#include "arm/transport/fd_io.hpp"

namespace arm::monitor {

Recorder::Recorder(Transport& transport, JointSource source, const setup::LinkOptions& link, Nanos period,
                   ReadPreference preference)
    : transport_(transport),
      source_(std::move(source)),
      reader_(transport, source_.read, link, preference),
      schedule_(period),
      pacer_(transport),
      silent_(source_.read.size()) {}

std::optional<RecordedSample> Recorder::next(const std::function<bool()>& stopped) {
    if (!pacer_.wait_until(schedule_.due(), stopped)) return std::nullopt;
    if (schedule_.taken_count() == 0) start_ = transport_.now();
    RecordedSample out;
    out.t = transport_.now() - start_;
    out.monotonic = detail::steady_now();
    out.sample = reader_.read();
    last_end_ = transport_.now() - start_;
    const std::int64_t slot = schedule_.next();
    // The samples taken are numbered 0, 1, ...: a servo silent at consecutive ones is one run.
    const std::int64_t index = schedule_.taken_count();
    schedule_.taken(out.t, last_end_);
    // The slots between this one and the next due are the ones this sample overran.
    for (std::int64_t s = slot + 1; s < schedule_.next(); ++s) missed_.add(s, s * schedule_.period());
    out.new_problem = problems_.add(out.sample.problem);
    out.q = joint_values(source_, out.sample);
    complete_ += out.q.has_value();
    for (size_t i = 0; i < silent_.size(); ++i)
        if (!out.sample.raw[i]) silent_[i].add(index, out.t);
    return out;
}

std::string Recorder::summary() const {
    const std::int64_t n = schedule_.taken_count();
    std::string s = fmt::format("{} sample{} of {} joint{} in {:.2f} s: {:.2f} Hz achieved of {:.2f} Hz; missed sample times: {}",
                                n, n == 1 ? "" : "s", source_.joints.size(), source_.joints.size() == 1 ? "" : "s",
                                static_cast<double>(last_end_) / 1e9, schedule_.achieved_hz(),
                                1e9 / static_cast<double>(schedule_.period()), missed_.text());
    for (size_t i = 0; i < silent_.size(); ++i)
        if (silent_[i].count() > 0)
            s += fmt::format("; id {} gave no position at {} of them: {}", source_.read[i].id, silent_[i].count(),
                             silent_[i].text());
    if (problems_.count() > 0) s += "; problems: " + problems_.text();
    return s;
}

}  // namespace arm::monitor
