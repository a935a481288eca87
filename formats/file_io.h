// SPDX-License-Identifier: BSD-3-Clause
// Whole-file reads and atomic whole-file writes, shared by every writer of isoplane's formats
// (tables, images, manifests, HDF5 exports): a reader never sees a half-written file, and a
// failed or interrupted write leaves nothing behind that can be caught.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace isoplane {

// The file's bytes; throws Error naming `what` and the file when it cannot be opened or read.
std::vector<uint8_t> readWholeFile(const std::string& path, const char* what = "file");

// Writes the bytes to a new temporary file in the destination's folder (created exclusively,
// `path`.tmpXXXXXX), with the usual permissions (0666 less the umask, applied by the kernel: the
// process's umask is never changed, not even for a moment), flushes it to disk (fsync), then renames it over
// `path`, which POSIX makes atomic within a file system. Throws Error naming `what` and the file;
// leaves no temporary file behind.
//
// Destinations: a missing file or a regular file is (re)placed. Anything else already at `path`
// is refused with an Error naming it, and never replaced: a FIFO, a device (/dev/full), a folder,
// a socket, and any symbolic link. A link is refused even to a regular file: the rename would
// replace the link itself, and writing through it would replace a file that someone else may
// hold open (/dev/stdout is a link to /proc/self/fd/1, which can be a shell's redirection).
//
// Signals: while a temporary file exists it is registered for removal on SIGINT, SIGTERM, SIGHUP
// and SIGQUIT, which then kill the process as they would have (the handlers are installed when
// a temporary file is registered, only for signals whose disposition is then the default: an
// application's own handlers are left alone, and then it is theirs to clean up). SIGXFSZ (the file
// size limit) is turned from a kill into the write's EFBIG error, reported and cleaned up like
// any failed write. SIGKILL cannot be caught: it can leave a `NAME.tmpXXXXXX` file next to the
// destination, never a partial file under the destination's name.
void writeFileAtomically(const std::string& path, const void* data, size_t size, const char* what = "file");
inline void writeFileAtomically(const std::string& path, const std::vector<uint8_t>& bytes, const char* what = "file") {
    writeFileAtomically(path, bytes.data(), bytes.size(), what);
}

// A run of a file's bytes held in its own buffer.
struct FilePiece {
    const void* data;
    size_t size;
};
// The same, the file being the pieces one after the other: gathered by writev (one call for a
// file of up to IOV_MAX pieces that the kernel takes whole), so that a file made of a header and
// separately held sections is never first copied into one buffer.
void writeFileAtomically(const std::string& path, const std::vector<FilePiece>& pieces, const char* what = "file");

// The check writeFileAtomically makes before it writes, for callers that rename their own
// temporary files into place: throws the same Error for a destination it refuses.
void checkDestination(const std::string& path, const char* what = "file");

// mkdir -p: creates the folder and its missing parents (0755 less the umask). Throws Error
// naming `what` and the first folder that cannot be made, or the path when it is not a folder.
void makeFolders(const std::string& dir, const char* what = "folder");

// A temporary file of the caller's own (written by other means, then renamed into place or
// dropped), removed on the signals above and when the guard goes out of scope unless release()d
// after a successful rename.
class TemporaryFileGuard {
public:
    explicit TemporaryFileGuard(const std::string& path);
    ~TemporaryFileGuard();
    TemporaryFileGuard(const TemporaryFileGuard&) = delete;
    TemporaryFileGuard& operator=(const TemporaryFileGuard&) = delete;
    void release();  // the file has been renamed away: forget it

private:
    std::string path_;
    int slot_;
};

}  // namespace isoplane
