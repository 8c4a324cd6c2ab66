#include "common/time_series.hpp"

#include <cmath>

#include "common/error.hpp"

namespace mpsfem {

TimeSeries::TimeSeries(const std::string& csv_path, const std::string& h5_path,
                       std::vector<std::string> columns, int flush_every)
    : columns_(std::move(columns)), csv_path_(csv_path), flush_every_(flush_every) {
  csv_ = std::fopen(csv_path.c_str(), "w");
  if (!csv_) throw UserError("cannot write " + csv_path);
  for (size_t c = 0; c < columns_.size(); ++c)
    std::fprintf(csv_, "%s%s", c ? "," : "", columns_[c].c_str());
  std::fprintf(csv_, "\n");
  pending_.reserve(columns_.size() * flush_every_);
  if (h5_path.empty()) return;
  file_ = H5Fcreate(h5_path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file_ < 0) throw UserError("cannot write " + h5_path);
  const hid_t group = H5Gcreate2(file_, "series", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  // Large chunks (few index entries) and no chunk cache: rows are written once and never read
  // back, so memory stays flat however long the run (HDF5 caches 1 MiB per dataset by default,
  // and keeps an index entry per chunk).
  const hsize_t initial = 0, unlimited = H5S_UNLIMITED, chunk = 4096;
  const hid_t space = H5Screate_simple(1, &initial, &unlimited);
  const hid_t props = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(props, 1, &chunk);
  const hid_t access = H5Pcreate(H5P_DATASET_ACCESS);
  H5Pset_chunk_cache(access, 0, 0, H5D_CHUNK_CACHE_W0_DEFAULT);
  for (const std::string& name : columns_)
    datasets_.push_back(
        H5Dcreate2(group, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, props, access));
  H5Pclose(access);
  H5Pclose(props);
  H5Sclose(space);
  H5Gclose(group);
}

TimeSeries::~TimeSeries() {
  flush();
  for (hid_t d : datasets_) H5Dclose(d);
  if (file_ >= 0) H5Fclose(file_);
  if (csv_) std::fclose(csv_);
}

void TimeSeries::append(std::span<const double> row) {
  if (row.size() != columns_.size())
    throw std::logic_error("time series row has the wrong number of values");
  for (size_t c = 0; c < row.size(); ++c) {
    if (!std::isfinite(row[c]))
      throw UserError(csv_path_ + ": refusing to write non-finite " + columns_[c] +
                      " at t = " + std::to_string(row[0]));
    std::fprintf(csv_, c ? ",%.12g" : "%.12g", row[c]);
  }
  std::fprintf(csv_, "\n");
  if (file_ >= 0) pending_.insert(pending_.end(), row.begin(), row.end());
  if (++unflushed_rows_ >= flush_every_) flush();
}

void TimeSeries::flush() {
  unflushed_rows_ = 0;
  if (csv_) std::fflush(csv_);
  if (file_ < 0 || pending_.empty()) return;
  const size_t ncol = columns_.size();
  const hsize_t rows = pending_.size() / ncol;
  const hsize_t total = rows_written_ + rows;
  column_.resize(rows);
  for (size_t c = 0; c < ncol; ++c) {
    for (hsize_t r = 0; r < rows; ++r) column_[r] = pending_[r * ncol + c];
    H5Dset_extent(datasets_[c], &total);
    const hid_t file_space = H5Dget_space(datasets_[c]);
    H5Sselect_hyperslab(file_space, H5S_SELECT_SET, &rows_written_, nullptr, &rows, nullptr);
    const hid_t mem_space = H5Screate_simple(1, &rows, nullptr);
    H5Dwrite(datasets_[c], H5T_NATIVE_DOUBLE, mem_space, file_space, H5P_DEFAULT, column_.data());
    H5Sclose(mem_space);
    H5Sclose(file_space);
  }
  rows_written_ = total;
  pending_.clear();
  H5Fflush(file_, H5F_SCOPE_GLOBAL);
}

}  // namespace mpsfem
