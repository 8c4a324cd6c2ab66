#pragma once
// Reads a text-format case (proto/case.proto) and checks every value a solver relies on.
// Errors are one line: "FILE:LINE: field.path = value: why".
#include <string>

#include "case.pb.h"

namespace mpsfem {

// Parses and validates; throws UserError naming file, line and field on the first problem.
config::Case load_case(const std::string& path);
// The same for a case held in memory; `name` stands for the file in error lines.
config::Case parse_case(const std::string& text, const std::string& name);

}  // namespace mpsfem
