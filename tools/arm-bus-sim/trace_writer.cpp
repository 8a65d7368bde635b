#include "trace_writer.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>

#include "joint_sample.hpp"

namespace armsim {

std::unique_ptr<TraceWriter> TraceWriter::open(const std::string& path, arm::sim::JointProbe probe,
                                               const arm::Model& model, std::string& error) {
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (!f) {
        error = fmt::format("cannot write it: {}", std::strerror(errno));
        return nullptr;
    }
    return std::make_unique<TraceWriter>(f, std::move(probe), model);
}

TraceWriter::TraceWriter(std::FILE* file, arm::sim::JointProbe probe, const arm::Model& model)
    : file_(file), probe_(std::move(probe)), model_(model) {}

TraceWriter::~TraceWriter() { close(); }

void TraceWriter::sample(arm::Nanos t) {
    if (!file_) return;
    fmt::memory_buffer b;
    armcli::append_joint_sample(b, armcli::FormatOptions{}, model_, probe_.values(), t);
    ok_ = std::fwrite(b.data(), 1, b.size(), file_) == b.size() && std::fflush(file_) == 0 && ok_;
}

bool TraceWriter::close() {
    if (file_) {
        ok_ = std::fclose(file_) == 0 && ok_;
        file_ = nullptr;
    }
    return ok_;
}

}  // namespace armsim
