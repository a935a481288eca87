// The atomic writer against destinations that are not regular files, full disks (the file size
// limit) and signals: nothing is replaced that is not a regular file, and no temporary file stays.
#include <catch2/catch.hpp>

#include <dirent.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <string>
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
