// Atomic writes: temporary file in the destination directory + rename(2), which POSIX makes atomic
// within one file system.
#include "formats/image/atomic_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "runtime/isoplane.h"

namespace isoplane {
namespace image_detail {

std::vector<uint8_t> readWholeFile(const std::string& path, const char* what) {
    FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) {
        throw Error("Cannot open " + std::string(what) + " '" + path + "' for reading: " +
                    std::strerror(errno) + ".");
    }
    std::vector<uint8_t> bytes;
    uint8_t buf[1 << 16];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) bytes.insert(bytes.end(), buf, buf + n);
    bool failed = std::ferror(f) != 0;
    std::fclose(f);
    if (failed) throw Error("Cannot read " + std::string(what) + " '" + path + "': I/O error.");
    return bytes;
}

void writeFileAtomic(const std::string& path, const std::vector<uint8_t>& bytes, const char* what) {
    std::string tmp = path + ".tmpXXXXXX";
    std::vector<char> name(tmp.begin(), tmp.end());
    name.push_back('\0');
    int fd = mkstemp(name.data());
    if (fd < 0) {
        throw Error("Cannot create a temporary file next to " + std::string(what) + " '" + path +
                    "': " + std::strerror(errno) + ".");
    }
    // mkstemp creates the file 0600; an image is an ordinary user file.
    mode_t mask = umask(0);
    umask(mask);
    fchmod(fd, 0666 & ~mask);
    size_t done = 0;
    while (done < bytes.size()) {
        ssize_t w = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (w < 0) {
            if (errno == EINTR) continue;
            int err = errno;
            ::close(fd);
            ::unlink(name.data());
            throw Error("Cannot write " + std::string(what) + " '" + path + "': " + std::strerror(err) + ".");
        }
        done += size_t(w);
    }
    if (::close(fd) != 0) {
        int err = errno;
        ::unlink(name.data());
        throw Error("Cannot write " + std::string(what) + " '" + path + "': " + std::strerror(err) + ".");
    }
    if (std::rename(name.data(), path.c_str()) != 0) {
        int err = errno;
        ::unlink(name.data());
        throw Error("Cannot move the finished " + std::string(what) + " into place at '" + path +
                    "': " + std::strerror(err) + ".");
    }
}

}  // namespace image_detail
}  // namespace isoplane
