// SPDX-License-Identifier: BSD-3-Clause
// The table cache's file primitives (runtime/table_cache_io.h).
#include "runtime/table_cache_io.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <random>
#include <system_error>
#include <thread>

namespace isoplane {
namespace table_cache_io {
namespace {

constexpr char kTemporaryMark[] = ".tmp-";

std::string octal(mode_t mode) {
    char text[8];
    std::snprintf(text, sizeof text, "%04o", unsigned(mode & 07777));
    return text;
}

}  // namespace

std::string untrusted(const struct stat& st) {
    if (st.st_uid != geteuid())
        return "is owned by uid " + std::to_string(st.st_uid) + ", not by this user (uid " + std::to_string(geteuid()) + ")";
    if (st.st_mode & (S_IWGRP | S_IWOTH)) return "is writable by its group or by others (mode " + octal(st.st_mode) + ")";
    return "";
}

bool writeAll(int fd, const void* data, uint64_t size) {
    const char* p = static_cast<const char*>(data);
    while (size > 0) {
        const ssize_t wrote = ::write(fd, p, size_t(size < (1u << 30) ? size : (1u << 30)));
        if (wrote < 0 && errno == EINTR) continue;
        if (wrote < 0) return false;
        if (wrote == 0) {
            errno = EIO;
            return false;
        }
        p += wrote, size -= uint64_t(wrote);
    }
    return true;
}

std::string temporaryName(const std::string& name) {
    static std::mutex mutex;
    static std::mt19937_64 random{std::random_device{}()};
    uint64_t r;
    {
        std::lock_guard<std::mutex> lock(mutex);
        r = random();
    }
    char tail[48];
    std::snprintf(tail, sizeof tail, "%s%ld-%016llx", kTemporaryMark, long(getpid()), (unsigned long long)r);
    return name + tail;
}

long temporaryOwner(const std::string& name) {
    const size_t mark = name.rfind(kTemporaryMark);
    if (mark == std::string::npos) return 0;
    char* end = nullptr;
    const long pid = std::strtol(name.c_str() + mark + std::strlen(kTemporaryMark), &end, 10);
    return end && *end == '-' && pid > 0 ? pid : 0;
}

std::shared_ptr<uint8_t> anonymousMemory(uint64_t bytes) {
    void* p = ::mmap(nullptr, size_t(bytes), PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) return nullptr;
    return std::shared_ptr<uint8_t>(static_cast<uint8_t*>(p), [bytes](uint8_t* q) { ::munmap(q, size_t(bytes)); });
}

bool readAll(int fd, uint8_t* p, uint64_t size, uint64_t offset) {
    uint64_t done = 0;
    while (done < size) {
        const ssize_t got = ::pread(fd, p + done, size_t(std::min<uint64_t>(size - done, 1u << 30)), off_t(offset + done));
        if (got < 0 && errno == EINTR) continue;
        if (got <= 0) return false;
        done += uint64_t(got);
    }
    return true;
}

bool parallelDigest(const std::string& prefix, uint64_t size, uint8_t out[32], const uint8_t* bytes, int fd,
                    uint8_t* read_into) {
    const uint64_t chunks = (size + kDigestChunkBytes - 1) / kDigestChunkBytes;
    std::vector<uint8_t> digests(32 * chunks);
    std::atomic<uint64_t> next{0};
    std::atomic<bool> failed{false};
    auto work = [&] {
        for (uint64_t c; (c = next.fetch_add(1)) < chunks;) {
            const uint64_t at = c * kDigestChunkBytes, n = std::min(kDigestChunkBytes, size - at);
            if (fd >= 0 && !readAll(fd, read_into + at, n, at)) {
                failed = true;
                return;
            }
            Sha256 hash;
            hash.update((fd >= 0 ? read_into : bytes) + at, size_t(n));
            hash.digest(&digests[32 * c]);
        }
    };
    const uint64_t cores = std::max(1u, std::thread::hardware_concurrency());
    std::vector<std::thread> pool;
    try {
        for (uint64_t t = 1; t < std::min<uint64_t>({chunks, cores, 8}); ++t) pool.emplace_back(work);
    } catch (const std::system_error&) {  // no more threads: the ones there are do the work
    }
    work();
    for (std::thread& t : pool) t.join();
    if (failed) return false;
    Sha256 hash;
    hash.update(prefix.data(), prefix.size());
    hash.update(digests.data(), digests.size());
    hash.digest(out);
    return true;
}

}  // namespace table_cache_io
}  // namespace isoplane
