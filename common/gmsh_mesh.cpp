#include "common/gmsh_mesh.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <fstream>

#include "common/error.hpp"

namespace mpsfem {

namespace {

using Reader = void (*)(const std::string&, const std::string&, SectionMesh&, std::string&);

// The plugin beside this executable (build/bin, or the container's bin), loaded at the first
// Gmsh file; the reason it could not be, for the error line.
Reader reader(const std::string& field) {
  static std::string why;
  static const Reader loaded = []() -> Reader {
    char self[4096];
    const ssize_t n = ::readlink("/proc/self/exe", self, sizeof self - 1);
    std::string dir = n > 0 ? std::string(self, static_cast<std::size_t>(n)) : std::string();
    dir = dir.substr(0, dir.find_last_of('/') + 1);
    void* plugin = ::dlopen((dir + "libmpsfem_gmsh.so").c_str(), RTLD_NOW | RTLD_LOCAL);
    void* entry = plugin ? ::dlsym(plugin, "mpsfem_read_section_mesh") : nullptr;
    if (!entry) why = ::dlerror();
    return reinterpret_cast<Reader>(entry);
  }();
  if (!loaded)
    throw UserError(field + ": Gmsh meshes need libmpsfem_gmsh.so beside the executable (" + why +
                    ")");
  return loaded;
}

}  // namespace

std::string beside_case(const std::string& case_path, const std::string& file) {
  const std::size_t slash = case_path.find_last_of('/');
  if (file.empty() || file[0] == '/' || slash == std::string::npos) return file;
  return case_path.substr(0, slash + 1) + file;
}

SectionMesh read_section_mesh(const std::string& path, const std::string& field) {
  if (!std::ifstream(path)) throw UserError(field + " = \"" + path + "\": cannot open it");
  SectionMesh mesh;
  std::string error;
  reader(field)(path, field, mesh, error);
  if (!error.empty()) throw UserError(error);
  return mesh;
}

}  // namespace mpsfem
