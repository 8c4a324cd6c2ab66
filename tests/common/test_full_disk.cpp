// A disk that another process fills cannot cut a result in half: the HDF5 series and snapshots
// keep room on disk for their next block (FileTail), so that everything they were given before
// the disk filled reads back whole, and the first write that finds no room stops with one line
// naming the file. Each test mounts a 1 MiB tmpfs (as root, like disk_full.sh) and fills it from
// outside the writer; skipped where no tmpfs can be mounted.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "common/snapshots.hpp"
#include "common/time_series.hpp"
#include "tests/support/csv.hpp"
#include "tests/support/snapshot_reader.hpp"

namespace {

using namespace mpsfem;

class FullDisk : public ::testing::Test {
 protected:
  void SetUp() override {
    char name[] = "/tmp/mpsfem_full_disk_XXXXXX";
    ASSERT_NE(::mkdtemp(name), nullptr);
    dir_ = name;
    if (::mount("tmpfs", dir_.c_str(), "tmpfs", 0, "size=1m") != 0) {
      ::rmdir(dir_.c_str());
      GTEST_SKIP() << "cannot mount a tmpfs here";
    }
    mounted_ = true;
  }
  void TearDown() override {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
    ::rmdir(dir_.c_str());
  }
  // Another writer takes every free block of the disk.
  void fill() const {
    const int fd = ::open((dir_ + "/filler").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ASSERT_GE(fd, 0);
    const std::vector<char> page(4096, 'x');
    while (::write(fd, page.data(), page.size()) > 0) {
    }
    EXPECT_EQ(errno, ENOSPC);
    ::close(fd);
  }
  std::string path(const char* file) const { return dir_ + "/" + file; }

  std::string dir_;
  bool mounted_ = false;
};

std::vector<double> read_column(const std::string& file, const std::string& name) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return {};
  const hid_t set = H5Dopen2(f, ("series/" + name).c_str(), H5P_DEFAULT);
  std::vector<double> values;
  if (set >= 0) {
    const hid_t space = H5Dget_space(set);
    values.resize(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
    if (!values.empty() &&
        H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
      values.clear();
    H5Sclose(space);
    H5Dclose(set);
  }
  H5Fclose(f);
  return values;
}

TEST_F(FullDisk, ASeriesClosesWithEveryRowItWasGiven) {
  std::vector<std::string> columns{"t"};
  for (int c = 1; c < 12; ++c) columns.push_back(std::string("c").append(std::to_string(c)));
  {
    TimeSeries series(path("s.csv"), path("s.h5"), columns, 64);
    std::vector<double> row(columns.size());
    for (int r = 0; r < 50; ++r) {  // fewer than a block: all of them still in memory
      for (std::size_t c = 0; c < row.size(); ++c) row[c] = r + 0.01 * static_cast<double>(c);
      series.append(row);
    }
    fill();
  }  // closing writes the 50 rows into the room the file kept
  for (std::size_t c = 0; c < columns.size(); ++c) {
    const std::vector<double> values = read_column(path("s.h5"), columns[c]);
    ASSERT_EQ(values.size(), 50u) << columns[c];
    for (int r = 0; r < 50; ++r) EXPECT_EQ(values[r], r + 0.01 * static_cast<double>(c));
  }
  EXPECT_EQ(mpsfem::testing::read_csv(path("s.csv"))["c11"].size(), 50u);
}

TEST_F(FullDisk, SnapshotsKeepRoomForTheNextOneAndStopWhenThereIsNone) {
  const std::size_t n = 2000;
  std::vector<double> x(n), y(n);
  std::vector<int> kind(n, 0);
  auto snapshot = [&](Snapshots& s, double t) {
    for (std::size_t i = 0; i < n; ++i) x[i] = y[i] = t + static_cast<double>(i);
    s.begin(t, n);
    s.write("x", x);
    s.write("y", y);
    s.write("kind", kind);
    s.write_vector("velocity", x, y);
    s.end();
  };
  std::string stop;
  {
    Snapshots s(path("f.h5"));
    snapshot(s, 0.0);
    fill();
    // The next snapshot and its XDMF fit in the room kept for them; then no room can be kept
    // for a third, and the file closes with both whole. A snapshot after that writes nothing.
    try {
      snapshot(s, 1.0);
    } catch (const UserError& e) {
      stop = e.what();
    }
    snapshot(s, 2.0);
  }
  EXPECT_EQ(stop, path("f.h5") + ": no space left on device at t = 1 s");
  const auto read = mpsfem::testing::read_snapshots(path("f.h5"));
  ASSERT_EQ(read.size(), 2u);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(read[k].time, k);
    ASSERT_EQ(read[k].x.size(), n);
    EXPECT_EQ(read[k].x[n - 1], k + static_cast<double>(n - 1));
  }
  // The XDMF on disk is whole and lists both.
  std::ifstream in(path("f.xdmf"));
  std::stringstream xml;
  xml << in.rdbuf();
  EXPECT_NE(xml.str().find("/snapshots/000001/points"), std::string::npos);
  EXPECT_EQ(xml.str().find("/snapshots/000002"), std::string::npos);
  EXPECT_EQ(xml.str().substr(xml.str().size() - 8), "</Xdmf>\n");
}

}  // namespace
