// Small filesystem helpers with Status errors.
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <string>

#include "core/status.h"

namespace clrvis {

// mkdir -p: creates `path` and its missing parents (mode 0755).
Status MakeDirectories(const std::string& path);

// mkdir of one folder readable by its owner alone (0700): MakePrivateFolder if it is not there
// yet; MakeNewPrivateFolder refuses one that is (kAlreadyExists: it is never overwritten).
Status MakePrivateFolder(const std::string& path);
Status MakeNewPrivateFolder(const std::string& path);

// Writes all n bytes to fd (retrying short writes and EINTR); the error names `path`.
Status WriteAll(int fd, const void* data, size_t n, const std::string& path);

// fsync of the folder that holds `path`: a file created or renamed there survives a crash.
Status SyncParentDirectory(const std::string& path);

// Replaces the file at `path` with `n` bytes, atomically: written to a new file of its own
// beside it (PATH.tmp.XXXXXX, made with O_EXCL: never through a link another user planted),
// given `mode`, fsync'd, renamed over PATH, then the folder fsync'd, so a crash leaves the old
// file or the new one, never a part.
Status ReplaceFile(const std::string& path, const void* data, size_t n, mode_t mode = 0644);
inline Status ReplaceFile(const std::string& path, const std::string& text, mode_t mode = 0644) {
  return ReplaceFile(path, text.data(), text.size(), mode);
}

// A new file at `path` with `text`, created with `mode` — never over an existing one
// (AlreadyExists) nor through a symbolic link — and fsync'd; one that could not be written whole
// is removed. The folder is not fsync'd (SyncParentDirectory, once after a batch of them).
Status WriteNewFile(const std::string& path, const std::string& text, mode_t mode);

// The whole file at `path`, refused if it holds more than `max_bytes` (checked before reading).
StatusOr<std::string> ReadFileUpTo(const std::string& path, size_t max_bytes);

// `path` made absolute against the current folder (unchanged when it already is).
std::string Absolute(const std::string& path);

// The folder part of `path` ("a/b" of "a/b/c", "." of "c").
std::string ParentFolder(const std::string& path);
// Its last part, trailing slashes ignored ("c" of "a/b/c" and of "a/b/c/").
std::string LastPathPart(const std::string& path);

// Whether something exists at `path`.
bool PathExists(const std::string& path);

// Removes `path` and, if it is a folder, everything in it (symbolic links are removed, never
// followed); a path that does not exist is no error.
Status RemoveTree(const std::string& path);

}  // namespace clrvis
