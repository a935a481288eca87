// The decompressed-table cache (runtime/table_cache.h). The runtime depends on the standard
// library and zstd only, so the atomic write is its own: the cache needs no more than
// temporary file, fsync, rename (a stale temporary file left by a kill is harmless here, it
// never carries a cache file's name).
#include "runtime/table_cache.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "runtime/crc32.h"

namespace isoplane {
namespace {

std::string environment(const char* name) {
    const char* value = std::getenv(name);
    return value ? std::string(value) : std::string();
}

bool switchedOff(const std::string& value) {
    return value == "0" || value == "off" || value == "no" || value == "false";
}

// mkdir -p, each new folder private to the user, as the XDG base directory rules ask.
bool makeFolders(const std::string& folder) {
    struct stat st {};
    if (::stat(folder.c_str(), &st) == 0) return S_ISDIR(st.st_mode);
    const size_t slash = folder.find_last_of('/');
    if (slash != std::string::npos && slash > 0 && !makeFolders(folder.substr(0, slash))) return false;
    return ::mkdir(folder.c_str(), 0700) == 0 || errno == EEXIST;
}

bool writeAll(int fd, const void* data, uint64_t size) {
    const char* p = static_cast<const char*>(data);
    while (size > 0) {
        const ssize_t wrote = ::write(fd, p, size_t(size < (1u << 30) ? size : (1u << 30)));
        if (wrote < 0 && errno == EINTR) continue;
        if (wrote <= 0) return false;
        p += wrote, size -= uint64_t(wrote);
    }
    return true;
}

}  // namespace

std::string tableCacheFolder() {
    if (switchedOff(environment("ISOPLANE_TABLE_CACHE"))) return "";
    std::string folder = environment("ISOPLANE_CACHE_DIR");
    if (folder.empty()) {
        const std::string xdg = environment("XDG_CACHE_HOME");
        const std::string home = environment("HOME");
        // XDG: a relative XDG_CACHE_HOME is invalid and to be ignored.
        if (!xdg.empty() && xdg[0] == '/') folder = xdg + "/isoplane";
        else if (!home.empty()) folder = home + "/.cache/isoplane";
    }
    while (folder.size() > 1 && folder.back() == '/') folder.pop_back();
    return folder;
}

std::string tableCachePath(const std::string& folder, const std::string& source_path, const TableFileHeader& source) {
    std::string name = source_path.substr(source_path.find_last_of('/') + 1);
    const std::string suffix = ".iptab";
    if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
        name.resize(name.size() - suffix.size());
    char key[24];
    std::snprintf(key, sizeof key, ".%08x%08x", unsigned(source.header_crc), unsigned(source.directory_crc));
    return folder + "/" + name + key + ".raw.iptab";
}

RawCopyLayout rawCopyLayout(const TableFileHeader& source, const std::vector<SectionRecord>& source_records) {
    RawCopyLayout out;
    out.header = source;
    out.records = source_records;
    // Sections in the source's directory order, each at the next multiple of 64 and stored raw,
    // no padding after the last (formats/table/table_writer.cpp lays raw files out the same way).
    uint64_t offset = alignUp(sizeof(TableFileHeader) + out.records.size() * sizeof(SectionRecord), kSectionAlignment);
    out.file_bytes = offset;
    for (SectionRecord& rec : out.records) {
        rec.codec = uint16_t(SectionCodec::None);
        rec.offset = offset;
        rec.stored_bytes = rec.raw_bytes;
        rec.stored_crc = rec.raw_crc;
        out.file_bytes = offset + rec.stored_bytes;
        offset = alignUp(out.file_bytes, kSectionAlignment);
    }
    out.header.directory_crc = crc32(out.records.data(), out.records.size() * sizeof(SectionRecord));
    out.header.header_crc = crc32(&out.header, offsetof(TableFileHeader, header_crc));
    return out;
}

bool matchesRawCopyLayout(const void* bytes, uint64_t size, const RawCopyLayout& layout) {
    const size_t directory = layout.records.size() * sizeof(SectionRecord);
    if (size != layout.file_bytes || size < sizeof(TableFileHeader) + directory) return false;
    const uint8_t* p = static_cast<const uint8_t*>(bytes);
    return std::memcmp(p, &layout.header, sizeof(TableFileHeader)) == 0 &&
           std::memcmp(p + sizeof(TableFileHeader), layout.records.data(), directory) == 0;
}

bool writeRawCopy(const std::string& path, const RawCopyLayout& layout, const std::vector<const uint8_t*>& section_data) {
    const size_t slash = path.find_last_of('/');
    if (slash == std::string::npos || !makeFolders(path.substr(0, slash))) return false;
    std::string temporary = path + ".tmpXXXXXX";
    const int fd = ::mkstemp(&temporary[0]);
    if (fd < 0) return false;
    static const uint8_t zeros[kSectionAlignment] = {};
    bool ok = writeAll(fd, &layout.header, sizeof(TableFileHeader)) &&
              writeAll(fd, layout.records.data(), layout.records.size() * sizeof(SectionRecord));
    uint64_t at = sizeof(TableFileHeader) + layout.records.size() * sizeof(SectionRecord);
    for (size_t i = 0; ok && i < layout.records.size(); ++i) {
        const SectionRecord& rec = layout.records[i];
        ok = writeAll(fd, zeros, rec.offset - at) && (rec.raw_bytes == 0 || writeAll(fd, section_data[i], rec.raw_bytes));
        at = rec.offset + rec.raw_bytes;
    }
    // mkstemp makes the file 0600; a cache file is as readable as the folder lets it be.
    ok = ok && ::fchmod(fd, 0644) == 0 && ::fsync(fd) == 0;
    ok = ::close(fd) == 0 && ok;
    ok = ok && ::rename(temporary.c_str(), path.c_str()) == 0;
    if (!ok) ::unlink(temporary.c_str());
    return ok;
}

}  // namespace isoplane
