#pragma once
// A table of named columns over time, written as CSV (header first, t first) and as HDF5
// (one extendable dataset per column under /series). The header and the empty datasets are on
// disk from the start; each CSV row is written as it comes and the HDF5 rows every
// `flush_every` rows, so that a process killed at any step loses no CSV row and at most that
// many HDF5 rows, and leaves both files readable. The HDF5 file keeps room on disk for its next
// block; a write that fails, or room that cannot be kept (a full disk), stops the run with
// UserError naming the file, after the CSV is cut back to its last whole row and the HDF5
// datasets closed at their last complete block. No NaN is ever written.
#include <hdf5.h>

#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include "common/output_space.hpp"

namespace mpsfem {

class TimeSeries {
 public:
  // h5_path may be empty for CSV only.
  TimeSeries(const std::string& csv_path, const std::string& h5_path,
             std::vector<std::string> columns, int flush_every = 64);
  ~TimeSeries();
  TimeSeries(const TimeSeries&) = delete;
  TimeSeries& operator=(const TimeSeries&) = delete;

  // One row, in column order; throws UserError naming the column on a non-finite value.
  void append(std::span<const double> row);
  void flush();
  const std::vector<std::string>& columns() const { return columns_; }

 private:
  void flush_csv();
  void flush_hdf5();
  void keep_room_for_a_block();
  [[noreturn]] void close_hdf5(int error);

  std::vector<std::string> columns_;
  std::string csv_path_, h5_path_;
  std::FILE* csv_ = nullptr;
  std::string csv_pending_;  // whole rows not yet in the CSV file
  long csv_size_ = 0;        // bytes of the CSV file known to be on disk
  FileTail tail_;            // destroyed after the file is closed
  hid_t file_ = -1;
  std::vector<hid_t> datasets_;
  std::vector<double> pending_;  // row-major rows not yet in the HDF5 file
  std::vector<double> column_;   // one column of pending_, contiguous for H5Dwrite
  hsize_t rows_written_ = 0;
  int unflushed_rows_ = 0;
  int flush_every_;
  double last_time_ = 0.0;
};

}  // namespace mpsfem
