// The coupler daemon: reads the case, binds the endpoint, accepts one fluid and one structure
// participant and runs the case's coupling scheme (explicit CSS or implicit) until end_time.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "common/case_loader.hpp"
#include "common/checkpoint.hpp"
#include "common/cli.hpp"
#include "common/error.hpp"
#include "common/interrupt.hpp"
#include "common/shapes.hpp"
#include "coupler/scheme/coupling_scheme.hpp"
#include "coupler/transport/keys.hpp"

namespace {

// OUTPUT/coupler_verdict.txt, "key: value" lines for scripts/run and batch systems: status
// (running, then finished, failed or interrupted), and for a failure the process that failed
// first (a solver as its hello named it, or the coupler itself), its role and the reason. The
// file gets its space when the run starts, so that the verdict fits on a disk that filled up.
class Verdict {
 public:
  explicit Verdict(const std::string& dir)
      : path_(dir + "/coupler_verdict.txt"),
        fd_(::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644)) {
    const int error = fd_ < 0 ? errno : ::posix_fallocate(fd_, 0, kBytes);
    if (error != 0) throw mpsfem::UserError(path_ + ": " + std::strerror(error) + " (at start-up)");
    write("running", "", "", "");
  }
  ~Verdict() { ::close(fd_); }
  Verdict(const Verdict&) = delete;
  Verdict& operator=(const Verdict&) = delete;
  // Best effort: the coupler's one line on stderr says the same.
  void write(const std::string& status, const std::string& who, const std::string& role,
             std::string reason) noexcept {
    reason.resize(std::min<std::size_t>(reason.size(), kBytes / 2));
    std::string text = "status: " + status + "\n";
    if (!who.empty()) text += "failed: " + who + "\nrole: " + role + "\nreason: " + reason + "\n";
    const bool ok =
        ::pwrite(fd_, text.data(), text.size(), 0) == static_cast<ssize_t>(text.size()) &&
        ::ftruncate(fd_, static_cast<off_t>(text.size())) == 0;
    (void)ok;
  }

 private:
  static constexpr off_t kBytes = 4096;
  std::string path_;
  int fd_;
};

// Restart files of another case cannot continue this one: said with the case that wrote them
// (the coupler's restart file's stamp; files from before the stamp carry none).
void require_same_case(const std::string& writer, const std::string& dir, const std::string& name) {
  if (!writer.empty() && writer != name)
    throw mpsfem::UserError(mpsfem::shortened(dir) + ": its restart files were written by case '" +
                            writer + "', not by this case '" + name + "'");
}

// The newest step of DIR with a complete and valid set of restart files (the three processes'),
// saying on stderr why each newer one is passed over; UserError when there is none, or when
// they are another case's.
unsigned long newest_restart(const std::string& dir, const std::string& name) {
  using namespace mpsfem;
  std::vector<unsigned long> steps;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    unsigned long step = 0;
    char tail = 0;
    if (std::sscanf(e.path().filename().c_str(), "checkpoint_coupler_%lu.h%c", &step, &tail) == 2)
      steps.push_back(step);
  }
  if (ec) throw UserError(dir + ": " + ec.message());
  std::sort(steps.rbegin(), steps.rend());
  for (const unsigned long step : steps) {
    std::string writer;
    try {
      writer = CheckpointReader(checkpoint_path(dir, "coupler", step)).stamp("case");
      for (const char* who : {"fluid", "structure"})
        const CheckpointReader verified(checkpoint_path(dir, who, step));
    } catch (const UserError& e) {
      std::fprintf(stderr, "coupler: passing over step %lu: %s\n", step, e.what());
      continue;
    }
    require_same_case(writer, dir, name);
    return step;
  }
  throw UserError(dir + ": no complete and valid set of restart files (coupler, fluid, structure)");
}

// The largest message a participant of this case can need: its hello, at most 128 bytes a point
// (positions, normals, areas, connectivity, in 3D with room to spare) for four times the points
// the body's surface holds at fluid.l0, or the structure's own points if it has more, plus
// 64 KiB. A stranger's 200 MiB hello is cut off by ZeroMQ instead of stalling the coupler.
std::int64_t max_message_bytes(const mpsfem::config::Case& cfg) {
  const double l0 = cfg.fluid().l0();
  double points = 4.0 * mpsfem::wetted_length(cfg.body()) / l0;
  const auto& s = cfg.structure();
  if (s.has_fem()) points = std::max(points, 2.0 * s.fem().elements() * (s.fem().layers() + 1));
  if (s.has_rigid()) points = std::max(points, 1.0 * s.rigid().surface_nodes());
  return static_cast<std::int64_t>(128.0 * (points + 64.0)) + (64 << 10);
}

