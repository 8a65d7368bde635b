#include "arm/records/line_reader.hpp"

#include <cstring>

namespace arm::records {

LineReader::LineReader(std::FILE* in)
    : LineReader([in](char* into, size_t size, bool& failed) {
          const size_t got = std::fread(into, 1, size, in);
          failed = got == 0 && std::ferror(in) != 0;
          return got;
      }) {}

LineReader::LineReader(Source source) : source_(std::move(source)), buf_(1 << 16) {}

bool LineReader::next(std::string_view& line) {
    for (;;) {
        const char* start = buf_.data() + begin_;
        const void* nl = std::memchr(start, '\n', end_ - begin_);
        if (nl || (eof_ && begin_ < end_)) {
            size_t len = nl ? static_cast<const char*>(nl) - start : end_ - begin_;
            line = std::string_view(start, len);
            begin_ += len + (nl ? 1 : 0);
            if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
            ++line_number_;
            return true;
        }
        if (eof_) return false;
        // Move the partial line to the front; grow only for a line longer than the buffer.
        size_t partial = end_ - begin_;
        std::memmove(buf_.data(), start, partial);
        begin_ = 0;
        end_ = partial;
        if (end_ == buf_.size()) buf_.resize(buf_.size() * 2);
        bool failed = false;
        const size_t got = source_(buf_.data() + end_, buf_.size() - end_, failed);
        end_ += got;
        if (got == 0) {
            eof_ = true;
            failed_ = failed;
        }
    }
}

}  // namespace arm::records
