#pragma once
// Launches the coupler and two participants as real processes on a private ipc endpoint.
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <utility>

#include "tests/support/process.hpp"

namespace mpsfem::testing {

// The output folder is removed when the run goes out of scope in a test that has not failed
// (a failed test keeps it, for its logs).
struct CoupledRun {
  std::string out;
  std::unique_ptr<Process> coupler, fluid, structure;

  CoupledRun() = default;
  CoupledRun(CoupledRun&& o) noexcept
      : out(std::exchange(o.out, {})),
        coupler(std::move(o.coupler)),
        fluid(std::move(o.fluid)),
        structure(std::move(o.structure)) {}
  CoupledRun& operator=(CoupledRun&&) = delete;
  ~CoupledRun() {
    coupler.reset();
    fluid.reset();
    structure.reset();
    std::error_code ignored;
    if (!out.empty() && !::testing::Test::HasFailure()) std::filesystem::remove_all(out, ignored);
  }
};

// Polls `ready` every 10 ms for up to `seconds`: whether it came true in that time.
inline bool within(double seconds, const std::function<bool()>& ready) {
  for (int i = 0; i < static_cast<int>(seconds * 100); ++i) {
    if (ready()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return ready();
}

// Waits (up to 10 s) until the coupler says both participants have joined: the run is under way.
inline bool joined(const CoupledRun& r) {
  return within(10.0, [&] { return r.coupler->log().find(" joined on ") != std::string::npos; });
}

inline CoupledRun launch(const std::string& case_file, const std::string& fluid,
                         const std::string& structure, const std::string& tag) {
  const std::string bin = MPSFEM_BIN_DIR;
  CoupledRun r;
  r.out = ::testing::TempDir() + "/" + tag + "_" + std::to_string(::getpid());
  std::filesystem::create_directories(r.out);
  const std::string endpoint = "ipc://" + r.out + "/coupler.sock";
  auto start = [&](const std::string& exe) {
    return std::make_unique<Process>(
        std::vector<std::string>{bin + "/" + exe, "--case", case_file, "--output", r.out,
                                 "--endpoint", endpoint},
        r.out + "/" + exe + ".log");
  };
  r.coupler = start("coupler");
  r.fluid = start(fluid);
  r.structure = start(structure);
  return r;
}

}  // namespace mpsfem::testing
