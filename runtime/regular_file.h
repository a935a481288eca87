// SPDX-License-Identifier: BSD-3-Clause
// The one way isoplane opens a file it reads. Opening a FIFO for reading waits for a writer, and a
// device such as /dev/zero or a terminal never ends, so an input named by a user (a table, a
// volume, an image, a views list) would hang the process or grow its memory without bound. The
// open is therefore non-blocking, the descriptor's type is checked with fstat, and anything but a
// regular file is refused before a byte is read; only then is the descriptor made blocking again.
// Header-only and POSIX-only, so that the runtime and every layer below it share it.
#pragma once

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace isoplane {

// "a FIFO", "a folder", ... for messages about a file of that mode.
inline const char* fileKindName(mode_t mode) {
    if (S_ISREG(mode)) return "a regular file";
    if (S_ISDIR(mode)) return "a folder";
    if (S_ISFIFO(mode)) return "a FIFO";
    if (S_ISCHR(mode)) return "a character device";
    if (S_ISBLK(mode)) return "a block device";
    if (S_ISSOCK(mode)) return "a socket";
    return "of an unknown kind";
}

// Opens `path` read-only (O_CLOEXEC) when it is a regular file (symbolic links followed) and
// returns the blocking descriptor, *st holding its fstat. Otherwise returns -1 without having
// waited or read, and *problem completes "<path>: ..." in the caller's message: "cannot open: No
// such file or directory" or "not a regular file (a FIFO)".
inline int openRegularFile(const std::string& path, struct stat* st, std::string* problem) {
    int fd;
    do fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    while (fd < 0 && errno == EINTR);
    if (fd < 0) {
        *problem = std::string("cannot open: ") + std::strerror(errno);
        return -1;
    }
    if (::fstat(fd, st) != 0) {
        *problem = std::string("cannot open: ") + std::strerror(errno);
        ::close(fd);
        return -1;
    }
    if (!S_ISREG(st->st_mode)) {
        *problem = std::string("not a regular file (") + fileKindName(st->st_mode) + ")";
        ::close(fd);
        return -1;
    }
    const int flags = ::fcntl(fd, F_GETFL);
    if (flags < 0 || ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) != 0) {
        *problem = std::string("cannot open: ") + std::strerror(errno);
        ::close(fd);
        return -1;
    }
    return fd;
}

// The same check for readers that must open the file by name themselves (libhdf5): an empty
// string when `path` is a regular file, else the problem as above.
inline std::string regularFileProblem(const std::string& path) {
    struct stat st {};
    std::string problem;
    const int fd = openRegularFile(path, &st, &problem);
    if (fd >= 0) ::close(fd);
    return problem;
}

}  // namespace isoplane
