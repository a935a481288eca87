// Whole-file reads and atomic whole-file writes for the image formats (internal to formats/image).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace isoplane {
namespace image_detail {

// The file's bytes; throws Error naming the file when it cannot be opened or read.
std::vector<uint8_t> readWholeFile(const std::string& path, const char* what);

// Writes bytes to a temporary file in the same directory, then renames it over path, so a reader
// never sees a half-written image. Throws Error naming the file; leaves no temporary behind.
void writeFileAtomic(const std::string& path, const std::vector<uint8_t>& bytes, const char* what);

}  // namespace image_detail
}  // namespace isoplane
