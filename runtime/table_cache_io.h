// SPDX-License-Identifier: BSD-3-Clause
// The file primitives of the decompressed-table cache (runtime/table_cache.cpp): trust checks of
// what it opens, whole reads and writes, temporaries' names, private memory and the chunked
// SHA-256 of entries. Internal to the runtime; the cache's interface is runtime/table_cache.h.
#pragma once

#include <signal.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdint>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include "runtime/sha256.h"

namespace isoplane {
namespace table_cache_io {

// Why a file or folder of the cache, by its fstat, cannot be trusted; "" when it can: it must be
// the user's own and writable by no one else.
std::string untrusted(const struct stat& st);

// Writes all `size` bytes, retrying short writes and EINTR; false with errno set on failure.
bool writeAll(int fd, const void* data, uint64_t size);

// Reads `size` bytes at `offset` into p, retrying short reads and EINTR; false when they are not all there.
bool readAll(int fd, uint8_t* p, uint64_t size, uint64_t offset);

// Blocks SIGXFSZ in this thread while the cache writes, so that a write past RLIMIT_FSIZE fails
// with EFBIG instead of ending the process; a signal the writes raised meanwhile is taken off
// the pending set before the old mask is back. Thread-local: the process's dispositions stay
// the application's.
class FileSizeSignalBlock {
public:
    FileSizeSignalBlock() {
        sigemptyset(&set_);
        sigaddset(&set_, SIGXFSZ);
        pthread_sigmask(SIG_BLOCK, &set_, &old_);
    }
    ~FileSizeSignalBlock() {
        const timespec zero{0, 0};
        if (!sigismember(&old_, SIGXFSZ))
            while (sigtimedwait(&set_, nullptr, &zero) == SIGXFSZ) {
            }
        pthread_sigmask(SIG_SETMASK, &old_, nullptr);
    }

private:
    sigset_t set_, old_;
};

// A temporary's name for the entry `name`: the entry's name, a mark, the writer's process id
// and a random tail, so that concurrent writers never share one.
std::string temporaryName(const std::string& name);

// The writer's process id in a temporary's name, or 0 when the name is not one of ours.
long temporaryOwner(const std::string& name);

// Private anonymous memory of `bytes` bytes, unmapped with the last reference; null when it cannot be mapped.
std::shared_ptr<uint8_t> anonymousMemory(uint64_t bytes);

// Digests are over chunks: SHA-256(prefix || SHA-256(chunk 0) || SHA-256(chunk 1) || ...), so that
// a hit hashes (and reads) its chunks on every core instead of one.
constexpr uint64_t kDigestChunkBytes = uint64_t(4) << 20;

// The chunked digest of bytes that arrive in pieces (the writer's).
class ChunkedDigest {
public:
    explicit ChunkedDigest(const std::string& prefix) : prefix_(prefix) {}
    void update(const void* data, uint64_t size) {
        const uint8_t* p = static_cast<const uint8_t*>(data);
        while (size > 0) {
            const uint64_t take = std::min(size, kDigestChunkBytes - in_chunk_);
            chunk_.update(p, size_t(take));
            in_chunk_ += take, p += take, size -= take;
            if (in_chunk_ == kDigestChunkBytes) closeChunk();
        }
    }
    void digest(uint8_t out[32]) {
        if (in_chunk_ > 0) closeChunk();
        Sha256 hash;
        hash.update(prefix_.data(), prefix_.size());
        hash.update(digests_.data(), digests_.size());
        hash.digest(out);
    }

private:
    void closeChunk() {
        uint8_t d[32];
        chunk_.digest(d);
        digests_.insert(digests_.end(), d, d + 32);
        chunk_ = Sha256();
        in_chunk_ = 0;
    }
    std::string prefix_;
    Sha256 chunk_;
    uint64_t in_chunk_ = 0;
    std::vector<uint8_t> digests_;
};

// The same digest of `size` bytes, its chunks hashed on up to 8 threads: of `bytes`, or, with
// fd >= 0, of the file's first `size` bytes, each chunk read into read_into by the thread that
// hashes it. False when a read comes short.
bool parallelDigest(const std::string& prefix, uint64_t size, uint8_t out[32], const uint8_t* bytes, int fd = -1,
                    uint8_t* read_into = nullptr);

}  // namespace table_cache_io
}  // namespace isoplane
