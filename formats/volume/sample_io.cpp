// SPDX-License-Identifier: BSD-3-Clause
// Sample blocks: mapping, reading, gzip, byte order (formats/volume/SPEC.md).
#include "formats/volume/sample_io.h"

#include "common/huge_pages.h"

#include "runtime/isoplane.h"
#include "runtime/mapped_files.h"
#include "runtime/regular_file.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace isoplane {
namespace volume_detail {

void fail(const std::string& file, const std::string& message) {
    throw Error(file + ": " + message);
}

uint64_t checkedByteCount(const std::array<size_t, 3>& dims, ScalarType type,
                          const std::string& file, const std::string& field) {
    uint64_t bytes = scalarSize(type);
    for (int a = 0; a < 3; ++a) {
        if (dims[a] < 1)
            fail(file, "field '" + field + "' gives axis " + std::to_string(a) + " size " +
                           std::to_string(dims[a]) + "; every axis needs at least 1 sample.");
        // Dividing first keeps the test itself from overflowing.
        if (dims[a] > kMaxVolumeBytes / bytes)
            fail(file, "field '" + field + "' describes more than 2^40 bytes of samples (" +
                           std::to_string(dims[0]) + " x " + std::to_string(dims[1]) + " x " +
                           std::to_string(dims[2]) + " " + scalarTypeName(type) + ").");
        bytes *= dims[a];
    }
    return bytes;
}

namespace {

// MemAvailable of /proc/meminfo in bytes (the kernel's estimate of what can be allocated without
// swapping), or 0 when it cannot be read.
uint64_t availableMemory() {
    FILE* f = std::fopen("/proc/meminfo", "r");
    if (!f) return 0;
    char line[256];
    unsigned long long kb = 0;
    bool found = false;
    while (!found && std::fgets(line, sizeof line, f)) found = std::sscanf(line, "MemAvailable: %llu kB", &kb) == 1;
    std::fclose(f);
    return found ? uint64_t(kb) * 1024 : 0;
}

}  // namespace

void checkAllocation(uint64_t bytes, const std::string& file) {
    const std::string hint = file.compare(0, 8, "builtin:") == 0
                                 ? std::string(".")
                                 : std::string("; stored as little-endian raw data it would be memory-mapped instead.");
    const long pages = sysconf(_SC_PHYS_PAGES);
    const long page_size = sysconf(_SC_PAGESIZE);
    const uint64_t physical = pages > 0 && page_size > 0 ? uint64_t(pages) * uint64_t(page_size) : 0;
    if (physical > 0 && bytes > physical)
        fail(file, "the samples need " + std::to_string(bytes) + " bytes in memory, more than this machine's " +
                       std::to_string(physical) + " bytes of physical memory" + hint);
    // Physical memory is not what a process can have: other programs hold some, and limits
    // (ulimit -v, -d; a container's) hold back more. Refusing here, before the allocation and
    // before inflating a gzip stream, turns "killed by the OOM killer after a minute" into a
    // sentence.
    const uint64_t available = availableMemory();
    if (available > 0 && bytes > available)
        fail(file, "the samples need " + std::to_string(bytes) + " bytes in memory, more than the " +
                       std::to_string(available) + " bytes available now (MemAvailable; " + std::to_string(physical) +
                       " bytes of physical memory)" + hint);
    // A bound of the caller's own, for processes whose limits the kernel cannot state: a fuzzer
    // or a sanitizer reserves terabytes of address space, so ulimit -v is not available to them.
    if (const char* cap = std::getenv("ISOPLANE_MAX_MEMORY")) {
        char* end = nullptr;
        const unsigned long long limit = std::strtoull(cap, &end, 10);
        if (end != cap && *end == '\0' && bytes > limit)
            fail(file, "the samples need " + std::to_string(bytes) + " bytes in memory, more than the " +
                           std::to_string(limit) + " bytes ISOPLANE_MAX_MEMORY allows" + hint);
    }
    for (const auto& [resource, name] : {std::pair<int, const char*>{RLIMIT_AS, "address space"},
                                         std::pair<int, const char*>{RLIMIT_DATA, "data segment"}}) {
        rlimit limit{};
        if (getrlimit(resource, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY && bytes > uint64_t(limit.rlim_cur))
            fail(file, "the samples need " + std::to_string(bytes) + " bytes in memory, more than this process's " +
                           name + " limit of " + std::to_string(uint64_t(limit.rlim_cur)) + " bytes (ulimit)" + hint);
    }
}

std::shared_ptr<uint8_t> allocateSamples(uint64_t bytes, const std::string& file) {
    checkAllocation(bytes, file);
    const size_t size = size_t(std::max<uint64_t>(bytes, 1));
    void* p = nullptr;
    try {
        p = allocateLarge(size);
    } catch (const std::bad_alloc&) {
        fail(file, "cannot allocate " + std::to_string(bytes) + " bytes for the samples.");
    }
    return std::shared_ptr<uint8_t>(static_cast<uint8_t*>(p), [size](uint8_t* q) { releaseLarge(q, size); });
}

namespace {

// Reverses the bytes of each of count words of type U (unaligned) with the compiler's byte swap.
template <class U, class Swap>
void swapWords(uint8_t* p, uint64_t count, Swap swap) {
    for (uint64_t i = 0; i < count; ++i) {
        U v;
        std::memcpy(&v, p + sizeof(U) * i, sizeof(U));
        v = swap(v);
        std::memcpy(p + sizeof(U) * i, &v, sizeof(U));
    }
}

}  // namespace

void byteSwapSamples(void* data, uint64_t count, size_t size) {
    uint8_t* p = static_cast<uint8_t*>(data);
    switch (size) {
        case 1: return;
        case 2: return swapWords<uint16_t>(p, count, [](uint16_t v) { return __builtin_bswap16(v); });
        case 4: return swapWords<uint32_t>(p, count, [](uint32_t v) { return __builtin_bswap32(v); });
        case 8: return swapWords<uint64_t>(p, count, [](uint64_t v) { return __builtin_bswap64(v); });
        default:
            for (uint64_t i = 0; i < count; ++i) std::reverse(p + size * i, p + size * (i + 1));
    }
}

bool hostIsBigEndian() {
    const uint16_t probe = 1;
    uint8_t first;
    std::memcpy(&first, &probe, 1);
    return first == 0;
}

std::vector<char> readFileStart(int fd, int64_t file_size, size_t limit, bool* more) {
    std::vector<char> text(std::min(limit, size_t(std::max<int64_t>(file_size, 0)) + 1));
    size_t got = 0;
    for (;;) {
        if (got == text.size() && got < limit) text.resize(limit);
        if (got == text.size()) break;
        const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        got += size_t(n);
    }
    if (more) {
        char next = 0;
        ssize_t n;
        do n = got == limit ? ::read(fd, &next, 1) : 0;
        while (n < 0 && errno == EINTR);
        *more = n > 0;
    }
    text.resize(got);
    return text;
}

uint64_t gzReadFully(gzFile gz, void* dst, uint64_t bytes, const std::string& file,
                     const std::string& stream) {
    uint8_t* out = static_cast<uint8_t*>(dst);
    uint64_t done = 0;
    while (done < bytes) {
        const unsigned chunk = unsigned(std::min<uint64_t>(bytes - done, uint64_t(1) << 30));
        const int got = gzread(gz, out + done, chunk);
        if (got < 0) {
            int code = 0;
            const char* why = gzerror(gz, &code);
            std::string reason = why ? why : "?";
            // zlib prefixes its message with "<fd:N>: " for gzdopen'ed files.
            if (reason.compare(0, 4, "<fd:") == 0 && reason.find(": ") != std::string::npos)
                reason = reason.substr(reason.find(": ") + 2);
            fail(file, "the gzip stream of '" + stream + "' is corrupt (zlib: " + reason + ").");
        }
        if (got == 0) break;
        done += uint64_t(got);
    }
    return done;
}

uint64_t gzSkip(gzFile gz, uint64_t bytes, const std::string& file, const std::string& stream) {
    std::vector<uint8_t> scratch(size_t(std::min<uint64_t>(bytes, 1 << 16)));
    uint64_t done = 0;
    while (done < bytes) {
        const uint64_t want = std::min<uint64_t>(bytes - done, scratch.size());
        const uint64_t got = gzReadFully(gz, scratch.data(), want, file, stream);
        done += got;
        if (got < want) break;
    }
    return done;
}

namespace {

struct Fd {
    int fd = -1;
    ~Fd() {
        if (fd >= 0) close(fd);
    }
};

std::string errnoText() { return std::strerror(errno); }

// Offset just past `lines` newline characters counted from `offset`.
uint64_t skipLines(int fd, uint64_t offset, uint64_t lines, uint64_t file_size,
                   const SampleSource& src) {
    std::vector<char> buf(1 << 16);
    uint64_t pos = offset;
    while (lines > 0) {
        if (pos >= file_size)
            fail(src.named_as, "field 'line skip' skips " + std::to_string(src.line_skip) +
                                   " lines but data file '" + src.path + "' ends first.");
        const ssize_t got = pread(fd, buf.data(), buf.size(), off_t(pos));
        if (got <= 0) fail(src.named_as, "cannot read data file '" + src.path + "': " + errnoText() + ".");
        ssize_t i = 0;
        for (; i < got && lines > 0; ++i)
            if (buf[size_t(i)] == '\n') --lines;
        pos += uint64_t(i);
    }
    return pos;
}

void readRaw(int fd, uint64_t file_size, uint64_t start, uint64_t bytes, bool swap,
             const SampleSource& src, const VolumeLoadOptions& options, Volume* volume) {
    // A mapping starts on a page, so the samples are aligned only when their offset is; an
    // unaligned start is copied to keep every `as<T>()` pointer aligned.
    if (options.allow_mmap && !swap && start % scalarSize(volume->type) == 0) {
        const uint64_t page = uint64_t(sysconf(_SC_PAGESIZE));
        const uint64_t map_start = start / page * page;
        const size_t map_len = size_t(bytes + (start - map_start));
        void* base = mmap(nullptr, map_len, PROT_READ, MAP_PRIVATE, fd, off_t(map_start));
        if (base != MAP_FAILED) {
            volume->data = static_cast<const uint8_t*>(base) + (start - map_start);
            const int slot = registerMappedFile(base, map_len, src.path);
            volume->owner = std::shared_ptr<const void>(base, [map_len, slot](const void* p) {
                unregisterMappedFile(slot);
                munmap(const_cast<void*>(p), map_len);
            });
            volume->mapped = true;
            return;
        }
        // Falling back to reading is right for file systems without mmap; a volume too large
        // for memory is then reported by allocateSamples.
    }
    (void)file_size;
    std::shared_ptr<uint8_t> buffer = allocateSamples(bytes, src.named_as);
    uint64_t done = 0;
    while (done < bytes) {
        const size_t chunk = size_t(std::min<uint64_t>(bytes - done, uint64_t(1) << 30));
        const ssize_t got = pread(fd, buffer.get() + done, chunk, off_t(start + done));
        if (got < 0 && errno == EINTR) continue;
        if (got <= 0)
            fail(src.named_as, "cannot read data file '" + src.path + "': " +
                                   (got < 0 ? errnoText() : std::string("unexpected end")) + ".");
        done += uint64_t(got);
    }
    if (swap) byteSwapSamples(buffer.get(), volume->voxelCount(), scalarSize(volume->type));
    volume->data = buffer.get();
    volume->owner = buffer;
    volume->mapped = false;
}

// Opens the data file of src into file; returns its size.
uint64_t openDataFile(const SampleSource& src, Fd& file) {
    struct stat st {};
    std::string problem;
    file.fd = openRegularFile(src.path, &st, &problem);
    if (file.fd >= 0) return uint64_t(st.st_size);
    if (src.path == src.named_as) fail(src.named_as, problem + ".");
    const std::string kCannotOpen = "cannot open: ";
    if (problem.rfind(kCannotOpen, 0) == 0)
        fail(src.named_as, "cannot open data file '" + src.path + "': " + problem.substr(kCannotOpen.size()) + ".");
    fail(src.named_as, "data file '" + src.path + "' is " + problem + ".");
}

// What the header asks for, for the messages about a file that holds less.
std::string sizeMessage(const SampleSource& src, const Volume& volume, uint64_t bytes) {
    return "field '" + src.dims_field + "' (" + std::to_string(volume.dims[0]) + " x " +
           std::to_string(volume.dims[1]) + " x " + std::to_string(volume.dims[2]) + " " +
           scalarTypeName(volume.type) + ") needs " + std::to_string(bytes) + " bytes";
}

// Offset of the first sample of an uncompressed data file, checked against its size.
uint64_t rawStart(const SampleSource& src, uint64_t file_size, uint64_t after_lines, uint64_t bytes,
                  const std::string& size_message) {
    if (src.data_at_end) {
        if (file_size - after_lines < bytes)
            fail(src.named_as, "data file '" + src.path + "' is truncated: it holds " +
                                   std::to_string(file_size - after_lines) + " bytes but " + size_message + ".");
        return file_size - bytes;
    }
    if (src.byte_skip > file_size - after_lines)
        fail(src.named_as, "field '" + src.offset_field + "' skips " + std::to_string(src.byte_skip) +
                               " bytes, beyond the end of '" + src.path + "' (" + std::to_string(file_size) +
                               " bytes).");
    const uint64_t start = after_lines + src.byte_skip;
    if (file_size - start < bytes)
        fail(src.named_as, "data file '" + src.path + "' is truncated: it holds " + std::to_string(file_size - start) +
                               " bytes of samples but " + size_message + ".");
    return start;
}

// The samples of a gzip stream starting at after_lines (after byte_skip decompressed bytes).
void readGzipSamples(Fd& file, uint64_t file_size, uint64_t after_lines, uint64_t bytes, bool swap,
                     const SampleSource& src, const std::string& size_message, Volume* volume) {
    if (lseek(file.fd, off_t(after_lines), SEEK_SET) < 0)
        fail(src.named_as, "cannot seek in '" + src.path + "': " + errnoText() + ".");
    GzFile gz(gzdopen(file.fd, "rb"));
    if (!gz) fail(src.named_as, "cannot open the gzip stream of '" + src.path + "'.");
    file.fd = -1;  // gzclose closes it now
    gzbuffer(gz.get(), 1 << 17);
    const uint64_t skipped = gzSkip(gz.get(), src.byte_skip, src.named_as, src.path);
    if (src.require_gzip && gzdirect(gz.get()))
        fail(src.named_as, "field 'encoding' says gzip but '" + src.path + "' does not hold a gzip stream.");
    if (skipped < src.byte_skip)
        fail(src.named_as, "field '" + src.offset_field + "' skips " + std::to_string(src.byte_skip) +
                               " bytes but the decompressed data of '" + src.path + "' holds only " +
                               std::to_string(skipped) + ".");
    // Deflate expands at most 1032:1, so a stream of n bytes cannot hold more than ~1032 n: a
    // header that declares more is refused before any memory is set aside for it.
    checkAllocation(bytes, src.named_as);
    const uint64_t stream_bytes = file_size - after_lines;
    if (!gzdirect(gz.get()) && bytes + src.byte_skip > stream_bytes * kMaxDeflateRatio + 4096)
        fail(src.named_as, "the gzip stream of '" + src.path + "' holds " + std::to_string(stream_bytes) +
                               " bytes, which inflate to at most " + std::to_string(stream_bytes * kMaxDeflateRatio) +
                               ", but " + size_message + ".");
    std::shared_ptr<uint8_t> buffer = allocateSamples(bytes, src.named_as);
    const uint64_t got = gzReadFully(gz.get(), buffer.get(), bytes, src.named_as, src.path);
    if (src.require_gzip && gzdirect(gz.get()))
        fail(src.named_as, "field 'encoding' says gzip but '" + src.path + "' does not hold a gzip stream.");
    if (got < bytes)
        fail(src.named_as, "data file '" + src.path + "' is truncated: it decompresses to " + std::to_string(got) +
                               " bytes of samples but " + size_message + ".");
    if (swap) byteSwapSamples(buffer.get(), volume->voxelCount(), scalarSize(volume->type));
    volume->data = buffer.get();
    volume->owner = buffer;
    volume->mapped = false;
}

}  // namespace

void readSamples(const SampleSource& src, const VolumeLoadOptions& options, Volume* volume) {
    const uint64_t bytes = checkedByteCount(volume->dims, volume->type, src.named_as, src.dims_field);
    const bool swap = src.big_endian != hostIsBigEndian() && scalarSize(volume->type) > 1;
    Fd file;
    const uint64_t file_size = openDataFile(src, file);
    if (src.offset > file_size)
        fail(src.named_as, "the data would start at byte " + std::to_string(src.offset) + ", beyond the end of '" +
                               src.path + "' (" + std::to_string(file_size) + " bytes).");
    const uint64_t after_lines = skipLines(file.fd, src.offset, src.line_skip, file_size, src);
    const std::string size_message = sizeMessage(src, *volume, bytes);
    if (!src.gzip) {
        const uint64_t start = rawStart(src, file_size, after_lines, bytes, size_message);
        readRaw(file.fd, file_size, start, bytes, swap, src, options, volume);
        return;
    }
    readGzipSamples(file, file_size, after_lines, bytes, swap, src, size_message, volume);
}

}  // namespace volume_detail
}  // namespace isoplane
