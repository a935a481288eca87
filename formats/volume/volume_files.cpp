// SPDX-License-Identifier: BSD-3-Clause
// The files a volume argument reads (volume.h: volumeFiles).
#include "formats/volume/volume.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <exception>
#include <vector>

#include "formats/volume/readers.h"
#include "formats/volume/registry.h"

namespace isoplane {
namespace {

// The start of a regular file, at most `limit` bytes; empty for anything else (never waits on a
// FIFO or a device).
std::vector<char> regularFileStart(const std::string& path, size_t limit) {
    std::vector<char> text;
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) return text;
    struct stat st {};
    if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode)) {
        // Sized by the file first (a byte more shows that it grew), up to limit only if it did:
        // a zero-filled buffer of limit bytes is a page fault a page for a header of a few lines.
        text.resize(std::min(limit, size_t(std::max<off_t>(st.st_size, 0)) + 1));
        size_t got = 0;
        for (ssize_t n = 0;; got += size_t(n)) {
            if (got == text.size() && got < limit) text.resize(limit);
            if (got == text.size() || (n = ::read(fd, text.data() + got, text.size() - got)) <= 0) break;
        }
        text.resize(got);
    }
    ::close(fd);
    return text;
}

}  // namespace

std::vector<std::string> volumeFiles(const std::string& spec) {
    // Only rows that detect by the spec's text alone have a files function, so choosing never
    // reads a file (volumeFiles must not wait on a FIFO).
    for (const VolumeFormat& f : volumeFormats())
        if (f.files && f.detects(spec, VolumeLoadOptions{})) return f.files(spec);
    return {spec};
}

std::vector<std::string> nrrdFiles(const std::string& spec) {
    std::vector<std::string> files{spec};
    const std::vector<char> text = regularFileStart(spec, size_t(1) << 20);
    try {
        const NrrdHeader h = parseNrrdHeader(text.data(), text.size(), spec);
        if (!h.data_file.empty()) {
            const size_t slash = spec.rfind('/');
            const std::string folder = slash == std::string::npos ? std::string() : spec.substr(0, slash + 1);
            files.push_back(h.data_file[0] == '/' ? h.data_file : folder + h.data_file);
        }
    } catch (const std::exception&) {
        // Loading the header says what is wrong with it.
    }
    return files;
}

}  // namespace isoplane
