#pragma once
// The range a field of the case schema accepts, as proto/options.proto's (range) option states it
// in interval notation: "(0, inf)", "[0, 1]", "(-1, 0.5)".

#include <optional>
#include <string>
#include <string_view>

namespace google::protobuf {
class FieldDescriptor;
}

namespace mpsfem {

struct Interval {
  double lo, hi;
  bool lo_closed, hi_closed;
  std::string text;  // as written in the schema

  bool contains(double v) const {
    return (lo_closed ? v >= lo : v > lo) && (hi_closed ? v <= hi : v < hi);
  }
  // What a refused value is told: "must be positive", "must lie in [0, 1]".
  std::string requirement() const;
};

// Null for text that is not an interval with lo <= hi.
std::optional<Interval> parse_interval(std::string_view text);

// The field's (range) option, parsed once per field; null when it has none. Throws
// std::logic_error for an option that is not an interval (a schema error, caught by the tests).
const std::optional<Interval>& schema_range(const google::protobuf::FieldDescriptor& field);

// The field's (unit) option, empty when it has none.
std::string schema_unit(const google::protobuf::FieldDescriptor& field);

}  // namespace mpsfem
