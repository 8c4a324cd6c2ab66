#include "common/cli.hpp"

#include <hdf5.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>

#include "case.pb.h"
#include "common/address.hpp"
#include "common/error.hpp"
#include "common/interrupt.hpp"
#include "common/output_space.hpp"

namespace mpsfem {

namespace {

void print_help(const ProgramInfo& info) {
  std::printf("%s: %s\n\nusage: %s --case FILE [--output DIR] [--endpoint URI] [--keys DIR]",
              info.name, info.summary, info.name);
  for (const auto& [flag, help] : info.extra_options) std::printf(" [%s]", flag.c_str());
  std::printf(
      "\n\n  --case FILE      case file (text-format Protocol Buffers, schema proto/case.proto)\n"
      "  --output DIR     folder for results (created if missing; default .)\n"
      "  --endpoint URI   coupler endpoint, overriding coupling.endpoint\n"
      "  --keys DIR       folder of the run's CURVE keys, overriding coupling.keys\n"
      "  --restart DIR    resume from the checkpoints in DIR (with --restart-step K)\n");
  for (const auto& [flag, help] : info.extra_options)
    std::printf("  %-16s %s\n", flag.c_str(), help.c_str());
  std::printf("  --help           this text\n");
}

bool is_extra(const ProgramInfo& info, const std::string& flag) {
  for (const auto& [spec, help] : info.extra_options)
    if (spec.substr(0, spec.find(' ')) == flag) return true;
  return false;
}

}  // namespace

CommandLine parse_command_line(int argc, char** argv, const ProgramInfo& info) {
  CommandLine cl;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") {
      print_help(info);
      std::exit(0);
    }
    if (i + 1 >= argc) throw UserError("option " + flag + " needs a value (see --help)");
    const std::string value = argv[++i];
    if (flag == "--case")
      cl.case_file = value;
    else if (flag == "--output")
      cl.output_dir = value;
    else if (flag == "--endpoint")
      cl.endpoint = value;
    else if (flag == "--keys")
      cl.key_dir = value;
    else if (flag == "--restart")
      cl.restart_dir = value;
    else if (flag == "--restart-step")
      cl.restart_step = std::stol(value);
    else if (is_extra(info, flag))
      cl.extra[flag] = value;
    else
      throw UserError("unknown option " + flag + " (see --help)");
  }
  if (cl.case_file.empty()) throw UserError("missing --case FILE (see --help)");
  if (!cl.restart_dir.empty() && cl.restart_step < 0)
    throw UserError("--restart needs --restart-step K");
  std::error_code ec;
  std::filesystem::create_directories(cl.output_dir, ec);
  if (ec) throw UserError("cannot create output folder " + cl.output_dir + ": " + ec.message());
  reserve_log_space();
  return cl;
}

Address coupling_address(const CommandLine& cl, const config::Coupling& coupling) {
  return {cl.endpoint.empty() ? coupling.endpoint() : cl.endpoint,
          cl.key_dir.empty() ? coupling.keys() : cl.key_dir};
}

int run_main(const char* name, int (*body)(int, char**), int argc, char** argv) {
  install_interrupt_handlers();
  // Every HDF5 failure is reported as one line, and HDF5 closes nothing at exit: the outputs
  // close themselves, and a file whose close failed on a full disk crashed its exit handler.
  H5dont_atexit();
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  try {
    return body(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", name, e.what());
    return 1;
  }
}

}  // namespace mpsfem
