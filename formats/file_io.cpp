// SPDX-License-Identifier: BSD-3-Clause
// Atomic writes: temporary file in the destination folder + fsync + rename(2) (formats/file_io.h),
// with the destination checked first and the temporary files removed on the catchable signals.
#include "formats/file_io.h"

#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/uio.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>

#include "runtime/isoplane.h"
#include "runtime/regular_file.h"

namespace isoplane {
namespace {

// The temporary files that exist right now, for the signal handler. A handler may run on any
// thread at any moment, so the table is fixed-size, its slots change state through lock-free
// atomics, and a name is published (state kReady) only once it is complete.
constexpr int kSlots = 64;
enum SlotState : int { kFree = 0, kBusy = 1, kReady = 2 };
struct Slot {
    std::atomic<int> state{kFree};
    char path[PATH_MAX];
};
Slot g_slots[kSlots];
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler reads the slots");

constexpr int kCleanupSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT};

void removeTemporariesAndDie(int sig) {
    for (Slot& s : g_slots)
        if (s.state.load(std::memory_order_acquire) == kReady) ::unlink(s.path);
    // SA_RESETHAND has restored the default action: the signal, pending until this returns,
    // then ends the process as it would have without isoplane.
    ::raise(sig);
}

// With a handler installed, a write past RLIMIT_FSIZE fails with EFBIG instead of killing the
// process, and the writer's own error path reports it and removes its temporary file.
void ignoreFileSizeSignal(int) {}

// Checked at every registration, not once: a handler set up later by the application (or reset
// in a forked child) is respected, and a few sigaction calls are nothing beside a file write.
void installHandlers() {
    for (int sig : kCleanupSignals) {
        struct sigaction old {};
        if (sigaction(sig, nullptr, &old) != 0 || (old.sa_flags & SA_SIGINFO) || old.sa_handler != SIG_DFL) continue;
        struct sigaction sa {};
        sa.sa_handler = removeTemporariesAndDie;
        sigemptyset(&sa.sa_mask);
        sa.sa_flags = SA_RESETHAND;
        sigaction(sig, &sa, nullptr);
    }
    struct sigaction old {};
    if (sigaction(SIGXFSZ, nullptr, &old) == 0 && !(old.sa_flags & SA_SIGINFO) && old.sa_handler == SIG_DFL) {
        struct sigaction sa {};
        sa.sa_handler = ignoreFileSizeSignal;
        sigemptyset(&sa.sa_mask);
        sa.sa_flags = SA_RESTART;
        sigaction(SIGXFSZ, &sa, nullptr);
    }
}

// Registers `path`; -1 when the table is full or the name too long (the file is then only
// removed by the normal error paths, not on a signal).
int registerTemporary(const char* path) {
    installHandlers();
    if (std::strlen(path) >= PATH_MAX) return -1;
    for (int i = 0; i < kSlots; ++i) {
        int expected = kFree;
        if (!g_slots[i].state.compare_exchange_strong(expected, kBusy, std::memory_order_acq_rel)) continue;
        std::strcpy(g_slots[i].path, path);
        g_slots[i].state.store(kReady, std::memory_order_release);
        return i;
    }
    return -1;
}

void unregisterTemporary(int slot) {
    if (slot >= 0) g_slots[slot].state.store(kFree, std::memory_order_release);
}

// Blocks the cleanup signals in this thread for the few instructions between creating a
// temporary file and registering it, so that no signal falls in between.
class SignalBlock {
public:
    SignalBlock() {
        sigset_t set;
        sigemptyset(&set);
        for (int sig : kCleanupSignals) sigaddset(&set, sig);
        pthread_sigmask(SIG_BLOCK, &set, &old_);
    }
    ~SignalBlock() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }

private:
    sigset_t old_;
};

const char* fileKind(mode_t mode) {
    if (S_ISDIR(mode)) return "a folder";
    if (S_ISFIFO(mode)) return "a FIFO";
    if (S_ISCHR(mode)) return "a character device";
    if (S_ISBLK(mode)) return "a block device";
    if (S_ISSOCK(mode)) return "a socket";
    return "not a regular file";
}

[[noreturn]] void refuse(const std::string& path, const char* what, const std::string& is) {
    throw Error("Cannot write " + std::string(what) + " '" + path + "': it " + is +
                "; isoplane writes only regular files, through a temporary file renamed into place, which would "
                "replace it.");
}

}  // namespace

std::vector<uint8_t> readWholeFile(const std::string& path, const char* what) {
    struct stat st {};
    std::string problem;
    const int fd = openRegularFile(path, &st, &problem);
    if (fd < 0) throw Error("Cannot open " + std::string(what) + " '" + path + "' for reading: " + problem + ".");
    std::vector<uint8_t> bytes;
    uint8_t buf[1 << 16];
    int err = 0;
    while (true) {
        const ssize_t n = ::read(fd, buf, sizeof buf);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) err = errno;
        if (n <= 0) break;
        bytes.insert(bytes.end(), buf, buf + n);
    }
    ::close(fd);
    if (err) throw Error("Cannot read " + std::string(what) + " '" + path + "': " + std::strerror(err) + ".");
    return bytes;
}

