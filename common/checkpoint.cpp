#include "common/checkpoint.hpp"

#include <cstdio>
#include <filesystem>

#include "common/error.hpp"

namespace mpsfem {

std::string checkpoint_path(const std::string& dir, const std::string& who, unsigned long step) {
  char name[64];
  std::snprintf(name, sizeof name, "checkpoint_%s_%08lu.h5", who.c_str(), step);
  return dir + "/" + name;
}

CheckpointWriter::CheckpointWriter(std::string path) : path_(std::move(path)) {
  file_ = H5Fcreate((path_ + ".tmp").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file_ < 0) throw UserError("cannot write checkpoint " + path_);
}

CheckpointWriter::~CheckpointWriter() {
  if (file_ >= 0) H5Fclose(file_);  // an uncommitted checkpoint keeps its .tmp name
}

void CheckpointWriter::put(const std::string& name, std::span<const double> values) {
  const hsize_t n = values.size();
  const hid_t space = H5Screate_simple(1, &n, nullptr);
  const hid_t set = H5Dcreate2(file_, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT,
                               H5P_DEFAULT, H5P_DEFAULT);
  if (n > 0) H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  H5Dclose(set);
  H5Sclose(space);
}

void CheckpointWriter::commit() {
  H5Fclose(file_);
  file_ = -1;
  std::filesystem::rename(path_ + ".tmp", path_);
}

CheckpointReader::CheckpointReader(const std::string& path) : path_(path) {
  if (!std::filesystem::exists(path)) throw UserError("no checkpoint " + path);
  file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file_ < 0) throw UserError("cannot read checkpoint " + path);
}

CheckpointReader::~CheckpointReader() {
  if (file_ >= 0) H5Fclose(file_);
}

std::vector<double> CheckpointReader::get(const std::string& name) const {
  const hid_t set = H5Dopen2(file_, name.c_str(), H5P_DEFAULT);
  if (set < 0) throw UserError(path_ + ": checkpoint lacks " + name);
  const hid_t space = H5Dget_space(set);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  std::vector<double> values(static_cast<std::size_t>(n));
  if (n > 0) H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  H5Sclose(space);
  H5Dclose(set);
  return values;
}

}  // namespace mpsfem
