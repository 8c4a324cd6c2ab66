#include "common/output_space.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "common/error.hpp"

namespace mpsfem {

namespace {
constexpr off_t kLogBytes = 64 * 1024;
}  // namespace

void reserve_log_space() noexcept {
  struct stat log {};
  if (::fstat(2, &log) == 0 && S_ISREG(log.st_mode) &&
      ::fallocate(2, FALLOC_FL_KEEP_SIZE, 0, kLogBytes) != 0)
    (void)::fallocate(2, FALLOC_FL_KEEP_SIZE, 0, 4096);
}

int FileTail::keep(off_t bytes) {
  if (fd_ < 0) fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  struct stat st {};
  if (fd_ < 0 || ::fstat(fd_, &st) != 0) return errno;
  if (::fallocate(fd_, FALLOC_FL_KEEP_SIZE, st.st_size, bytes) == 0) return 0;
  // A file system that cannot preallocate (some network ones) keeps the old behaviour.
  return errno == EOPNOTSUPP || errno == ENOSYS ? 0 : errno;
}

void FileTail::release() noexcept {
  if (fd_ < 0) return;
  // ext4 frees blocks past the end on a truncate to the same size, tmpfs on a punched hole.
  struct stat st {};
  if (::fstat(fd_, &st) == 0 && ::ftruncate(fd_, st.st_size) == 0)
    (void)::fallocate(fd_, FALLOC_FL_PUNCH_HOLE | FALLOC_FL_KEEP_SIZE, st.st_size, off_t{1} << 40);
  ::close(fd_);
  fd_ = -1;
}

void write_failed(const std::string& path, double time, int error) {
  char when[64];
  std::snprintf(when, sizeof when, " at t = %.6g s", time);
  std::string reason = error ? std::strerror(error) : "write failed";
  if (!reason.empty()) reason[0] = static_cast<char>(std::tolower(reason[0]));
  throw UserError(path + ": " + reason + when);
}

}  // namespace mpsfem
