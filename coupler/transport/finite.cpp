#include "coupler/transport/finite.hpp"

#include <cmath>
#include <vector>

namespace mpsfem::transport {

namespace {

namespace pb = google::protobuf;

std::string where(std::string path, double value, int index = -1) {
  if (index >= 0) path.append("[").append(std::to_string(index)).append("]");
  return path.append(std::isnan(value) ? " = nan" : value > 0 ? " = inf" : " = -inf");
}

// The one value for which +inf has a meaning: a solver with no step limit of its own.
bool may_be_infinite(const pb::FieldDescriptor* f) {
  return f->full_name() == "mpsfem.wire.DtProposal.dt_max";
}

std::string search(const pb::Message& m, const std::string& prefix) {
  const pb::Reflection* r = m.GetReflection();
  std::vector<const pb::FieldDescriptor*> fields;
  r->ListFields(m, &fields);
  for (const pb::FieldDescriptor* f : fields) {
    const std::string path = prefix + f->name();
    using T = pb::FieldDescriptor;
    if (f->cpp_type() == T::CPPTYPE_DOUBLE || f->cpp_type() == T::CPPTYPE_FLOAT) {
      const bool is_double = f->cpp_type() == T::CPPTYPE_DOUBLE;
      if (!f->is_repeated()) {
        const double v = is_double ? r->GetDouble(m, f) : r->GetFloat(m, f);
        if (!std::isfinite(v) && !(v > 0 && may_be_infinite(f))) return where(path, v);
        continue;
      }
      const int n = r->FieldSize(m, f);
      for (int i = 0; i < n; ++i) {
        const double v = is_double ? r->GetRepeatedDouble(m, f, i) : r->GetRepeatedFloat(m, f, i);
        if (!std::isfinite(v)) return where(path, v, i);
      }
    } else if (f->cpp_type() == T::CPPTYPE_MESSAGE) {
      if (!f->is_repeated()) {
        if (std::string found = search(r->GetMessage(m, f), path + "."); !found.empty())
          return found;
        continue;
      }
      for (int i = 0; i < r->FieldSize(m, f); ++i)
        if (std::string found =
                search(r->GetRepeatedMessage(m, f, i), path + "[" + std::to_string(i) + "].");
            !found.empty())
          return found;
    }
  }
  return {};
}

}  // namespace

std::string first_non_finite(const pb::Message& message) {
  return search(message, "");
}

}  // namespace mpsfem::transport
