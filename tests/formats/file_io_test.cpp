// SPDX-License-Identifier: BSD-3-Clause
// The atomic writer against destinations that are not regular files, full disks (the file size
// limit), signals and other threads: nothing is replaced that is not a regular file, no
// temporary file stays, and no other thread's file is created under a changed umask.
#include <catch2/catch.hpp>

#include <dirent.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <atomic>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "formats/file_io.h"
#include "runtime/isoplane.h"
#include "tests/test_util.h"

using namespace isoplane;

namespace {

std::vector<std::string> folderEntries(const std::string& dir) {
    std::vector<std::string> out;
    DIR* d = opendir(dir.c_str());
    if (!d) return out;
    while (const dirent* e = readdir(d))
        if (std::string(e->d_name) != "." && std::string(e->d_name) != "..") out.push_back(e->d_name);
    closedir(d);
    return out;
}


}  // namespace

TEST_CASE("the atomic writer creates and replaces regular files") {
    isoplane_test::TempDir dir;
    const std::string path = dir.file("out.bin");
    writeFileAtomically(path, std::vector<uint8_t>{1, 2, 3});
    CHECK(isoplane_test::readBytes(path) == std::vector<unsigned char>{1, 2, 3});
    writeFileAtomically(path, std::vector<uint8_t>{4});
    CHECK(isoplane_test::readBytes(path) == std::vector<unsigned char>{4});
    CHECK(folderEntries(dir.path()) == std::vector<std::string>{"out.bin"});
}

TEST_CASE("destinations that are not regular files are refused by name and left alone") {
    isoplane_test::TempDir dir;
    REQUIRE(mkfifo(dir.file("fifo").c_str(), 0644) == 0);
    isoplane_test::writeBytes(dir.file("real"), {9});
    REQUIRE(symlink("/dev/null", dir.file("to-device").c_str()) == 0);
    REQUIRE(symlink("real", dir.file("to-file").c_str()) == 0);
    REQUIRE(symlink("absent", dir.file("dangling").c_str()) == 0);
    REQUIRE(mkdir(dir.file("folder").c_str(), 0755) == 0);
    const std::pair<std::string, std::string> cases[] = {
        {dir.file("fifo"), "is a FIFO"},
        {dir.file("to-device"), "is a symbolic link (to '/dev/null')"},
        {dir.file("to-file"), "is a symbolic link (to 'real')"},
        {dir.file("dangling"), "is a symbolic link (to 'absent')"},
        {dir.file("folder"), "is a folder"},
        {"/dev/full", "is a character device"},
        {"/dev/null", "is a character device"},
    };
    for (const auto& c : cases) {
        INFO(c.first);
        struct stat before {}, after {};
        REQUIRE(lstat(c.first.c_str(), &before) == 0);
        REQUIRE_THROWS_WITH(writeFileAtomically(c.first, std::vector<uint8_t>{1, 2}, "PNG"),
                            Catch::Contains("Cannot write PNG '" + c.first + "'") && Catch::Contains(c.second));
        REQUIRE_THROWS_WITH(checkDestination(c.first, "PNG"), Catch::Contains(c.second));
        REQUIRE(lstat(c.first.c_str(), &after) == 0);
        CHECK(after.st_ino == before.st_ino);
        CHECK(after.st_mode == before.st_mode);
    }
    CHECK(isoplane_test::readBytes(dir.file("real")) == std::vector<unsigned char>{9});
    CHECK(folderEntries(dir.path()).size() == 6);
}

TEST_CASE("a write past the file size limit is an error, not SIGXFSZ, and leaves no temporary file") {
    isoplane_test::TempDir dir;
    const std::string path = dir.file("big.bin");
    const int status = isoplane_test::inChild([&] {
        const rlimit limit{4096, 4096};
        setrlimit(RLIMIT_FSIZE, &limit);
        try {
            writeFileAtomically(path, std::vector<uint8_t>(100000, 7), "table file");
        } catch (const Error& e) {
            return std::string(e.what()).find("Cannot write table file '" + path + "': File too large") != std::string::npos ? 1 : 3;
        }
        return 0;
    });
    CHECK(status == 1);
    CHECK(folderEntries(dir.path()).empty());
}

TEST_CASE("a registered temporary file is removed when SIGTERM or SIGINT ends the process") {
    isoplane_test::TempDir dir;
    for (const int sig : {SIGTERM, SIGINT, SIGHUP}) {
        INFO("signal " << sig);
        const std::string path = dir.file("partial.tmp");
        const int status = isoplane_test::inChild([&] {
            // As in a tool: the default disposition (Catch2 handles these signals in the tests).
            signal(sig, SIG_DFL);
            isoplane_test::writeBytes(path, {1, 2, 3});
            TemporaryFileGuard guard(path);
            raise(sig);
            return 0;
        });
        CHECK(status == 128 + sig);  // the signal still ends the process
        CHECK(folderEntries(dir.path()).empty());
    }
}

TEST_CASE("a temporary file guard removes its file unless released") {
    isoplane_test::TempDir dir;
    const std::string path = dir.file("t");
    isoplane_test::writeBytes(path, {1});
    { TemporaryFileGuard guard(path); }
    CHECK(folderEntries(dir.path()).empty());
    isoplane_test::writeBytes(path, {1});
    {
        TemporaryFileGuard guard(path);
        guard.release();
    }
    CHECK(folderEntries(dir.path()) == std::vector<std::string>{"t"});
}

TEST_CASE("the atomic writer leaves the umask alone while other threads create files") {
    // On tmpfs where there is one, so that fsync is free and the writes come fast enough for the
    // other threads to meet many of them.
    struct stat shm {};
    char pattern[] = "/dev/shm/isoplane-umask-XXXXXX";
    const bool on_shm = ::stat("/dev/shm", &shm) == 0 && mkdtemp(pattern) != nullptr;
    isoplane_test::TempDir fallback;
    const std::string dir = on_shm ? std::string(pattern) : fallback.path();
    const mode_t old_mask = umask(022);
    std::atomic<bool> stop{false};
    std::atomic<long> created{0}, world_writable{0};
    std::vector<std::thread> others;
    for (int t = 0; t < 2; ++t)
        others.emplace_back([&, t] {
            const std::string path = dir + "/other" + std::to_string(t);
            while (!stop.load()) {
                const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0666);
                if (fd < 0) continue;
                struct stat st {};
                fstat(fd, &st);
                ::close(fd);
                ::unlink(path.c_str());
                ++created;
                if (st.st_mode & S_IWOTH) ++world_writable;
            }
        });
    const std::vector<uint8_t> bytes(16, 1);
    const std::string written = dir + "/written";
    for (int i = 0; i < 20000; ++i) writeFileAtomically(written, bytes);
    stop = true;
    for (std::thread& t : others) t.join();
    struct stat st {};
    REQUIRE(::stat(written.c_str(), &st) == 0);
    umask(old_mask);
    if (on_shm) isoplane_test::runCommand("rm -rf '" + dir + "'");
    INFO(created.load() << " files created by the other threads");
    CHECK(created.load() > 0);
    CHECK(world_writable.load() == 0);
    CHECK((st.st_mode & 0777) == 0644);  // 0666 less the umask 022
}
