#pragma once
// Outputs are written to a temporary name beside the target (`TARGET.tmp.PID`) and renamed into
// place, so an interrupted run never leaves a half-written file that looks complete.
//
// Temporaries never outlive their writer:
// - an AtomicOutputFile destroyed without Commit() removes its temporary;
// - a signal handler (the program's, e.g. for SIGINT and SIGTERM) calls
//   RemoveLiveTemporaries(), which is async-signal-safe, before it exits;
// - a process killed outright (SIGKILL) leaves its temporary behind: the next writer of the
//   same target, and RemoveStaleTemporaries() on a folder, remove `*.tmp.PID` files whose
//   process no longer exists. (A PID of another PID namespace looks dead from this one: two
//   containers must not write one folder at the same time.)
//
// A target that exists and is not a regular file (a character device such as /dev/null or
// /dev/full, a FIFO, a terminal) is written directly, without a temporary and a rename.

#include <filesystem>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace dpslam {

// An output that cannot be written. what() reads "cannot write PATH: REASON", PATH the final
// path (never the temporary) and REASON the system's ("No space left on device", "Permission
// denied") or "is a directory".
class OutputError : public std::runtime_error {
 public:
  OutputError(const std::filesystem::path& path, const std::string& reason);
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// An output file stream that becomes `path` only when Commit() succeeds. Destroying it without
// Commit() removes the temporary file. Throws OutputError when the file cannot be created.
class AtomicOutputFile {
 public:
  explicit AtomicOutputFile(std::filesystem::path path, bool binary = false);
  ~AtomicOutputFile();
  AtomicOutputFile(const AtomicOutputFile&) = delete;
  AtomicOutputFile& operator=(const AtomicOutputFile&) = delete;

  std::ostream& stream();
  // Flushes, closes and renames into place. Throws OutputError naming the final path and the
  // first write error (ENOSPC, EIO, ...) on failure; the temporary is removed then.
  void Commit();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Writes `content` to `path` atomically.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view content,
                         bool binary = false);

// Unlinks the temporary of every AtomicOutputFile of this process that is neither committed
// nor destroyed. Async-signal-safe (only atomics and unlink(2)); for signal handlers.
void RemoveLiveTemporaries() noexcept;

// The number of temporaries RemoveLiveTemporaries() would remove now.
std::size_t LiveTemporaryCount();

// Removes, in `dir` (not recursively), the files `NAME.tmp.PID` whose process PID is not
// alive; only those with NAME == `only_name` when it is given. Returns the removed paths.
// A folder that cannot be listed is left alone.
std::vector<std::filesystem::path> RemoveStaleTemporaries(const std::filesystem::path& dir,
                                                          const std::string& only_name = "");

}  // namespace dpslam
