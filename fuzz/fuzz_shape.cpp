// libFuzzer target: a user's section from a file of points (body.polygon.file), as every
// executable reads it, and what the fluid and the rigid body build on it. The input is the CSV
// file itself: any text, so any polygon a file can describe (crossing, degenerate, clockwise,
// with sharp keels or thin parts, off the tank). It must end in a UserError naming the file,
// line or field, or in a scene whose wall layer follows the outline (the fluid's particles and
// the rigid body's interface nodes): never a crash, a hang or an unbounded allocation.
#include <sys/stat.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

#include "common/case_loader.hpp"
#include "common/error.hpp"
#include "fluid_mps/scene.hpp"
#include "structure_rigid/rigid_body.hpp"

namespace {

// A 1 m tank at l0 = 20 mm (2,500 water particles): the scene stays small whatever the input.
const char* const kCase = R"(name: "fuzz_shape" end_time: 0.01 gravity { y: -9.81 }
fluid { density: 1000 l0: 0.02
  tank { lower { x: 0 y: 0 } upper { x: 1 y: 1 } }
  water { lower { x: 0 y: 0 } upper { x: 1 y: 0.5 } } }
structure { rigid { density: 500 } }
coupling { max_dt: 0.001 }
body { polygon { file: "section.csv" offset { x: 0.5 y: 0.6 } } }
)";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    const std::string d =
        std::string(tmp ? tmp : "/tmp") + "/mpsfem_fuzz_shape_" + std::to_string(::getpid());
    ::mkdir(d.c_str(), 0700);
    std::ofstream(d + "/section.case") << kCase;
    return d;
  }();
  std::ofstream(dir + "/section.csv", std::ios::binary)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  try {
    const mpsfem::config::Case cfg = mpsfem::load_case(dir + "/section.case");
    // fluid_mps refuses a scene too large for the machine before building it; here, one too large
    // for a fuzzing rate (an outline hundreds of metres long: the tank's top is open).
    if (mpsfem::mps::estimated_particles(cfg) > 2e5) return 0;
    const mpsfem::mps::Scene scene = mpsfem::mps::build_scene(cfg, dir + "/section.case");
    const mpsfem::rigid::RigidBody body(cfg);
    if (static_cast<std::size_t>(body.nodes()) != scene.interface_count) __builtin_trap();
  } catch (const mpsfem::UserError&) {
  }
  return 0;
}
