// Writes docs/case-reference.md: every field of the case schema with its type, default, unit,
// range and the schema's comment, section by section from message Case down. Reads the
// descriptor set protoc writes with --include_source_info (the generated code keeps no comments).
//   case_reference CASE_DESCRIPTOR_SET > case-reference.md
#include <google/protobuf/descriptor.h>
#include <google/protobuf/descriptor.pb.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "case.pb.h"
#include "common/schema_range.hpp"

namespace pb = google::protobuf;

namespace {

// The comment protoc attached to an element (leading, then trailing), as one line.
template <class Element>
std::string comment(const Element& e) {
  pb::SourceLocation loc;
  if (!e.GetSourceLocation(&loc)) return "";
  std::istringstream in(loc.leading_comments + " " + loc.trailing_comments);
  std::string word, out;
  while (in >> word) out += (out.empty() ? "" : " ") + word;
  // A table cell: the pipe would end it.
  for (std::size_t at = out.find('|'); at != std::string::npos; at = out.find('|', at + 2))
    out.replace(at, 1, "\\|");
  return out;
}

std::string anchor(const pb::Descriptor& d) {
  std::string a;
  for (char c : d.name()) a += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return a;
}

std::string type_of(const pb::FieldDescriptor& f) {
  std::string t;
  if (f.message_type())
    t = "[" + f.message_type()->name() + "](#" + anchor(*f.message_type()) + ")";
  else if (f.enum_type())
    t = "enum " + f.enum_type()->name();
  else
    t = f.type_name();
  return f.is_repeated() ? "repeated " + t : t;
}

std::string default_of(const pb::FieldDescriptor& f) {
  if (f.is_repeated() || f.message_type()) return "";
  if (!f.has_default_value()) return "required";
  switch (f.cpp_type()) {
    case pb::FieldDescriptor::CPPTYPE_DOUBLE: {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%g", f.default_value_double());
      return buf;
    }
    case pb::FieldDescriptor::CPPTYPE_INT32:
      return std::to_string(f.default_value_int32());
    case pb::FieldDescriptor::CPPTYPE_BOOL:
      return f.default_value_bool() ? "true" : "false";
    case pb::FieldDescriptor::CPPTYPE_ENUM:
      return f.default_value_enum()->name();
    case pb::FieldDescriptor::CPPTYPE_STRING:
      return "\"" + f.default_value_string() + "\"";
    default:
      return "";
  }
}

// Sections in the order a reader meets them: Case, then each message the first time a field
// refers to it.
void collect(const pb::Descriptor& d, std::vector<const pb::Descriptor*>& order,
             std::set<const pb::Descriptor*>& seen) {
  if (!seen.insert(&d).second) return;
  order.push_back(&d);
  for (int i = 0; i < d.field_count(); ++i)
    if (const pb::Descriptor* m = d.field(i)->message_type()) collect(*m, order, seen);
}

void section(const pb::Descriptor& d, const pb::Descriptor& generated, std::ostream& out) {
  out << "\n## " << d.name() << "\n";
  if (const std::string c = comment(d); !c.empty()) out << "\n" << c << "\n";
  if (d.field_count() == 0) {
    out << "\nNo fields: its presence is the choice.\n";
    return;
  }
  out << "\n| field | type | default | unit | range | meaning |\n|---|---|---|---|---|---|\n";
  for (int i = 0; i < d.field_count(); ++i) {
    const pb::FieldDescriptor& f = *d.field(i);
    // Units and ranges from the compiled-in schema, whose options the program knows.
    const pb::FieldDescriptor& g = *generated.FindFieldByName(f.name());
    const std::optional<mpsfem::Interval>& range = mpsfem::schema_range(g);
    std::string meaning = comment(f);
    if (const pb::OneofDescriptor* o = f.real_containing_oneof())
      meaning = "one of `" + o->name() + "`: " + meaning;
    out << "| `" << f.name() << "` | " << type_of(f) << " | " << default_of(f) << " | "
        << mpsfem::schema_unit(g) << " | " << (range ? range->text : "") << " | " << meaning
        << " |\n";
  }
  for (int i = 0; i < d.enum_type_count(); ++i) {
    const pb::EnumDescriptor& e = *d.enum_type(i);
    out << "\n`" << e.name() << "`:\n";
    for (int v = 0; v < e.value_count(); ++v) {
      const std::string c = comment(*e.value(v));
      out << "- `" << e.value(v)->name() << "`" << (c.empty() ? "" : ": " + c) << "\n";
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: case_reference CASE_DESCRIPTOR_SET\n";
    return 2;
  }
  std::ifstream in(argv[1], std::ios::binary);
  pb::FileDescriptorSet set;
  if (!in || !set.ParseFromIstream(&in)) {
    std::cerr << "case_reference: " << argv[1] << ": not a descriptor set\n";
    return 1;
  }
  pb::DescriptorPool pool;
  for (const pb::FileDescriptorProto& file : set.file())
    if (!pool.BuildFile(file)) {
      std::cerr << "case_reference: " << argv[1] << ": cannot build " << file.name() << "\n";
      return 1;
    }
  const pb::Descriptor* root = pool.FindMessageTypeByName("mpsfem.config.Case");
  if (!root) {
    std::cerr << "case_reference: " << argv[1] << ": no message mpsfem.config.Case\n";
    return 1;
  }
  std::vector<const pb::Descriptor*> order;
  std::set<const pb::Descriptor*> seen;
  collect(*root, order, seen);
  std::cout
      << "# Case file reference\n\n"
         "Generated from `proto/case.proto` by `proto/case_reference.cpp` at build time; "
         "a test keeps this\npage equal to what the build generates. A case is one file of "
         "protobuf text format\n(message `Case`, below), in SI units. *required*: the field "
         "has no default and must be\ngiven where its section is used. A range is checked "
         "by the case loader for every value a case\ngives (round brackets exclude the "
         "end). Unit `l0`: in multiples of `fluid.l0`; `l0/U`: of `fluid.l0` over the scene's "
         "speed U\n(see `divergence_relaxation_time`).\n";
  for (const pb::Descriptor* d : order) {
    // Naming Case links the compiled schema in (and with it every message Case refers to).
    const pb::Descriptor* generated =
        mpsfem::config::Case::descriptor()->file()->pool()->FindMessageTypeByName(d->full_name());
    if (!generated) {
      std::cerr << "case_reference: " << d->full_name() << " is not in the compiled schema\n";
      return 1;
    }
    section(*d, *generated, std::cout);
  }
  return 0;
}
