#pragma once
// Reads back the particle snapshots a solver wrote (/snapshots/NNNNNN/<field>, attribute time).
#include <hdf5.h>

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace mpsfem::testing {

struct Snapshot {
  double time = 0.0;
  std::vector<double> x, y;
  std::vector<int> kind;                              // where the file has it (particles)
  std::map<std::string, std::vector<double>> fields;  // the ones asked for
};

inline std::vector<Snapshot> read_snapshots(const std::string& path,
                                            const std::vector<std::string>& fields = {}) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) throw std::runtime_error("cannot open " + path);
  std::vector<std::string> names;
  const hid_t root = H5Gopen2(file, "snapshots", H5P_DEFAULT);
  H5G_info_t info;
  H5Gget_info(root, &info);
  for (hsize_t k = 0; k < info.nlinks; ++k) {
    char name[64];
    H5Lget_name_by_idx(root, ".", H5_INDEX_NAME, H5_ITER_INC, k, name, sizeof name, H5P_DEFAULT);
    names.emplace_back(name);
  }
  std::vector<Snapshot> snapshots;
  for (const std::string& name : names) {
    const hid_t group = H5Gopen2(root, name.c_str(), H5P_DEFAULT);
    Snapshot s;
    const hid_t attr = H5Aopen(group, "time", H5P_DEFAULT);
    H5Aread(attr, H5T_NATIVE_DOUBLE, &s.time);
    H5Aclose(attr);
    auto read = [&](const char* field, hid_t type, auto& out) {
      const hid_t set = H5Dopen2(group, field, H5P_DEFAULT);
      const hid_t space = H5Dget_space(set);
      out.resize(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
      H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
      H5Sclose(space);
      H5Dclose(set);
    };
    read("x", H5T_NATIVE_DOUBLE, s.x);
    read("y", H5T_NATIVE_DOUBLE, s.y);
    if (H5Lexists(group, "kind", H5P_DEFAULT) > 0) read("kind", H5T_NATIVE_INT, s.kind);
    for (const std::string& f : fields) read(f.c_str(), H5T_NATIVE_DOUBLE, s.fields[f]);
    H5Gclose(group);
    snapshots.push_back(std::move(s));
  }
  H5Gclose(root);
  H5Fclose(file);
  return snapshots;
}

}  // namespace mpsfem::testing
