#pragma once
// Field snapshots in HDF5 (/snapshots/NNNNNN/<field>, attribute "time") with an XDMF file beside
// it that ParaView opens as a time series with any of its XDMF readers: the geometry is one N x 3
// array (/snapshots/NNNNNN/points, z = 0 in 2D; Xdmf3ReaderS, the reader ParaView picks, crashes
// on the X_Y form), vectors are 3-component arrays. Points are a Polyvertex cloud (particles, a
// cell each: /snapshots/NNNNNN/cells) or, when a connectivity is given, cells of one type (FEM
// meshes). Each snapshot is flushed when closed,
// and the XDMF rewritten whole: a process killed at any step leaves both readable. The file keeps
// room on disk for its next snapshot; a write that fails, or room that cannot be kept (a full
// disk), drops the snapshot under way, closes the file and throws UserError.
#include <hdf5.h>

#include <span>
#include <string>
#include <vector>

#include "common/output_space.hpp"

namespace mpsfem {

class Snapshots {
 public:
  // topology: "Polyvertex", or an XDMF cell type ("Polyline" with nodes_per_cell 2,
  // "Quadrilateral") whose connectivity is written once with set_connectivity().
  Snapshots(const std::string& h5_path, std::string topology = "Polyvertex",
            int nodes_per_cell = 1);
  ~Snapshots();
  Snapshots(const Snapshots&) = delete;
  Snapshots& operator=(const Snapshots&) = delete;

  void set_connectivity(std::span<const int> cells);
  // Opens a snapshot of `points` points; the fields written next belong to it. x and y are the
  // geometry; every other field becomes a node attribute.
  void begin(double time, std::size_t points);
  void write(const std::string& name, std::span<const double> values);
  void write(const std::string& name, std::span<const int> values);
  // A field per cell (element) of the connectivity.
  void write_cells(const std::string& name, std::span<const double> values);
  // A vector per point from its components (z = 0 in 2D): ParaView draws it as one vector
  // (glyphs, streamlines) instead of two scalars.
  void write_vector(const std::string& name, std::span<const double> x, std::span<const double> y);
  void end();

 private:
  void write_xdmf();
  void check(bool ok, const std::string& path);
  [[noreturn]] void fail(const std::string& path, int error);
  void keep_room(std::size_t bytes);
  std::size_t file_size() const;

  struct Entry {
    double time;
    std::string group;
    std::size_t points;
    std::vector<std::pair<std::string, bool>> fields;  // name, is_integer
    std::vector<std::string> vectors;
    std::vector<std::string> cell_fields;
  };
  std::string h5_path_, xdmf_path_, xdmf_tmp_, topology_;  // xdmf_tmp_: the next XDMF
  int nodes_per_cell_;
  std::size_t cells_ = 0;
  hid_t file_ = -1, group_ = -1;
  std::vector<double> x_, y_;          // the snapshot's coordinates, for its N x 3 geometry
  std::vector<int> point_index_;       // 0 .. N - 1: a point cloud's cells, one point each
  std::vector<double> vector_buffer_;  // N x 3 workspace of write_vector
  double time_ = 0.0;                  // of the snapshot under way, for messages
  FileTail tail_;                      // of the HDF5 file, destroyed after it is closed
  FileTail xdmf_tail_;                 // of the next XDMF, written beside the last one
  std::size_t xdmf_bytes_ = 0;         // of the last XDMF
  std::size_t bytes_per_point_ = 24 * sizeof(double);  // the largest snapshot's, a bound first
  std::size_t size_before_ = 0;                        // of the file, before the snapshot
  std::vector<Entry> entries_;
};

}  // namespace mpsfem
