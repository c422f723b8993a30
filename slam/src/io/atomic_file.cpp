#include "dpslam/io/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <climits>
#include <cstring>
#include <streambuf>
#include <system_error>
#include <utility>

namespace dpslam {
namespace {

// The registry of live temporaries, read by RemoveLiveTemporaries() from a signal handler.
// It has to be static storage: a handler can reach nothing else. Slot states: free, being
// filled, live (the path is complete and may exist on disk).
enum SlotState : int { kFree = 0, kFilling = 1, kLive = 2 };
struct TemporarySlot {
  std::atomic<int> state{kFree};
  char path[PATH_MAX];
};
constexpr std::size_t kSlots = 64;  // open outputs at one time; more go unregistered
std::array<TemporarySlot, kSlots> g_temporaries;
static_assert(std::atomic<int>::is_always_lock_free);

// The slot now holding `path`, or -1 when every slot is taken or the path is too long (that
// temporary is then not removed by a signal handler, only by the destructor or a rerun).
int RegisterTemporary(const std::string& path) {
  if (path.size() >= PATH_MAX) return -1;
  for (std::size_t i = 0; i < kSlots; ++i) {
    int expected = kFree;
    if (g_temporaries[i].state.compare_exchange_strong(expected, kFilling)) {
      std::memcpy(g_temporaries[i].path, path.c_str(), path.size() + 1);
      g_temporaries[i].state.store(kLive, std::memory_order_release);
      return static_cast<int>(i);
    }
  }
  return -1;
}

void UnregisterTemporary(int slot) {
  if (slot >= 0) g_temporaries[static_cast<std::size_t>(slot)].state.store(kFree);
}

std::string ErrnoText(int error) {
  return std::error_code(error, std::generic_category()).message();
}

// An output stream buffer over a file descriptor that keeps the errno of the first failed
// write, so that a full disk reads "No space left on device" and not "write failed".
class FdStreamBuf : public std::streambuf {
 public:
  explicit FdStreamBuf(int fd) : fd_(fd) { setp(buffer_.data(), buffer_.data() + buffer_.size()); }
  int error() const { return error_; }
  // Writes what is buffered; false (and error() set) on failure.
  bool Drain() {
    const char* data = pbase();
    std::size_t left = static_cast<std::size_t>(pptr() - pbase());
    while (left > 0 && error_ == 0) {
      const ssize_t written = ::write(fd_, data, left);
      if (written < 0) {
        if (errno != EINTR) error_ = errno;
        continue;
      }
      data += written;
      left -= static_cast<std::size_t>(written);
    }
    setp(buffer_.data(), buffer_.data() + buffer_.size());
    return error_ == 0;
  }

 protected:
  int_type overflow(int_type ch) override {
    if (!Drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(ch, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(ch);
      pbump(1);
    }
    return traits_type::not_eof(ch);
  }
  int sync() override { return Drain() ? 0 : -1; }

 private:
  int fd_;
  int error_ = 0;
  std::array<char, 1 << 16> buffer_{};
};

bool ProcessIsAlive(long pid) {
  if (pid <= 0 || pid > INT_MAX) return false;
  if (pid == ::getpid()) return true;
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

}  // namespace

OutputError::OutputError(const std::filesystem::path& path, const std::string& reason)
    : std::runtime_error("cannot write " + path.string() + ": " + reason), path_(path) {}

struct AtomicOutputFile::Impl {
  std::filesystem::path path;
  std::filesystem::path temp_path;  // empty when the target is written directly
  int fd = -1;
  int slot = -1;
  bool committed = false;
  std::unique_ptr<FdStreamBuf> buffer;
  std::unique_ptr<std::ostream> stream;

