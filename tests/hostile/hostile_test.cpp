// SPDX-License-Identifier: BSD-3-Clause
// Runs every case of tests/hostile/cases.txt: a command on a crafted file or option, the exit
// status it must end with (1 for bad input, 2 for usage) and the words its output must contain.
// Each case runs in a child with limits of its own (setrlimit: 60 s of CPU, 4 GiB of address
// space, 256 MiB files written) and a 60 s wall-clock deadline, so that a hang, a runaway
// allocation or a death by signal fails the case instead of the machine.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/test_util.h"

namespace {

struct Case {
    int line = 0;
    int status = 0;
    std::vector<std::string> words;
    std::string command;
};

std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
    for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
    return s;
}

std::vector<Case> readCases(const std::string& path) {
    std::ifstream in(path);
    REQUIRE(in.good());
    std::vector<Case> cases;
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
        if (line.empty() || line[0] == '#') continue;
        // STATUS <tab> WORD | WORD ... <tab> COMMAND
        const size_t a = line.find('\t'), b = a == std::string::npos ? a : line.find('\t', a + 1);
        INFO("cases.txt line " << n);
        REQUIRE(b != std::string::npos);
        Case c;
        c.line = n;
        c.status = std::stoi(line.substr(0, a));
        std::stringstream words(line.substr(a + 1, b - a - 1));
        for (std::string w; std::getline(words, w, '|');) {
            while (!w.empty() && w.front() == ' ') w.erase(w.begin());
            while (!w.empty() && w.back() == ' ') w.pop_back();
            if (!w.empty()) c.words.push_back(w);
        }
        c.command = line.substr(b + 1);
        cases.push_back(c);
    }
    return cases;
}

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAsan = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAsan = true;
#else
constexpr bool kAsan = false;
#endif
#else
constexpr bool kAsan = false;
#endif

struct Outcome {
    bool exited = false, timed_out = false;
    int status = -1, signal = 0;
    std::string output;
};

Outcome run(const std::string& command, const std::string& cwd) {
    int pipe_fd[2];
    REQUIRE(pipe(pipe_fd) == 0);
    const pid_t pid = fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
        setpgid(0, 0);
        dup2(pipe_fd[1], 1);
        dup2(pipe_fd[1], 2);
        close(pipe_fd[0]);
        close(pipe_fd[1]);
        if (chdir(cwd.c_str()) != 0) _exit(126);
        const rlimit cpu{60, 61};
        setrlimit(RLIMIT_CPU, &cpu);
        const rlimit files{256u << 20, 256u << 20};
        setrlimit(RLIMIT_FSIZE, &files);
        // AddressSanitizer reserves terabytes of address space at start, so a sanitized build
        // (scripts/sanitize.sh) runs without the address-space bound; the tools' own bounds are
        // then what holds memory down.
        if (!kAsan) {
            const rlimit as{rlim_t(4) << 30, rlim_t(4) << 30};
            setrlimit(RLIMIT_AS, &as);
        }
        execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
        _exit(127);
    }
    close(pipe_fd[1]);
    Outcome out;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    char buffer[4096];
    while (true) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
        if (left.count() <= 0) {
            out.timed_out = true;
            kill(-pid, SIGKILL);
            break;
        }
        pollfd p{pipe_fd[0], POLLIN, 0};
        if (poll(&p, 1, int(left.count())) <= 0) continue;
        const ssize_t got = read(pipe_fd[0], buffer, sizeof buffer);
        if (got <= 0) break;
        if (out.output.size() < (1u << 20)) out.output.append(buffer, size_t(got));
    }
    close(pipe_fd[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    kill(-pid, SIGKILL);  // anything the shell left behind
    out.exited = WIFEXITED(status);
    out.status = out.exited ? WEXITSTATUS(status) : -1;
    out.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
    return out;
}

}  // namespace

TEST_CASE("every hostile input ends with its exit status and message, never by a signal or a hang") {
    const std::string dir = HOSTILE_DIR;
    const std::vector<Case> cases = readCases(dir + "/cases.txt");
    REQUIRE(cases.size() >= 40);
    for (const Case& c : cases) {
        isoplane_test::TempDir tmp;
        std::string command = replaceAll(c.command, "{bin}", HOSTILE_BIN_DIR);
        command = replaceAll(command, "{files}", dir + "/files");
        command = replaceAll(command, "{tmp}", tmp.path());
        INFO("cases.txt line " << c.line << ": " << command);
        const auto start = std::chrono::steady_clock::now();
        const Outcome o = run(command, tmp.path());
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        INFO("output: " << o.output);
        INFO("seconds: " << seconds);
        CHECK_FALSE(o.timed_out);
        CHECK(o.signal == 0);
        CHECK(o.exited);
        CHECK(o.status == c.status);
        for (const std::string& w : c.words) CHECK_THAT(o.output, Catch::Contains(w));
    }
}
