#include "common/checkpoint.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "common/error.hpp"
#include "common/output_space.hpp"

namespace mpsfem {

namespace {

// FNV-1a over a dataset's name and its values' bytes; a file's checksum is the sum over its
// datasets, so that it does not depend on the order they are stored or listed in.
std::uint64_t dataset_hash(const std::string& name, std::span<const double> values) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](const void* data, std::size_t size) {
    for (std::size_t k = 0; k < size; ++k) {
      h ^= static_cast<const unsigned char*>(data)[k];
      h *= 1099511628211ull;
    }
  };
  mix(name.data(), name.size());
  mix(values.data(), values.size_bytes());
  return h;
}

constexpr const char* kChecksum = "checksum";  // attribute of the root group

}  // namespace

std::string checkpoint_path(const std::string& dir, const std::string& who, unsigned long step) {
  char name[64];
  std::snprintf(name, sizeof name, "checkpoint_%s_%08lu.h5", who.c_str(), step);
  return dir + "/" + name;
}

CheckpointWriter::CheckpointWriter(std::string path) : path_(std::move(path)) {
  file_ = H5Fcreate((path_ + ".tmp").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  check(file_ >= 0);
}

CheckpointWriter::~CheckpointWriter() {
  if (file_ >= 0) H5Fclose(file_);  // an uncommitted checkpoint keeps its .tmp name
}

// A restart file that cannot be written whole is no restart file: its .tmp goes.
void CheckpointWriter::check(bool ok) {
  if (ok) return;
  const int error = errno;
  if (file_ >= 0) H5Fclose(file_);
  file_ = -1;
  std::error_code ignored;
  std::filesystem::remove(path_ + ".tmp", ignored);
  write_failed(path_, time_, error);
}

void CheckpointWriter::put(const std::string& name, std::span<const double> values) {
  if ((name == "time" || name == "coupling_time") && values.size() == 1) time_ = values[0];
  const hsize_t n = values.size();
  const hid_t space = H5Screate_simple(1, &n, nullptr);
  const hid_t set = H5Dcreate2(file_, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT,
                               H5P_DEFAULT, H5P_DEFAULT);
  const bool ok = set >= 0 && (n == 0 || H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL,
                                                  H5P_DEFAULT, values.data()) >= 0);
  if (set >= 0) H5Dclose(set);
  H5Sclose(space);
  check(ok);
  checksum_ += dataset_hash(name, values);
}

void CheckpointWriter::stamp(const std::string& key, const std::string& text) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, std::max<std::size_t>(text.size(), 1));
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(file_, key.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
  const bool ok = attr >= 0 && H5Awrite(attr, type, text.c_str()) >= 0;
  if (attr >= 0) H5Aclose(attr);
  H5Sclose(space);
  H5Tclose(type);
  check(ok);
}

void CheckpointWriter::commit() {
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr =
      H5Acreate2(file_, kChecksum, H5T_NATIVE_UINT64, space, H5P_DEFAULT, H5P_DEFAULT);
  const bool stamped = attr >= 0 && H5Awrite(attr, H5T_NATIVE_UINT64, &checksum_) >= 0;
  if (attr >= 0) H5Aclose(attr);
  H5Sclose(space);
  check(stamped);
  const bool closed = H5Fclose(file_) >= 0;
  file_ = -1;
  check(closed);
  std::filesystem::rename(path_ + ".tmp", path_);
}

CheckpointReader::CheckpointReader(const std::string& path) : path_(path) {
  if (!std::filesystem::exists(path)) throw UserError("no checkpoint " + path);
  file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file_ < 0) throw UserError(path + ": not a readable restart file");
  verify_checksum();
}

