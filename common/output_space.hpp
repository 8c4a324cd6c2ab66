#pragma once
// Running out of disk space loses nothing already written. Every HDF5 result keeps disk blocks
// allocated past its end (a FileTail), enough for its next write and its close, so that a disk
// filled by any process (this one, the other two, or a stranger) never cuts a file's metadata in
// half: a file either takes its next block whole or stops, closed at the last one, with one line
// naming it. The CSVs are cut back to their last whole row, which needs no space; each process's
// log has its first blocks set aside at start-up so that the line saying what went wrong fits.
#include <sys/types.h>

#include <string>
#include <utility>

namespace mpsfem {

// Sets aside the first blocks of this process's log (stderr, when it is a file).
void reserve_log_space() noexcept;

// Disk blocks owned by one file past its end (fallocate with FALLOC_FL_KEEP_SIZE: its size, and
// what a reader sees, do not change). Where the file system cannot preallocate it keeps nothing.
class FileTail {
 public:
  explicit FileTail(std::string path) : path_(std::move(path)) {}
  ~FileTail() { release(); }
  FileTail(const FileTail&) = delete;
  FileTail& operator=(const FileTail&) = delete;

  // Keeps `bytes` allocated past the file's current end (creating it, empty, if it is missing);
  // the errno of a failure (ENOSPC), or 0.
  int keep(off_t bytes);
  // Gives back the blocks past the end of the file (once it is closed, or renamed away).
  void release() noexcept;

 private:
  std::string path_;
  int fd_ = -1;
};

// After a failed write of `path` with error code `error` (its errno, taken before any clean-up):
// throws UserError "<path>: <reason> at t = <time> s".
[[noreturn]] void write_failed(const std::string& path, double time, int error);

}  // namespace mpsfem
