// SPDX-License-Identifier: BSD-3-Clause
// Helpers shared by the tests: a temporary folder removed at scope exit, file bytes, a program
// run through the shell with its output captured, a body run in a child process, and the
// invalid-operation trap switched off for a scope.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cfenv>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace isoplane_test {

// Debug test runs trap invalid floating-point operations (tests/test_main.cpp). Code fed
// infinities on purpose computes NaNs from them (inf - inf) and must then keep them out of its
// results; this lets it, for the scope, on this thread and the threads it starts.
class InvalidOperationsAllowed {
public:
    InvalidOperationsAllowed() {
#if !defined(NDEBUG) && defined(__GLIBC__)
        trapped_ = (fedisableexcept(FE_INVALID) & FE_INVALID) != 0;
#endif
    }
    ~InvalidOperationsAllowed() {
#if !defined(NDEBUG) && defined(__GLIBC__)
        std::feclearexcept(FE_INVALID);
        if (trapped_) feenableexcept(FE_INVALID);
#endif
    }
    InvalidOperationsAllowed(const InvalidOperationsAllowed&) = delete;
    InvalidOperationsAllowed& operator=(const InvalidOperationsAllowed&) = delete;

private:
    bool trapped_ = false;
};

class TempDir {
public:
    TempDir() {
        char pattern[] = "/tmp/isoplane-test-XXXXXX";
        const char* made = mkdtemp(pattern);
        path_ = made ? made : "/tmp";
    }
    ~TempDir() {
        const std::string command = "rm -rf '" + path_ + "'";
        if (path_ != "/tmp") (void)std::system(command.c_str());
    }
    const std::string& path() const { return path_; }
    std::string file(const std::string& name) const { return path_ + "/" + name; }

private:
    std::string path_;
};

inline std::vector<unsigned char> readBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::vector<unsigned char>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline void writeBytes(const std::string& path, const std::vector<unsigned char>& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

// A folder for the whole test program, removed when it exits.
inline const std::string& processTempDir() {
    static const TempDir dir;
    return dir.path();
}

// The tables folder of the whole test program, in processTempDir: the first tool run that needs
// a table builds it there, and every later run of the program reads it.
inline const std::string& processTablesDir() {
    static const std::string dir = processTempDir() + "/tables";
    return dir;
}

struct CommandResult {
    int status;          // the exit code, or -1 when the command did not exit normally
    std::string output;  // standard output, and standard error when the command redirects it
};

// Runs `command` through /bin/sh; append " 2>&1" to capture standard error too.
inline CommandResult runCommand(const std::string& command) {
    CommandResult r{-1, ""};
    FILE* p = popen(command.c_str(), "r");
    if (!p) return r;
    char buffer[4096];
    size_t n;
    while ((n = fread(buffer, 1, sizeof buffer, p)) > 0) r.output.append(buffer, n);
    const int status = pclose(p);
    r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

// Runs `body` (returning an exit status) in a forked child process: its exit status, or 128 + the
// signal that ended it.
template <class Body>
int inChild(Body body) {
    std::fflush(nullptr);
    const pid_t pid = fork();
    if (pid == 0) _exit(body());
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace isoplane_test
