#include "common/schema_range.hpp"

#include <cmath>
#include <cstdlib>
#include <mutex>
#include <stdexcept>
#include <unordered_map>

#include "options.pb.h"

namespace mpsfem {

std::string Interval::requirement() const {
  if (!lo_closed && lo == 0 && std::isinf(hi)) return "must be positive";
  if (lo_closed && lo == 0 && std::isinf(hi)) return "must not be negative";
  return "must lie in " + text;
}

std::optional<Interval> parse_interval(std::string_view text) {
  if (text.size() < 5 || (text.front() != '(' && text.front() != '[') ||
      (text.back() != ')' && text.back() != ']'))
    return std::nullopt;
  const std::string inner(text.substr(1, text.size() - 2));
  const std::size_t comma = inner.find(',');
  if (comma == std::string::npos) return std::nullopt;
  // strtod reads "inf" and "-inf"; anything left over but spaces is not a number.
  auto number = [](const std::string& s, double& v) {
    char* end = nullptr;
    v = std::strtod(s.c_str(), &end);
    while (*end == ' ') ++end;
    return end != s.c_str() && *end == '\0' && !std::isnan(v);
  };
  Interval r{0, 0, text.front() == '[', text.back() == ']', std::string(text)};
  if (!number(inner.substr(0, comma), r.lo) || !number(inner.substr(comma + 1), r.hi) ||
      !(r.lo <= r.hi))
    return std::nullopt;
  return r;
}

namespace {

std::optional<Interval> parse_schema_range(const google::protobuf::FieldDescriptor& field) {
  if (!field.options().HasExtension(config::range)) return std::nullopt;
  const std::string& text = field.options().GetExtension(config::range);
  std::optional<Interval> r = parse_interval(text);
  if (!r)
    throw std::logic_error("case schema: " + field.full_name() + " has range \"" + text +
                           "\", not an interval");
  return r;
}

}  // namespace

const std::optional<Interval>& schema_range(const google::protobuf::FieldDescriptor& field) {
  // Parsed once per field: the loader asks for every value a case gives (and the fuzzer for
  // millions of cases).
  static std::mutex mutex;
  static std::unordered_map<const google::protobuf::FieldDescriptor*, std::optional<Interval>>
      parsed;
  const std::lock_guard<std::mutex> lock(mutex);
  if (const auto it = parsed.find(&field); it != parsed.end()) return it->second;
  return parsed.emplace(&field, parse_schema_range(field)).first->second;
}

std::string schema_unit(const google::protobuf::FieldDescriptor& field) {
  return field.options().GetExtension(config::unit);
}

}  // namespace mpsfem