int coupler_main(int argc, char** argv) {
  using namespace mpsfem;
  // Needs no case: scripts/run and users of several machines make a run's keys with it.
  if (argc == 3 && std::strcmp(argv[1], "--make-keys") == 0) {
    transport::make_keys(argv[2]);
    return 0;
  }
  const CommandLine cl = parse_command_line(
      argc, argv,
      {"coupler",
       "CSS coupling daemon with KFBI mapping between fluid and structure",
       {{"--print participants|end_time",
         "print the solver executables the case names, or its end time in seconds, then exit"},
        {"--make-keys DIR",
         "alone: make the run's CURVE key pairs (coupler, fluid, structure) in DIR, then exit"},
        {"--newest-restart DIR",
         "print the newest step of DIR whose restart files are complete and valid, then exit"}}});
  const config::Case cfg = load_case(cl.case_file);
  if (cl.extra.contains("--newest-restart")) {
    std::printf("%lu\n", newest_restart(cl.extra.at("--newest-restart"), cfg.name()));
    return 0;
  }
  if (cl.extra.contains("--print")) {
    const std::string& what = cl.extra.at("--print");
    if (what == "end_time") {
      std::printf("%.17g\n", cfg.end_time());
      return 0;
    }
    if (what == "endpoint" || what == "keys") {
      const config::Coupling& k = cfg.coupling();
      std::printf("%s\n", (what == "endpoint" ? k.endpoint() : k.keys()).c_str());
      return 0;
    }
    if (what != "participants")
      throw UserError("--print takes participants, end_time, endpoint or keys, not '" + what + "'");
    const std::string fluid = cfg.has_fluid() ? cfg.fluid().solver() : "";
    const std::string structure = cfg.has_structure() ? cfg.structure().solver() : "";
    std::printf("%s%s%s\n", fluid.c_str(), fluid.empty() || structure.empty() ? "" : " ",
                structure.c_str());
    return 0;
  }
  if (!cfg.has_fluid() || !cfg.has_structure())
    throw UserError(cl.case_file + ": the coupler needs a fluid and a structure section");
  const Address address = coupling_address(cl, cfg.coupling());
  const config::Coupling& k = cfg.coupling();
  Verdict verdict(cl.output_dir);
  zmq::context_t context(1);
  transport::Hub hub(context, address, max_message_bytes(cfg));
  transport::Session session(
      hub, {k.heartbeat_interval(), k.participant_timeout(), k.connect_timeout()});
  try {
    session.accept();
    std::fprintf(stderr, "coupler: %s and %s joined on %s\n",
                 session.hello(wire::FLUID).solver_name().c_str(),
                 session.hello(wire::STRUCTURE).solver_name().c_str(), address.endpoint.c_str());
    const auto scheme = scheme::make_scheme(cfg, session, cl.output_dir);
    if (cl.restart_dir.empty()) {
      scheme->run();
    } else {
      const CheckpointReader r(checkpoint_path(cl.restart_dir, "coupler", cl.restart_step));
      require_same_case(r.stamp("case"), cl.restart_dir, cfg.name());
      scheme->restore(r);
      scheme->run(r.count("step"), r.scalar("time"));
    }
    std::fprintf(stderr, "coupler: profile: %s\n", scheme->profile().c_str());
    session.close();
  } catch (const transport::PeerFailure& e) {
    session.shutdown(e.what(), true);
    const std::string role = transport::role_name(e.role);
    const std::string who =
        session.joined(e.role)
            ? session.hello(e.role).solver_name()
            : (e.role == wire::FLUID ? cfg.fluid().solver() : cfg.structure().solver());
    verdict.write("failed", who, role, e.what());
    throw;
  } catch (const std::exception& e) {
    session.shutdown(e.what(), true);
    verdict.write(interrupted() ? "interrupted" : "failed", interrupted() ? "" : "coupler",
                  "coupler", e.what());
    throw;
  }
  verdict.write("finished", "", "", "");
  std::fprintf(stderr, "coupler: finished %s at t = %g s\n", cfg.name().c_str(), cfg.end_time());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return mpsfem::run_main("coupler", coupler_main, argc, argv);
}
