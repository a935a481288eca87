// SPDX-License-Identifier: BSD-3-Clause
// A mapped file that shrinks under a reader: with exitOnMappedFileFault the process ends with
// status 1 and a line naming the file, not a bare SIGBUS; Load::Read is immune.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include "formats/volume/volume.h"
#include "runtime/mapped_files.h"
#include "tablegen/generate.h"
#include "tests/test_util.h"

using namespace isoplane;

namespace {

// Runs `body` in a child with standard error sent to `log`; its exit status, or 128 + signal.
template <class Body>
int inChild(const std::string& log, Body body) {
    std::fflush(nullptr);
    const pid_t pid = fork();
    if (pid == 0) {
        const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        dup2(fd, 2);
        _exit(body());
    }
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string text(const std::string& path) {
    const auto bytes = isoplane_test::readBytes(path);
    return std::string(bytes.begin(), bytes.end());
}

}  // namespace

TEST_CASE("a table truncated while mapped ends the program with a message naming it") {
    isoplane_test::TempDir dir;
    const std::string path = dir.file("t.iptab"), log = dir.file("log");
    for (const Load load : {Load::Map, Load::Read}) {
        generateTableFile(path, Scheme::Full, 4, Method::EdgeCrossings, 1.5, 0, 1);  // 1.4 MB, mapped in place
        const int status = inChild(log, [&] {
            exitOnMappedFileFault("mapped_files_test");
            const Table table = Table::open(path, Verify::Structure, load);
            if (truncate(path.c_str(), 0) != 0) return 3;
            float sum = 0;
            const uint64_t n = table.info().entries;
            for (uint64_t i = 0; i < n; i += 64) sum += table.geometry()[i].area;
            return sum > 0 ? 0 : 4;
        });
        INFO(text(log));
        if (load == Load::Map) {
            CHECK(status == 1);
            CHECK_THAT(text(log), Catch::Contains("mapped_files_test: the file '" + path + "'") &&
                                      Catch::Contains("while it was mapped"));
        } else {
            CHECK(status == 0);  // the copy does not notice
        }
    }
}

TEST_CASE("a raw volume truncated while mapped ends the program with a message naming it") {
    isoplane_test::TempDir dir;
    const std::string path = dir.file("v.raw"), log = dir.file("log");
    isoplane_test::writeBytes(path, std::vector<unsigned char>(64 * 64 * 64, 7));
    VolumeLoadOptions options;
    options.have_raw_layout = true;
    options.raw.dims = {64, 64, 64};
    const int status = inChild(log, [&] {
        exitOnMappedFileFault("mapped_files_test");
        const Volume v = loadVolume(path, options);
        if (!v.mapped || truncate(path.c_str(), 0) != 0) return 3;
        unsigned sum = 0;
        for (size_t i = 0; i < v.voxelCount(); i += 4096) sum += v.as<uint8_t>()[i];
        return sum > 0 ? 0 : 4;
    });
    CHECK(status == 1);
    CHECK_THAT(text(log), Catch::Contains("the file '" + path + "'"));
}

TEST_CASE("a SIGBUS outside any isoplane mapping still kills the process") {
    isoplane_test::TempDir dir;
    const int status = inChild(dir.file("log"), [] {
        exitOnMappedFileFault("mapped_files_test");
        raise(SIGBUS);
        return 0;
    });
    CHECK(status == 128 + SIGBUS);
}
