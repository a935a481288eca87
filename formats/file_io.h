// Whole-file reads and atomic whole-file writes, shared by every writer of isoplane's formats
// (tables, images, manifests): a reader never sees a half-written file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace isoplane {

// The file's bytes; throws Error naming `what` and the file when it cannot be opened or read.
std::vector<uint8_t> readWholeFile(const std::string& path, const char* what = "file");

// Writes the bytes to a new temporary file in the destination's folder (mkstemp), gives it the
// usual permissions (0666 less the umask), flushes it to disk (fsync), then renames it over
// `path`, which POSIX makes atomic within a file system. Throws Error naming `what` and the file;
// leaves no temporary file behind.
void writeFileAtomically(const std::string& path, const void* data, size_t size, const char* what = "file");
inline void writeFileAtomically(const std::string& path, const std::vector<uint8_t>& bytes, const char* what = "file") {
    writeFileAtomically(path, bytes.data(), bytes.size(), what);
}

}  // namespace isoplane
