#pragma once
// Restart files: named arrays of doubles in one HDF5 file, written to PATH.tmp and renamed to
// PATH when complete, so that a file that exists is a whole checkpoint.
#include <hdf5.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace mpsfem {

// DIR/checkpoint_<who>_<step>.h5, step = coupling steps completed.
std::string checkpoint_path(const std::string& dir, const std::string& who, unsigned long step);

class CheckpointWriter {
 public:
  explicit CheckpointWriter(std::string path);
  ~CheckpointWriter();
  CheckpointWriter(const CheckpointWriter&) = delete;
  CheckpointWriter& operator=(const CheckpointWriter&) = delete;
  void put(const std::string& name, std::span<const double> values);
  void put(const std::string& name, double value) { put(name, std::span<const double>(&value, 1)); }
  // A text attribute of the file (not a dataset, not in the checksum): who wrote it.
  void stamp(const std::string& key, const std::string& text);
  // Closes the file and gives it its final name.
  void commit();

 private:
  void check(bool ok);  // after a failed write: removes the partial file, throws UserError

  std::string path_;
  hid_t file_ = -1;
  double time_ = 0.0;           // the state's time, once put, for messages
  std::uint64_t checksum_ = 0;  // of the datasets put so far, stamped by commit()
};

// Writes DIR/checkpoint_<who>_<step>.h5 with what fill(writer) puts in it, atomically.
template <class Fill>
void write_checkpoint(const std::string& dir, const std::string& who, unsigned long step,
                      Fill&& fill) {
  CheckpointWriter w(checkpoint_path(dir, who, step));
  fill(w);
  w.commit();
}

// Restart files are input like any other: the file must carry its writer's checksum of every
// dataset (checked on opening), and every dataset read must be there, readable as doubles,
// finite and (where the caller knows it) of the expected length; otherwise UserError names the
// file and the dataset.
class CheckpointReader {
 public:
  explicit CheckpointReader(const std::string& path);
  ~CheckpointReader();
  CheckpointReader(const CheckpointReader&) = delete;
  CheckpointReader& operator=(const CheckpointReader&) = delete;
  std::vector<double> get(const std::string& name) const;
  std::vector<double> get(const std::string& name, std::size_t expected_size) const;
  double scalar(const std::string& name) const { return get(name, 1)[0]; }
  // Indices into an array of `bound` entries: whole numbers in [0, bound).
  std::vector<std::int64_t> indices(const std::string& name, std::int64_t bound) const;
  // A count or step number: a whole number in [0, 2^53].
  unsigned long count(const std::string& name) const;
  // UserError naming the file and the dataset.
  [[noreturn]] void refuse(const std::string& name, const std::string& why) const;
  // The text the writer stamped under `key`; empty when there is none.
  std::string stamp(const std::string& key) const;

 private:
  void verify_checksum() const;
  std::vector<double> read_raw(const std::string& name) const;

  std::string path_;
  hid_t file_ = -1;
};

}  // namespace mpsfem
