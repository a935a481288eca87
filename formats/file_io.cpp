// Atomic writes: temporary file in the destination folder + fsync + rename(2) (formats/file_io.h).
#include "formats/file_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "runtime/isoplane.h"

namespace isoplane {

std::vector<uint8_t> readWholeFile(const std::string& path, const char* what) {
    FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw Error("Cannot open " + std::string(what) + " '" + path + "' for reading: " + std::strerror(errno) + ".");
    std::vector<uint8_t> bytes;
    uint8_t buf[1 << 16];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) bytes.insert(bytes.end(), buf, buf + n);
    const bool failed = std::ferror(f) != 0;
    std::fclose(f);
    if (failed) throw Error("Cannot read " + std::string(what) + " '" + path + "': I/O error.");
    return bytes;
}

void writeFileAtomically(const std::string& path, const void* data, size_t size, const char* what) {
    std::string pattern = path + ".tmpXXXXXX";
    std::vector<char> name(pattern.begin(), pattern.end());
    name.push_back('\0');
    const int fd = mkstemp(name.data());
    if (fd < 0)
        throw Error("Cannot create a temporary file next to " + std::string(what) + " '" + path + "': " +
                    std::strerror(errno) + ".");
    // mkstemp creates the file 0600; the result is an ordinary user file.
    const mode_t mask = umask(0);
    umask(mask);
    fchmod(fd, 0666 & ~mask);
    auto fail = [&](const char* action) {
        const int err = errno;
        ::close(fd);
        ::unlink(name.data());
        throw Error("Cannot " + std::string(action) + " " + std::string(what) + " '" + path + "': " + std::strerror(err) + ".");
    };
    const uint8_t* bytes = static_cast<const uint8_t*>(data);
    size_t done = 0;
    while (done < size) {
        const ssize_t w = ::write(fd, bytes + done, size - done);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) fail("write");
        done += size_t(w);
    }
    if (::fsync(fd) != 0) fail("flush");
    if (::close(fd) != 0) {
        const int err = errno;
        ::unlink(name.data());
        throw Error("Cannot write " + std::string(what) + " '" + path + "': " + std::strerror(err) + ".");
    }
    if (std::rename(name.data(), path.c_str()) != 0) {
        const int err = errno;
        ::unlink(name.data());
        throw Error("Cannot move the finished " + std::string(what) + " into place at '" + path + "': " +
                    std::strerror(err) + ".");
    }
}

}  // namespace isoplane