  void Abandon() {
    if (fd >= 0) ::close(fd);
    fd = -1;
    if (!temp_path.empty()) ::unlink(temp_path.c_str());
    UnregisterTemporary(slot);
    slot = -1;
  }
};

AtomicOutputFile::AtomicOutputFile(std::filesystem::path path, bool /*binary*/)
    : impl_(std::make_unique<Impl>()) {
  // POSIX files have no text mode: `binary` changes nothing here and stays for the callers.
  Impl& f = *impl_;
  f.path = std::move(path);
  struct stat target {};
  const bool exists = ::stat(f.path.c_str(), &target) == 0;
  if (exists && S_ISDIR(target.st_mode)) throw OutputError(f.path, "is a directory");
  if (exists && !S_ISREG(target.st_mode)) {
    f.fd = ::open(f.path.c_str(), O_WRONLY | O_CLOEXEC);
    if (f.fd < 0) throw OutputError(f.path, ErrnoText(errno));
  } else {
    // The temporary sits in the same folder so that the rename is atomic; the PID keeps two
    // concurrent writers of one folder apart and tells a rerun whether its writer is gone.
    const std::filesystem::path folder =
        f.path.has_parent_path() ? f.path.parent_path() : std::filesystem::path(".");
    RemoveStaleTemporaries(folder, f.path.filename().string());
    f.temp_path = f.path;
    f.temp_path += ".tmp." + std::to_string(::getpid());
    f.slot = RegisterTemporary(f.temp_path.string());  // before the file exists
    f.fd = ::open(f.temp_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (f.fd < 0) {
      const int error = errno;
      UnregisterTemporary(f.slot);
      throw OutputError(f.path, ErrnoText(error));
    }
  }
  f.buffer = std::make_unique<FdStreamBuf>(f.fd);
  f.stream = std::make_unique<std::ostream>(f.buffer.get());
}

AtomicOutputFile::~AtomicOutputFile() {
  if (!impl_->committed) impl_->Abandon();
}

std::ostream& AtomicOutputFile::stream() { return *impl_->stream; }

void AtomicOutputFile::Commit() {
  Impl& f = *impl_;
  f.stream->flush();
  f.buffer->Drain();
  int error = f.buffer->error();
  if (error == 0 && !*f.stream) error = EIO;
  if (::close(f.fd) != 0 && error == 0) error = errno;
  f.fd = -1;
  if (error == 0 && !f.temp_path.empty() && ::rename(f.temp_path.c_str(), f.path.c_str()) != 0) {
    error = errno;
  }
  if (error != 0) {
    f.Abandon();
    throw OutputError(f.path, error == EISDIR ? "is a directory" : ErrnoText(error));
  }
  UnregisterTemporary(f.slot);
  f.slot = -1;
  f.committed = true;
}

void WriteFileAtomically(const std::filesystem::path& path, std::string_view content, bool binary) {
  AtomicOutputFile file(path, binary);
  file.stream().write(content.data(), static_cast<std::streamsize>(content.size()));
  file.Commit();
}

void RemoveLiveTemporaries() noexcept {
  for (TemporarySlot& slot : g_temporaries) {
    if (slot.state.load(std::memory_order_acquire) == kLive) ::unlink(slot.path);
  }
}

std::size_t LiveTemporaryCount() {
  std::size_t live = 0;
  for (const TemporarySlot& slot : g_temporaries) live += slot.state.load() == kLive ? 1 : 0;
  return live;
}

std::vector<std::filesystem::path> RemoveStaleTemporaries(const std::filesystem::path& dir,
                                                          const std::string& only_name) {
  std::vector<std::filesystem::path> removed;
  std::error_code error;
  std::filesystem::directory_iterator entries(dir, error);
  if (error) return removed;
  for (const std::filesystem::directory_entry& entry : entries) {
    const std::string name = entry.path().filename().string();
    const std::size_t mark = name.rfind(".tmp.");
    if (mark == std::string::npos || mark == 0) continue;
    const std::string pid = name.substr(mark + 5);
    if (pid.empty() || pid.size() > 9 || pid.find_first_not_of("0123456789") != std::string::npos) {
      continue;
    }
    if (!only_name.empty() && name.substr(0, mark) != only_name) continue;
    if (ProcessIsAlive(std::stol(pid))) continue;
    if (!entry.is_regular_file(error)) continue;
    if (std::filesystem::remove(entry.path(), error)) removed.push_back(entry.path());
  }
  return removed;
}

}  // namespace dpslam
