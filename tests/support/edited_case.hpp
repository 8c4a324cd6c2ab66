#pragma once
// A shipped case with parts of its text replaced, written to a temporary file for one test and
// removed with it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace mpsfem::testing {

struct EditedCase {
  std::string path;
  EditedCase(const EditedCase&) = delete;
  EditedCase& operator=(const EditedCase&) = delete;
  explicit EditedCase(std::string p) : path(std::move(p)) {}
  ~EditedCase() { std::filesystem::remove(path); }
};

// `file` with each `from` of its text replaced by `to` (each must be there), as TAG_PID.case.
inline EditedCase edited_case(const std::string& file, const std::string& tag,
                              const std::vector<std::pair<std::string, std::string>>& edits) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  std::string edited = text.str();
  for (const auto& [from, to] : edits) {
    const auto at = edited.find(from);
    EXPECT_NE(at, std::string::npos) << file << " has no '" << from << "'";
    if (at != std::string::npos) edited.replace(at, from.size(), to);
  }
  const std::string path =
      ::testing::TempDir() + "/" + tag + "_" + std::to_string(::getpid()) + ".case";
  std::ofstream(path) << edited;
  return EditedCase(path);
}

}  // namespace mpsfem::testing
