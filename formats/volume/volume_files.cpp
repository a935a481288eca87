// SPDX-License-Identifier: BSD-3-Clause
// The files a volume argument reads (volume.h: volumeFiles).
#include "formats/volume/volume.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cstring>
#include <exception>
#include <vector>

#include "formats/volume/readers.h"
#include "formats/volume/registry.h"
#include "formats/volume/sample_io.h"
#include "runtime/regular_file.h"

namespace isoplane {
namespace {

// The start of a regular file, at most `limit` bytes; empty for anything else (never waits on a
// FIFO or a device).
std::vector<char> regularFileStart(const std::string& path, size_t limit) {
    struct stat st {};
    std::string problem;  // no message: the reader that loads the file says what is wrong
    const int fd = openRegularFile(path, &st, &problem);
    if (fd < 0) return {};
    std::vector<char> text = volume_detail::readFileStart(fd, int64_t(st.st_size), limit);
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
