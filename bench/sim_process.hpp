// arm-bus-sim as a child process of a bench (bus_bench, control_loop_bench): started from the
// bench binary's own directory, its first line of output read as the pty's path, stopped with
// SIGTERM when the object goes.
#pragma once

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

extern char** environ;

namespace armbench {

class SimProcess {
public:
    explicit SimProcess(std::vector<std::string> args) {
        const auto exe = std::filesystem::read_symlink("/proc/self/exe").parent_path() / "arm-bus-sim";
        args.insert(args.begin(), exe.string());
        args.push_back("-q");
        std::vector<char*> argv;
        for (auto& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        int fds[2];
        if (pipe(fds) != 0) throw std::runtime_error("pipe");
        posix_spawn_file_actions_t fa;
        posix_spawn_file_actions_init(&fa);
        posix_spawn_file_actions_adddup2(&fa, fds[1], STDOUT_FILENO);
        posix_spawn_file_actions_addclose(&fa, fds[0]);
        if (posix_spawn(&pid_, argv[0], &fa, nullptr, argv.data(), environ) != 0)
            throw std::runtime_error("cannot start " + exe.string());
        posix_spawn_file_actions_destroy(&fa);
        close(fds[1]);
        FILE* out = fdopen(fds[0], "r");
        char line[256] = {};
        if (!fgets(line, sizeof line, out)) throw std::runtime_error("arm-bus-sim printed no path");
        fclose(out);
        path_ = line;
        while (!path_.empty() && path_.back() == '\n') path_.pop_back();
    }
    ~SimProcess() {
        kill(pid_, SIGTERM);
        waitpid(pid_, nullptr, 0);
    }
    SimProcess(const SimProcess&) = delete;
    SimProcess& operator=(const SimProcess&) = delete;
    const std::string& path() const { return path_; }

private:
    pid_t pid_ = -1;
    std::string path_;
};

}  // namespace armbench
