// SPDX-License-Identifier: BSD-3-Clause
// Internal to formats/volume: turning "these bytes of that file hold X*Y*Z samples of type T"
// into a Volume's data, by mapping the file when no conversion is needed and reading it into an
// aligned heap buffer otherwise. Every reader (NRRD, NIfTI-1, raw, HDF5) ends here, so the size,
// overflow and truncation checks live in one place.
#pragma once

#include "formats/volume/volume.h"

#include <zlib.h>

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace isoplane {
namespace volume_detail {

// Largest sample block accepted (1 TiB): far beyond any machine this runs on, small enough that
// every byte offset computed from it fits in 64 bits with room to spare.
constexpr uint64_t kMaxVolumeBytes = uint64_t(1) << 40;

// Throws Error("<file>: <message>") — every reader's messages start with the file they are about.
[[noreturn]] void fail(const std::string& file, const std::string& message);

// dims[0]*dims[1]*dims[2]*scalarSize(type), checking each dim >= 1, the product for overflow and
// the result against kMaxVolumeBytes; `field` names the header field the dims came from.
uint64_t checkedByteCount(const std::array<size_t, 3>& dims, ScalarType type,
                          const std::string& file, const std::string& field);

// Deflate's largest expansion (zlib's technical details: 1032:1).
constexpr uint64_t kMaxDeflateRatio = 1032;

// Throws Error naming `file` when `bytes` exceed the machine's physical memory, the memory
// available now (MemAvailable) or the process's address-space or data limits.
void checkAllocation(uint64_t bytes, const std::string& file);

// A 64-byte-aligned heap block of `bytes` owned by the returned pointer. Throws when `bytes` is
// refused by checkAllocation or the allocation fails:
// a volume that cannot fit is reported, never half-loaded or swapped to death.
std::shared_ptr<uint8_t> allocateSamples(uint64_t bytes, const std::string& file);

// Reverses the byte order of `count` samples of `size` bytes each, in place.
void byteSwapSamples(void* data, uint64_t count, size_t size);

bool hostIsBigEndian();

// The first bytes of the regular file open on `fd` (`file_size`: its fstat size), at most `limit`;
// *more, where asked, tells whether the file goes on past them. The buffer is sized by the file
// first (a byte more shows that it grew) and made `limit` bytes only for a file that long: a
// zero-filled buffer of `limit` bytes is a page fault a page, for a header of a few lines. A read
// error ends the bytes early, as the file's end does.
std::vector<char> readFileStart(int fd, int64_t file_size, size_t limit, bool* more = nullptr);

// Where the samples of an uncompressed or gzip-compressed stream are.
struct SampleSource {
    std::string path;            // the file holding the samples
    std::string named_as;        // the file messages name (the header, for detached NRRD)
    bool gzip = false;           // the samples are a gzip stream starting at `offset`
    bool require_gzip = false;   // with gzip: reject a stream that is not gzip-compressed
    uint64_t offset = 0;         // bytes of `path` before the data (or before the gzip stream)
    uint64_t line_skip = 0;      // then this many '\n'-terminated lines of `path` are skipped
    uint64_t byte_skip = 0;      // then this many bytes (of the decompressed stream, for gzip)
    bool data_at_end = false;    // raw only: the samples are the last bytes of the file
    bool big_endian = false;     // byte order of the stored samples
    std::string offset_field = "byte skip";  // header field that places the data, for messages
    std::string dims_field = "sizes";        // header field that gave the dims, for messages
};

// Fills volume->data/owner/mapped from `source`; volume->dims and ->type must be set (and
// checked with checkedByteCount). Raw samples in host byte order that start at a multiple of
// the sample size are memory-mapped read-only when options.allow_mmap; everything else is read
// into a 64-byte-aligned heap buffer and byte-swapped to host order, so data is always aligned. Throws when the file is missing, shorter than the samples, or not valid gzip.
void readSamples(const SampleSource& source, const VolumeLoadOptions& options, Volume* volume);

// A gzFile that closes itself.
struct GzCloser {
    void operator()(gzFile_s* gz) const { gzclose(gz); }
};
using GzFile = std::unique_ptr<gzFile_s, GzCloser>;

// Reads up to `bytes` from `gz` into `dst` (any size; gzread takes 32-bit counts); returns the
// bytes read, which is less than asked only at the end of the stream. Throws on a corrupt stream,
// naming `file` (the header) and `stream` (the file holding the stream).
uint64_t gzReadFully(gzFile gz, void* dst, uint64_t bytes, const std::string& file,
                     const std::string& stream);
// Reads and discards `bytes`; returns how many were there.
uint64_t gzSkip(gzFile gz, uint64_t bytes, const std::string& file, const std::string& stream);

}  // namespace volume_detail
}  // namespace isoplane
