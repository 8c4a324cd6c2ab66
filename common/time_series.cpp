#include "common/time_series.hpp"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>

#include "common/error.hpp"
#include "common/output_space.hpp"

namespace mpsfem {

namespace {
// Chunks of 1024 rows (8 KiB: little space taken by a short run, few index entries in a long one).
constexpr hsize_t kChunkRows = 1024;
}  // namespace

TimeSeries::TimeSeries(const std::string& csv_path, const std::string& h5_path,
                       std::vector<std::string> columns, int flush_every)
    : columns_(std::move(columns)),
      csv_path_(csv_path),
      h5_path_(h5_path),
      tail_(h5_path),
      flush_every_(flush_every) {
  csv_ = std::fopen(csv_path.c_str(), "w");
  if (!csv_) write_failed(csv_path, 0.0, errno);
  for (size_t c = 0; c < columns_.size(); ++c) csv_pending_ += (c ? "," : "") + columns_[c];
  csv_pending_ += "\n";
  flush_csv();
  pending_.reserve(columns_.size() * flush_every_);
  if (h5_path.empty()) return;
  file_ = H5Fcreate(h5_path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file_ < 0) write_failed(h5_path, 0.0, errno);
  const hid_t group = H5Gcreate2(file_, "series", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  // No chunk cache: rows are written once and never read back, so memory stays flat however
  // long the run (HDF5 caches 1 MiB per dataset by default).
  const hsize_t initial = 0, unlimited = H5S_UNLIMITED, chunk = kChunkRows;
  const hid_t space = H5Screate_simple(1, &initial, &unlimited);
  const hid_t props = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(props, 1, &chunk);
  const hid_t access = H5Pcreate(H5P_DATASET_ACCESS);
  H5Pset_chunk_cache(access, 0, 0, H5D_CHUNK_CACHE_W0_DEFAULT);
  bool created = group >= 0;
  for (const std::string& name : columns_) {
    datasets_.push_back(
        H5Dcreate2(group, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, props, access));
    created = created && datasets_.back() >= 0;
  }
  H5Pclose(access);
  H5Pclose(props);
  H5Sclose(space);
  H5Gclose(group);
  if (!created || H5Fflush(file_, H5F_SCOPE_GLOBAL) < 0) write_failed(h5_path, 0.0, errno);
  keep_room_for_a_block();
}

// A block of rows reaches into one chunk more of each column than it fills, plus index nodes.
void TimeSeries::keep_room_for_a_block() {
  const off_t chunks = (flush_every_ + kChunkRows - 1) / kChunkRows + 1;
  const off_t bytes = static_cast<off_t>(columns_.size()) * chunks * kChunkRows * sizeof(double);
  if (const int error = tail_.keep(bytes + 32768)) close_hdf5(error);
}

// Closes the HDF5 file at its last complete block (the tail's blocks hold what closing writes).
void TimeSeries::close_hdf5(int error) {
  for (hid_t d : datasets_) {
    H5Dset_extent(d, &rows_written_);
    H5Dclose(d);
  }
  datasets_.clear();
  H5Fclose(file_);
  file_ = -1;
  write_failed(h5_path_, last_time_, error);
}

TimeSeries::~TimeSeries() {
  try {
    flush();
  } catch (const UserError&) {  // already reported by the write that failed first
  }
  for (hid_t d : datasets_)
    if (d >= 0) H5Dclose(d);
  if (file_ >= 0) H5Fclose(file_);
  if (csv_) std::fclose(csv_);
}

void TimeSeries::append(std::span<const double> row) {
  if (row.size() != columns_.size())
    throw std::logic_error("time series row has the wrong number of values");
  char value[32];
  for (size_t c = 0; c < row.size(); ++c) {
    if (!std::isfinite(row[c]))
      throw UserError(csv_path_ + ": refusing to write non-finite " + columns_[c] +
                      " at t = " + std::to_string(row[0]));
    std::snprintf(value, sizeof value, c ? ",%.12g" : "%.12g", row[c]);
    csv_pending_ += value;
  }
  csv_pending_ += '\n';
  last_time_ = row[0];
  flush_csv();  // every row: one short write, and nothing of the CSV waits in memory
  if (file_ >= 0) pending_.insert(pending_.end(), row.begin(), row.end());
  if (++unflushed_rows_ >= flush_every_) flush();
}

void TimeSeries::flush() {
  unflushed_rows_ = 0;
  flush_csv();
  flush_hdf5();
}

// Whole rows or none: a short write is cut back to the last row boundary on disk.
void TimeSeries::flush_csv() {
  if (!csv_ || csv_pending_.empty()) return;
  const bool ok =
      std::fwrite(csv_pending_.data(), 1, csv_pending_.size(), csv_) == csv_pending_.size() &&
      std::fflush(csv_) == 0;
  if (!ok) {
    const int error = errno;
    std::fclose(csv_);
    csv_ = nullptr;
    const bool cut = ::truncate(csv_path_.c_str(), csv_size_) == 0;  // best effort: disk is full
    (void)cut;
    write_failed(csv_path_, last_time_, error);
  }
  csv_size_ += static_cast<long>(csv_pending_.size());
  csv_pending_.clear();
}

// A block of rows goes into every column, or the columns keep their last complete block.
void TimeSeries::flush_hdf5() {
  if (file_ < 0 || pending_.empty()) return;
  const size_t ncol = columns_.size();
  const hsize_t rows = pending_.size() / ncol;
  const hsize_t total = rows_written_ + rows;
  column_.resize(rows);
  bool ok = true;
  for (size_t c = 0; c < ncol && ok; ++c) {
    for (hsize_t r = 0; r < rows; ++r) column_[r] = pending_[r * ncol + c];
    ok = H5Dset_extent(datasets_[c], &total) >= 0;
    const hid_t file_space = H5Dget_space(datasets_[c]);
    ok = ok && H5Sselect_hyperslab(file_space, H5S_SELECT_SET, &rows_written_, nullptr, &rows,
                                   nullptr) >= 0;
    const hid_t mem_space = H5Screate_simple(1, &rows, nullptr);
    ok = ok && H5Dwrite(datasets_[c], H5T_NATIVE_DOUBLE, mem_space, file_space, H5P_DEFAULT,
                        column_.data()) >= 0;
    H5Sclose(mem_space);
    H5Sclose(file_space);
  }
  pending_.clear();
  if (!(ok && H5Fflush(file_, H5F_SCOPE_GLOBAL) >= 0)) close_hdf5(errno);
  rows_written_ = total;
  keep_room_for_a_block();
}

}  // namespace mpsfem
