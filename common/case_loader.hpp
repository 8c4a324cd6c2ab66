#pragma once
// Reads a text-format case (proto/case.proto) and checks every value a solver relies on.
// Errors are one line: "FILE:LINE: field.path = value: why".
#include <string>

#include "case.pb.h"

namespace mpsfem {

// The largest case file read: the longest shipped case with its points inline is a few KiB, and
// a CSV or Gmsh file holds a long outline; anything larger is a wrong file, refused unread.
inline constexpr long kMaxCaseBytes = 16l << 20;

// Parses and validates; throws UserError naming file, line and field on the first problem. A
// path that is not a regular file (a FIFO, a device, a folder) is refused before it is opened.
config::Case load_case(const std::string& path);
// The same for a case held in memory; `name` stands for the file in error lines.
config::Case parse_case(const std::string& text, const std::string& name);

}  // namespace mpsfem