// Every dataset read back and hashed against the checksum the writer stamped: a file damaged
// anywhere (a copy cut short, bytes overwritten) is refused before any of it is used.
void CheckpointReader::verify_checksum() const {
  std::uint64_t stamped = 0;
  const hid_t attr =
      H5Aexists(file_, kChecksum) > 0 ? H5Aopen(file_, kChecksum, H5P_DEFAULT) : H5I_INVALID_HID;
  const bool read = attr >= 0 && H5Aread(attr, H5T_NATIVE_UINT64, &stamped) >= 0;
  if (attr >= 0) H5Aclose(attr);
  if (!read) throw UserError(path_ + ": no checksum (not a complete restart file)");
  std::vector<std::string> names;
  auto collect = [](hid_t, const char* name, const H5L_info_t*, void* out) -> herr_t {
    static_cast<std::vector<std::string>*>(out)->push_back(name);
    return 0;
  };
  if (H5Literate(file_, H5_INDEX_NAME, H5_ITER_INC, nullptr, collect, &names) < 0)
    throw UserError(path_ + ": cannot list the datasets");
  std::uint64_t sum = 0;
  for (const std::string& name : names) sum += dataset_hash(name, read_raw(name));
  if (sum != stamped) throw UserError(path_ + ": checksum mismatch (the file is damaged)");
}

CheckpointReader::~CheckpointReader() {
  if (file_ >= 0) H5Fclose(file_);
}

std::string CheckpointReader::stamp(const std::string& key) const {
  if (H5Aexists(file_, key.c_str()) <= 0) return {};
  const hid_t attr = H5Aopen(file_, key.c_str(), H5P_DEFAULT);
  const hid_t type = attr >= 0 ? H5Aget_type(attr) : H5I_INVALID_HID;
  std::string text;
  if (type >= 0 && H5Tget_class(type) == H5T_STRING) {
    text.resize(H5Tget_size(type));
    if (H5Aread(attr, type, text.data()) < 0) text.clear();
    text.resize(std::strlen(text.c_str()));
  }
  if (type >= 0) H5Tclose(type);
  if (attr >= 0) H5Aclose(attr);
  return text;
}

void CheckpointReader::refuse(const std::string& name, const std::string& why) const {
  throw UserError(path_ + ": dataset " + name + ": " + why);
}

std::vector<double> CheckpointReader::get(const std::string& name) const {
  std::vector<double> values = read_raw(name);
  for (std::size_t k = 0; k < values.size(); ++k)
    if (!std::isfinite(values[k]))
      refuse(name, "value " + std::to_string(values[k]) + " at index " + std::to_string(k));
  return values;
}

std::vector<double> CheckpointReader::read_raw(const std::string& name) const {
  const hid_t set = H5Lexists(file_, name.c_str(), H5P_DEFAULT) > 0
                        ? H5Dopen2(file_, name.c_str(), H5P_DEFAULT)
                        : H5I_INVALID_HID;
  if (set < 0) refuse(name, "missing");
  const hid_t space = H5Dget_space(set);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  std::vector<double> values(static_cast<std::size_t>(std::max<hssize_t>(n, 0)));
  const herr_t read =
      n > 0 ? H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) : 0;
  H5Sclose(space);
  H5Dclose(set);
  if (n < 0 || read < 0) refuse(name, "not readable as numbers");
  return values;
}

std::vector<double> CheckpointReader::get(const std::string& name,
                                          std::size_t expected_size) const {
  std::vector<double> values = get(name);
  if (values.size() != expected_size)
    refuse(name, std::to_string(values.size()) + " values where " + std::to_string(expected_size) +
                     " are expected");
  return values;
}

std::vector<std::int64_t> CheckpointReader::indices(const std::string& name,
                                                    std::int64_t bound) const {
  const std::vector<double> values = get(name);
  std::vector<std::int64_t> out(values.size());
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (!(values[k] >= 0.0 && values[k] < static_cast<double>(bound)) ||
        values[k] != std::floor(values[k]))
      refuse(name, "index " + std::to_string(values[k]) + " at " + std::to_string(k) +
                       " outside [0, " + std::to_string(bound) + ")");
    out[k] = static_cast<std::int64_t>(values[k]);
  }
  return out;
}

unsigned long CheckpointReader::count(const std::string& name) const {
  const double value = scalar(name);
  if (!(value >= 0.0 && value <= 9007199254740992.0) || value != std::floor(value))
    refuse(name, std::to_string(value) + " is not a count");
  return static_cast<unsigned long>(value);
}

}  // namespace mpsfem
