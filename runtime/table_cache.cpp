// SPDX-License-Identifier: BSD-3-Clause
// The decompressed-table cache (runtime/table_cache.h). The runtime depends on the standard
// library and zstd only, so the folder checks, the atomic write and the sweep are its own.
#include "runtime/table_cache.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <map>
#include <mutex>
#include <random>
#include <system_error>
#include <thread>
#include <tuple>

#include "runtime/crc32.h"
#include "runtime/mapped_files.h"
#include "runtime/sha256.h"
#include "runtime/table_cache_io.h"

namespace isoplane {
namespace {

using namespace table_cache_io;

// Part of every key: a change to the entry format gives every entry a new name.
constexpr char kLayoutVersion[] = "isoplane table cache entry 3";
constexpr char kEntrySuffix[] = ".raw.iptab";

std::mutex g_settings_mutex;
bool g_settings_set = false;
TableCacheSettings g_settings;

std::string environment(const char* name) {
    const char* value = std::getenv(name);
    return value ? std::string(value) : std::string();
}

bool switchedOff(const std::string& value) {
    return value == "0" || value == "off" || value == "no" || value == "false";
}

bool endsWith(const std::string& s, const std::string& tail) {
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}


// mkdir -p of the folders above the cache folder, each new one private to the user, as the XDG
// base directory rules ask.
void makeParents(const std::string& folder) {
    for (size_t end = folder.find('/', 1); end != std::string::npos; end = folder.find('/', end + 1)) {
        const std::string prefix = folder.substr(0, end);
        if (::mkdir(prefix.c_str(), 0700) != 0 && errno != EEXIST)
            throw Error("table cache: cannot create the folder '" + prefix + "': " + std::strerror(errno));
    }
}


}  // namespace

void setTableCacheSettings(const TableCacheSettings& settings) {
    if (!settings.folder.empty() && settings.folder[0] != '/')
        throw Error("table cache: the folder '" + settings.folder + "' is a relative path; the cache needs an absolute one");
    std::lock_guard<std::mutex> lock(g_settings_mutex);
    g_settings = settings;
    g_settings_set = true;
}

void resetTableCacheSettings() {
    std::lock_guard<std::mutex> lock(g_settings_mutex);
    g_settings = TableCacheSettings{};
    g_settings_set = false;
}

TableCacheConfig tableCacheConfig() {
    TableCacheSettings settings;
    bool set;
    {
        std::lock_guard<std::mutex> lock(g_settings_mutex);
        settings = g_settings;
        set = g_settings_set;
    }
    TableCacheConfig out;
    out.enabled = set ? settings.enabled : !switchedOff(environment("ISOPLANE_TABLE_CACHE"));
    if (!out.enabled) return out;
    const std::string max_mb = environment("ISOPLANE_CACHE_MAX_MB");
    if (set && settings.max_bytes > 0) out.max_bytes = settings.max_bytes;
    else if (!max_mb.empty() && std::strtoull(max_mb.c_str(), nullptr, 10) > 0)
        out.max_bytes = std::strtoull(max_mb.c_str(), nullptr, 10) << 20;
    out.folder = set ? settings.folder : std::string();
    if (out.folder.empty()) out.folder = environment("ISOPLANE_CACHE_DIR");
    if (!out.folder.empty() && out.folder[0] != '/') {
        out.problem = "table cache: ISOPLANE_CACHE_DIR '" + out.folder +
                      "' is a relative path, which would put the cache wherever the program runs; set an absolute "
                      "folder (the cache is not used)";
    } else if (out.folder.empty()) {
        const std::string xdg = environment("XDG_CACHE_HOME");
        const std::string home = environment("HOME");
        // XDG: a relative XDG_CACHE_HOME is invalid and to be ignored.
        if (!xdg.empty() && xdg[0] == '/') out.folder = xdg + "/isoplane";
        else if (!home.empty() && home[0] == '/') out.folder = home + "/.cache/isoplane";
        else out.problem = "table cache: neither XDG_CACHE_HOME nor HOME names an absolute folder (the cache is not used)";
    }
    while (out.folder.size() > 1 && out.folder.back() == '/') out.folder.pop_back();
    if (!out.problem.empty()) out.enabled = false, out.folder.clear();
    return out;
}

std::string tableCacheFolder() {
    const TableCacheConfig config = tableCacheConfig();
    return config.enabled ? config.folder : std::string();
}

TableCacheFolder::TableCacheFolder(const std::string& path) : path_(path) {
    try {
        open();
    } catch (const Error& e) {
        problem_ = e.what();
    }
}

void TableCacheFolder::open() {
    const std::string name = "table cache: the folder '" + path_ + "'";
    unsafe_ = true;
    if (path_.empty() || path_[0] != '/') throw Error(name + " is not an absolute path");
    unsafe_ = false;
    makeParents(path_);
    if (::mkdir(path_.c_str(), 0700) != 0 && errno != EEXIST)
        throw Error("table cache: cannot create the folder '" + path_ + "': " + std::strerror(errno));
    fd_ = ::open(path_.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    unsafe_ = true;
    if (fd_ < 0) {
        const int err = errno;
        struct stat st {};
        if (::lstat(path_.c_str(), &st) == 0 && S_ISLNK(st.st_mode))
            throw Error(name + " is a symbolic link, and the cache follows none; name the real folder (the cache is not used)");
        if (err == ENOTDIR) throw Error(name + " is not a folder (the cache is not used)");
        unsafe_ = false;
        throw Error("table cache: cannot open the folder '" + path_ + "': " + std::strerror(err));
    }
    struct stat st {};
    const std::string problem = ::fstat(fd_, &st) != 0 ? std::string("cannot be examined") : untrusted(st);
    if (problem.empty()) {
        unsafe_ = false;
        return;
    }
    ::close(fd_);
    fd_ = -1;
    throw Error(name + " " + problem + ", so another user could plant tables in it (the cache is not used)");
}

TableCacheFolder::~TableCacheFolder() {
    if (fd_ >= 0) ::close(fd_);
}

void tableCacheEntryDigest(const std::string& key, const uint8_t* raw_copy, uint64_t size, uint8_t out[32]) {
    parallelDigest(key, size, out, raw_copy);
}

namespace {

template <typename T>
void hashValue(Sha256& hash, T value) {
    hash.update(&value, sizeof value);
}

}  // namespace

std::string tableCacheKey(const SourceIdentity& source, const TableFileHeader& header,
                          const std::vector<SectionRecord>& records) {
    Sha256 hash;
    hash.update(kLayoutVersion, sizeof kLayoutVersion);
    for (const uint64_t v : {source.device, source.inode, source.size}) hashValue(hash, v);
    for (const int64_t v : {source.mtime_s, source.mtime_ns, source.ctime_s, source.ctime_ns}) hashValue(hash, v);
    hash.update(&header, sizeof header);
    hash.update(records.data(), records.size() * sizeof(SectionRecord));
    uint8_t digest[32];
    hash.digest(digest);
    char hex[65];
    for (int i = 0; i < 32; ++i) std::snprintf(hex + 2 * i, 3, "%02x", digest[i]);
    return std::string(hex, 64);
}

void tableCacheSourceDigest(const void* source_bytes, uint64_t size, uint8_t out[32]) {
    parallelDigest(std::string(kLayoutVersion, sizeof kLayoutVersion), size, out, static_cast<const uint8_t*>(source_bytes));
}

std::string tableCacheEntryName(const std::string& source_path, const std::string& key) {
    std::string name = source_path.substr(source_path.find_last_of('/') + 1);
    if (endsWith(name, ".iptab")) name.resize(name.size() - 6);
    // Room for the key, the suffix and a temporary's tail within NAME_MAX.
    if (name.size() > 100) name.resize(100);
    return name + "." + key + kEntrySuffix;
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

namespace {

// Opens the entry for reading if it is there and trustworthy; -1 with `entry` saying why not.
int openEntry(const TableCacheFolder& folder, const std::string& name, TableCacheEntry& entry, struct stat& st) {
    const std::string file = "table cache entry '" + folder.path() + "/" + name + "'";
    // O_NONBLOCK: a FIFO planted under the name must not block the open.
    const int fd = ::openat(folder.fd(), name.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        if (errno == ENOENT) return -1;
        entry.status = TableCacheEntry::Status::Unsafe;
        entry.problem = file + (errno == ELOOP ? std::string(" is a symbolic link") : " cannot be opened: " + std::string(std::strerror(errno)));
        return -1;
    }
    std::string problem;
    if (::fstat(fd, &st) != 0) problem = "cannot be examined";
    else if (!S_ISREG(st.st_mode)) problem = "is not a regular file";
    // The cache renames each entry into place once, so a second name for it is not the cache's.
    else if (st.st_nlink != 1) problem = "has " + std::to_string(st.st_nlink) + " hard links, not 1";
    else problem = untrusted(st);
    if (problem.empty()) return fd;
    ::close(fd);
    entry.status = TableCacheEntry::Status::Unsafe;
    entry.problem = file + " " + problem;
    return -1;
}

}  // namespace

namespace {

// The entry's raw copy mapped privately and read-only, or null.
std::shared_ptr<const uint8_t> mapEntry(int fd, uint64_t bytes, const std::string& path) {
    void* p = ::mmap(nullptr, size_t(bytes), PROT_READ, MAP_PRIVATE, fd, 0);
    if (p == MAP_FAILED) return nullptr;
    const int registered = registerMappedFile(p, size_t(bytes), path);
    return std::shared_ptr<const uint8_t>(static_cast<const uint8_t*>(p), [bytes, registered](const uint8_t* q) {
        unregisterMappedFile(registered);
        ::munmap(const_cast<uint8_t*>(q), size_t(bytes));
    });
}

// The entry's bytes into private memory, the digest checked when `verify`; "" or the problem.
std::string copyEntry(int fd, const std::string& key, const RawCopyLayout& layout, bool verify, TableCacheEntry& entry) {
    const uint64_t expected = layout.file_bytes + kTableCacheDigestBytes + kTableCacheSourceDigestBytes;
    std::shared_ptr<uint8_t> memory = anonymousMemory(expected);
    if (!memory) return "does not fit in memory";
    uint8_t digest[32];
    const bool read = verify ? parallelDigest(key, layout.file_bytes, digest, nullptr, fd, memory.get())
                             : readAll(fd, memory.get(), layout.file_bytes, 0);
    if (!read || !readAll(fd, memory.get() + layout.file_bytes, expected - layout.file_bytes, layout.file_bytes))
        return "shrank or could not be read";
    if (verify && std::memcmp(digest, memory.get() + layout.file_bytes, sizeof digest) != 0)
        return "does not match its SHA-256 (changed or damaged)";
    ::mprotect(memory.get(), size_t(expected), PROT_READ);
    entry.bytes = std::move(memory);
    return "";
}

}  // namespace

TableCacheEntry readTableCacheEntry(const TableCacheFolder& folder, const std::string& name, const std::string& key,
                                    const RawCopyLayout& layout, TableCacheRead how) {
    TableCacheEntry entry;
    struct stat st {};
    const int fd = openEntry(folder, name, entry, st);
    if (fd < 0) return entry;
    const std::string file = "table cache entry '" + folder.path() + "/" + name + "'";
    const uint64_t expected = layout.file_bytes + kTableCacheDigestBytes + kTableCacheSourceDigestBytes;
    entry.status = TableCacheEntry::Status::Damaged;
    std::string problem;
    if (uint64_t(st.st_size) != expected) {
        problem = "has " + std::to_string(st.st_size) + " bytes, not the " + std::to_string(expected) + " its source implies";
    } else if (how == TableCacheRead::Map) {
        // The source digest is read, not mapped: only Verify::Full uses it, and the mapping
        // stays exactly the raw copy.
        entry.bytes = mapEntry(fd, layout.file_bytes, folder.path() + "/" + name);
        if (!entry.bytes) problem = std::string("cannot be mapped: ") + std::strerror(errno);
        else if (!readAll(fd, entry.source_digest, 32, layout.file_bytes + kTableCacheDigestBytes))
            problem = "shrank or could not be read";
    } else {
        problem = copyEntry(fd, key, layout, how == TableCacheRead::CopyVerified, entry);
        if (problem.empty())
            std::memcpy(entry.source_digest, entry.bytes.get() + layout.file_bytes + kTableCacheDigestBytes, 32);
    }
    if (problem.empty() && !matchesRawCopyLayout(entry.bytes.get(), layout.file_bytes, layout))
        problem = "is not the raw copy of its source";
    if (problem.empty()) {
        const timespec times[2] = {{0, UTIME_OMIT}, {0, UTIME_NOW}};
        ::futimens(fd, times);
        entry.status = TableCacheEntry::Status::Read;
        entry.verified = how == TableCacheRead::CopyVerified;
    } else {
        entry.bytes.reset();
        entry.problem = file + " " + problem;
    }
    ::close(fd);
    return entry;
}

namespace {

// The entry's bytes into fd: header, directory, each section after its padding, the digest.
bool writeEntryBytes(int fd, const std::string& key, const RawCopyLayout& layout,
                     const std::vector<const uint8_t*>& section_data, const uint8_t* source_digest) {
    static const uint8_t zeros[kSectionAlignment] = {};
    ChunkedDigest hash(key);
    auto put = [&](const void* data, uint64_t size) {
        hash.update(data, size);
        return writeAll(fd, data, size);
    };
    bool ok = put(&layout.header, sizeof(TableFileHeader)) &&
              put(layout.records.data(), layout.records.size() * sizeof(SectionRecord));
    uint64_t at = sizeof(TableFileHeader) + layout.records.size() * sizeof(SectionRecord);
    for (size_t i = 0; ok && i < layout.records.size(); ++i) {
        const SectionRecord& rec = layout.records[i];
        ok = put(zeros, rec.offset - at) && (rec.raw_bytes == 0 || put(section_data[i], rec.raw_bytes));
        at = rec.offset + rec.raw_bytes;
    }
    if (!ok) return false;
    uint8_t digest[32];
    hash.digest(digest);
    const uint8_t no_source_digest[32] = {};
    return writeAll(fd, digest, sizeof digest) && writeAll(fd, source_digest ? source_digest : no_source_digest, 32);
}

}  // namespace

std::string writeTableCacheEntry(const TableCacheFolder& folder, const std::string& name, const std::string& key,
                                 const RawCopyLayout& layout, const std::vector<const uint8_t*>& section_data,
                                 const uint8_t* source_digest) {
    const std::string temporary = temporaryName(name);
    const std::string file = "table cache entry '" + folder.path() + "/" + name + "'";
    FileSizeSignalBlock block;
    // Explicit modes, never the process's umask: 0600 at creation and again by fchmod.
    const int fd = ::openat(folder.fd(), temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600);
    if (fd < 0) return "cannot create a temporary file for the " + file + ": " + std::strerror(errno);
    const char* step = "write";
    bool ok = ::fchmod(fd, 0600) == 0 && writeEntryBytes(fd, key, layout, section_data, source_digest);
    if (ok && ::fsync(fd) != 0) ok = false, step = "flush";
    const int err = errno;
    ok = ::close(fd) == 0 && ok;
    if (ok && ::renameat(folder.fd(), temporary.c_str(), folder.fd(), name.c_str()) == 0) return "";
    const int final_err = ok ? errno : err;
    ::unlinkat(folder.fd(), temporary.c_str(), 0);
    if (final_err == EFBIG)
        return "cannot write the " + file + ": it exceeds the file size limit (ulimit -f); the table is decompressed in memory";
    return std::string("cannot ") + (ok ? "rename into place" : step) + " the " + file + ": " + std::strerror(final_err);
}

SourceIdentity sourceIdentity(const struct stat& st) {
    SourceIdentity id;
    id.device = uint64_t(st.st_dev), id.inode = uint64_t(st.st_ino), id.size = uint64_t(st.st_size);
    id.mtime_s = st.st_mtim.tv_sec, id.mtime_ns = st.st_mtim.tv_nsec;
    id.ctime_s = st.st_ctim.tv_sec, id.ctime_ns = st.st_ctim.tv_nsec;
    return id;
}

namespace {

struct Remembered {
    std::string key, path;
    std::weak_ptr<const uint8_t> bytes;
    bool verified;
};
using IdentityTuple = std::tuple<uint64_t, uint64_t, uint64_t, int64_t, int64_t, int64_t, int64_t>;
IdentityTuple tupleOf(const SourceIdentity& s) {
    return IdentityTuple(s.device, s.inode, s.size, s.mtime_s, s.mtime_ns, s.ctime_s, s.ctime_ns);
}
std::mutex g_remembered_mutex;
std::map<IdentityTuple, Remembered> g_remembered;

}  // namespace

RememberedEntry rememberedEntry(const SourceIdentity& source) {
    std::lock_guard<std::mutex> lock(g_remembered_mutex);
    const auto it = g_remembered.find(tupleOf(source));
    if (it == g_remembered.end()) return RememberedEntry{};
    return RememberedEntry{it->second.key, it->second.path, it->second.bytes.lock(), it->second.verified};
}

void rememberEntry(const SourceIdentity& source, const RememberedEntry& entry) {
    std::lock_guard<std::mutex> lock(g_remembered_mutex);
    // A bound on what a long-running process keeps: a few hundred bytes per source.
    if (g_remembered.size() >= 1024) g_remembered.clear();
    g_remembered[tupleOf(source)] = Remembered{entry.key, entry.path, entry.bytes, entry.verified};
}

namespace {

struct CacheFile {
    std::string name;
    uint64_t bytes;
    timespec modified;
};

bool olderThan(const timespec& a, const timespec& b) { return a.tv_sec != b.tv_sec ? a.tv_sec < b.tv_sec : a.tv_nsec < b.tv_nsec; }

// A temporary is stale when it has not changed for kTableCacheStaleSeconds and its writer is
// gone, or, since a process id on another host of a shared folder says nothing, after a day.
bool staleTemporary(const std::string& name, const struct stat& st, time_t now) {
    const long pid = temporaryOwner(name);
    const double age = std::difftime(now, st.st_mtim.tv_sec);
    // Earlier versions' mkstemp temporaries (<entry>.tmpXXXXXX) name no process.
    const size_t mark = name.rfind(std::string(kEntrySuffix) + ".tmp");
    if (pid == 0 && mark != std::string::npos && name.size() == mark + std::strlen(kEntrySuffix) + 10)
        return age > kTableCacheStaleSeconds;
    if (pid == 0) return false;
    const bool writer_gone = ::kill(pid_t(pid), 0) != 0 && errno == ESRCH;
    return (age > kTableCacheStaleSeconds && writer_gone) || age > 24 * 3600;
}

}  // namespace

void sweepTableCache(const TableCacheFolder& folder, uint64_t max_bytes, const std::string& keep) {
    const int fd = ::openat(folder.fd(), ".", O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    DIR* dir = fd >= 0 ? ::fdopendir(fd) : nullptr;
    if (!dir) {
        if (fd >= 0) ::close(fd);
        return;
    }
    std::vector<CacheFile> entries;
    uint64_t total = 0;
    const time_t now = std::time(nullptr);
    while (const dirent* d = ::readdir(dir)) {
        const std::string name = d->d_name;
        struct stat st {};
        if (name[0] == '.' || ::fstatat(folder.fd(), name.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0 || !S_ISREG(st.st_mode))
            continue;
        if (staleTemporary(name, st, now)) {
            ::unlinkat(folder.fd(), name.c_str(), 0);
        } else if (endsWith(name, kEntrySuffix) && st.st_uid == geteuid()) {
            entries.push_back({name, uint64_t(st.st_size), st.st_mtim});
            total += uint64_t(st.st_size);
        }
    }
    ::closedir(dir);
    std::sort(entries.begin(), entries.end(), [](const CacheFile& a, const CacheFile& b) { return olderThan(a.modified, b.modified); });
    for (const CacheFile& e : entries) {
        if (total <= max_bytes) break;
        if (e.name == keep) continue;
        if (::unlinkat(folder.fd(), e.name.c_str(), 0) == 0) total -= e.bytes;
    }
}

}  // namespace isoplane