void checkDestination(const std::string& path, const char* what) {
    struct stat st {};
    if (::lstat(path.c_str(), &st) != 0) {
        if (errno == ENOENT) return;
        throw Error("Cannot write " + std::string(what) + " '" + path + "': " + std::strerror(errno) + ".");
    }
    if (S_ISREG(st.st_mode)) return;
    if (!S_ISLNK(st.st_mode)) refuse(path, what, std::string("is ") + fileKind(st.st_mode));
    char target[PATH_MAX];
    const ssize_t n = ::readlink(path.c_str(), target, sizeof target - 1);
    target[n > 0 ? n : 0] = '\0';
    refuse(path, what, "is a symbolic link (to '" + std::string(target) + "')");
}

void makeFolders(const std::string& dir, const char* what) {
    for (size_t end = dir.find('/', 1);; end = dir.find('/', end + 1)) {
        const std::string prefix = dir.substr(0, end);
        if (!prefix.empty() && ::mkdir(prefix.c_str(), 0755) != 0 && errno != EEXIST)
            throw Error(std::string(what) + ": cannot create the folder '" + prefix + "': " + std::strerror(errno));
        if (end == std::string::npos) break;
    }
    struct stat st {};
    if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
        throw Error(std::string(what) + ": '" + dir + "' is not a folder");
}

namespace {

// Writes every piece to fd, resuming after short writes and EINTR; 0 or the errno of the failure.
int writePieces(int fd, const std::vector<FilePiece>& pieces) {
    std::vector<iovec> left;
    for (const FilePiece& p : pieces)
        if (p.size > 0) left.push_back({const_cast<void*>(p.data), p.size});
    size_t first = 0;
    while (first < left.size()) {
        const int count = int(std::min<size_t>(left.size() - first, IOV_MAX));
        const ssize_t w = ::writev(fd, left.data() + first, count);
        if (w < 0 && errno == EINTR) continue;
        if (w < 0) return errno;
        if (w == 0) return EIO;
        for (size_t done = size_t(w); done > 0;) {
            iovec& v = left[first];
            const size_t take = std::min(done, v.iov_len);
            v.iov_base = static_cast<uint8_t*>(v.iov_base) + take;
            v.iov_len -= take;
            done -= take;
            if (v.iov_len == 0) ++first;
        }
    }
    return 0;
}

// Creates `path`.tmpXXXXXX (six random letters or digits) exclusively, with mode 0666 for the
// kernel to narrow by the umask, so the result is an ordinary user file without reading the
// umask: umask() can only be read by setting it, which for a moment changes the mode of every
// file any other thread creates. Returns the descriptor (name set) or -1 with errno.
int createTemporary(const std::string& path, std::vector<char>& name) {
    static const char kLetters[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
    static std::atomic<uint64_t> counter{0};
    uint64_t seed = uint64_t(getpid()) << 40 ^ uint64_t(time(nullptr)) ^ uint64_t(uintptr_t(&name));
    for (int attempt = 0; attempt < 1000; ++attempt) {
        uint64_t x = seed ^ (counter.fetch_add(1) * 0x9E3779B97F4A7C15ULL);
        x ^= x >> 31, x *= 0xBF58476D1CE4E5B9ULL, x ^= x >> 29;
        std::string candidate = path + ".tmp";
        for (int i = 0; i < 6; ++i, x /= 62) candidate += kLetters[x % 62];
        name.assign(candidate.begin(), candidate.end());
        name.push_back('\0');
        const int fd = ::open(name.data(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
        if (fd >= 0 || errno != EEXIST) return fd;
    }
    errno = EEXIST;
    return -1;
}

}  // namespace

void writeFileAtomically(const std::string& path, const void* data, size_t size, const char* what) {
    writeFileAtomically(path, std::vector<FilePiece>{{data, size}}, what);
}

void writeFileAtomically(const std::string& path, const std::vector<FilePiece>& pieces, const char* what) {
    checkDestination(path, what);
    std::vector<char> name;
    int fd, slot;
    {
        SignalBlock block;
        fd = createTemporary(path, name);
        slot = fd >= 0 ? registerTemporary(name.data()) : -1;
    }
    if (fd < 0)
        throw Error("Cannot create a temporary file next to " + std::string(what) + " '" + path + "': " +
                    std::strerror(errno) + ".");
    auto fail = [&](const char* action, int err) {
        ::unlink(name.data());
        unregisterTemporary(slot);
        throw Error("Cannot " + std::string(action) + " " + std::string(what) + " '" + path + "': " + std::strerror(err) + ".");
    };
    auto failOpen = [&](const char* action, int err) {
        ::close(fd);
        fail(action, err);
    };
    if (const int err = writePieces(fd, pieces)) failOpen("write", err);
    if (::fsync(fd) != 0) failOpen("flush", errno);
    if (::close(fd) != 0) fail("write", errno);
    if (std::rename(name.data(), path.c_str()) != 0) {
        const int err = errno;
        ::unlink(name.data());
        unregisterTemporary(slot);
        throw Error("Cannot move the finished " + std::string(what) + " into place at '" + path + "': " +
                    std::strerror(err) + ".");
    }
    unregisterTemporary(slot);
}

TemporaryFileGuard::TemporaryFileGuard(const std::string& path) : path_(path), slot_(registerTemporary(path.c_str())) {}

TemporaryFileGuard::~TemporaryFileGuard() {
    if (path_.empty()) return;
    ::unlink(path_.c_str());
    unregisterTemporary(slot_);
}

void TemporaryFileGuard::release() {
    unregisterTemporary(slot_);
    path_.clear();
}

}  // namespace isoplane
