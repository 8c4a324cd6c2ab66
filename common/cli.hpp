#pragma once
// The command line shared by every executable: --case FILE --output DIR [--endpoint URI] [--help].
#include <map>
#include <string>
#include <vector>

namespace mpsfem {

struct CommandLine {
  std::string case_file;
  std::string output_dir = ".";
  std::string endpoint;                      // overrides coupling.endpoint when set
  std::string key_dir;                       // overrides coupling.keys when set
  std::string restart_dir;                   // --restart DIR: resume from its checkpoints
  long restart_step = -1;                    // --restart-step K: which ones
  std::map<std::string, std::string> extra;  // program-specific "--name value" options
};

struct ProgramInfo {
  const char* name;
  const char* summary;
  std::vector<std::pair<std::string, std::string>> extra_options;  // {"--modes K", "help"}
};

// Parses argv; prints help and exits 0 on --help; throws UserError on a bad option.
CommandLine parse_command_line(int argc, char** argv, const ProgramInfo& info);

// Runs body() and turns any exception into "name: message" on stderr and exit code 1.
int run_main(const char* name, int (*body)(int, char**), int argc, char** argv);

}  // namespace mpsfem
