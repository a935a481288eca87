// SPDX-License-Identifier: BSD-3-Clause
// NRRD files: reads the header text, then hands the data's position to the shared sample reader.
#include "formats/volume/nrrd.h"

#include "formats/volume/sample_io.h"
#include "runtime/regular_file.h"

#include <vector>

namespace isoplane {

using volume_detail::fail;

namespace {

// Headers are short; one this long without its blank line is not a NRRD header.
constexpr size_t kMaxHeaderBytes = size_t(1) << 20;

// Whether text holds an empty line ("\n\n" or "\n\r\n"), the end of a header: checked before
// the fields when the file goes on past kMaxHeaderBytes, so that a header that long is refused
// as too long rather than for the first field its cut-off text lacks.
bool holdsBlankLine(const char* text, size_t size) {
    for (size_t i = 0; i + 1 < size; ++i)
        if (text[i] == '\n' && (text[i + 1] == '\n' || (text[i + 1] == '\r' && i + 2 < size && text[i + 2] == '\n')))
            return true;
    return false;
}

std::string folderOf(const std::string& path) {
    const size_t slash = path.rfind('/');
    return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

}  // namespace

Volume loadNrrd(const std::string& path, const VolumeLoadOptions& options) {
    struct stat st {};
    std::string problem;
    const int fd = openRegularFile(path, &st, &problem);
    if (fd < 0) fail(path, problem + ".");
    bool more = false;
    const std::vector<char> text = volume_detail::readFileStart(fd, int64_t(st.st_size), kMaxHeaderBytes, &more);
    ::close(fd);
    if (more && !holdsBlankLine(text.data(), text.size()))
        fail(path, "the header is longer than 1 MiB or lacks the blank line that ends it.");
    const NrrdHeader h = parseNrrdHeader(text.data(), text.size(), path);

    Volume v;
    v.dims = h.dims;
    v.spacing = h.spacing;
    v.type = h.type;
    v.source = path;

    volume_detail::SampleSource src;
    src.named_as = path;
    src.gzip = h.gzip;
    src.require_gzip = true;
    src.line_skip = h.line_skip;
    src.byte_skip = h.byte_skip > 0 ? uint64_t(h.byte_skip) : 0;
    src.data_at_end = h.byte_skip == -1;
    src.big_endian = h.big_endian;
    if (h.data_file.empty()) {
        if (!h.blank_line)
            fail(path, "field 'data file' is missing and no blank line separates attached data "
                       "from the header.");
        src.path = path;
        src.offset = h.header_bytes;
    } else {
        src.path = h.data_file[0] == '/' ? h.data_file : folderOf(path) + h.data_file;
        src.offset = 0;
    }
    volume_detail::readSamples(src, options, &v);
    if (h.placement.source != "none") volume_detail::placeVolume(&v, h.placement, h.placement.source);
    return v;
}

}  // namespace isoplane
