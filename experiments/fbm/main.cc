// fbm: infer a body's kinematic structure from raw marker trajectories.
//
// Two programs from this file. fbm-full (FBM_ALL_COMMANDS) has every command. fbm has those that
// do not fit joint centres and runs fbm-full, found beside it, for the others (and for help and
// --version): joint centres need Ceres, whose 21 shared libraries (glog, SuiteSparse, LAPACK,
// ATLAS, gfortran, ...) the dynamic loader maps at every start, 2.5-4 ms of each command: a
// tenth of `fbm infer` on a lab capture of a few hundred frames.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include <unistd.h>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "experiments/fbm/commands.h"
#include "fbm/core/error.h"

namespace fbm::cli {

void AddReadOptions(CLI::App* app, ReadOptions* options) {
  app->add_flag("--keep-non-markers", options->keep_non_markers,
                "keep C3D points listed as model outputs (POINT:ANGLES, FORCES, ...)");
  app->add_flag("--strip-subject", options->strip_subject_prefix,
                "strip 'Subject:' prefixes from labels");
  app->add_flag("--keep-zeros{false}", options->zero_is_missing,
                "keep samples at exactly (0,0,0) as data (by default they are gaps)");
}

}  // namespace fbm::cli

namespace {

#if !FBM_ALL_COMMANDS
// Runs fbm-full from fbm's own directory with the same arguments; returns only if that fails.
int RunFullProgram(char** argv) {
  char self[4096];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  std::string full = "fbm-full";
  if (n > 0) {
    self[n] = '\0';
    const char* slash = std::strrchr(self, '/');
    full = std::string(self, slash ? static_cast<std::size_t>(slash - self + 1) : 0) + "fbm-full";
  }
  execv(full.c_str(), argv);
  std::fprintf(stderr, "fbm: internal error: cannot run %s (it has the commands that fit joint centres): %s\n", full.c_str(),
               std::strerror(errno));
  return 1;
}
#endif

}  // namespace

int main(int argc, char** argv) {
#if defined(__GLIBC__)
  // Memory freed by one step is reused by the next instead of going back to the system and being
  // faulted in again page by page (a page fault costs microseconds, more in a virtual machine):
  // the heap keeps 16 MB when it shrinks and grows by as much, and blocks below 32 MB come from
  // it rather than from a fresh mapping each (glibc's default adapts its threshold only after a
  // freed block). Larger blocks (a long capture's samples) are still mapped, and returned when
  // freed. `fbm infer` on the dense human: 2 300 -> 1 700 page faults (results/speed/HISTORY.md).
  mallopt(M_TOP_PAD, 16 << 20);
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
#endif
  CLI::App app{"fbm: Functional Body Mesh, kinematic structure from marker trajectories",
               "fbm"};
  app.set_version_flag("--version", FBM_VERSION);
  app.require_subcommand(1);
  fbm::cli::AddInfoCommand(app);
  fbm::cli::AddConvertCommand(app);
  fbm::cli::AddInferCommand(app);
#if FBM_ALL_COMMANDS
  fbm::cli::AddJointsCommand(app);
#endif
  fbm::cli::AddSynthCommand(app);
  fbm::cli::AddScoreCommand(app);
  fbm::cli::AddGmmCommand(app);
#if FBM_ALL_COMMANDS
  fbm::cli::AddDemoCommand(app);
#endif
  fbm::cli::AddSweepCommand(app);
#if FBM_ALL_COMMANDS
  fbm::cli::AddViewCommand(app);
  fbm::cli::AddFillCommand(app);
  fbm::cli::AddCheckCommand(app);
#else
  // Anything but one of the commands registered above (another command, help, --version, a
  // typo) is fbm-full's to answer.
  const auto own = app.get_subcommands([&](const CLI::App* c) { return argc > 1 && c->get_name() == argv[1]; });
  if (own.empty()) return RunFullProgram(argv);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const fbm::Error& e) {
    std::fprintf(stderr, "fbm: error: %s\n", e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "fbm: error: out of memory\n");
    return 2;
  } catch (const std::exception& e) {
    // Anything else is fbm's own failure, not the input's: one line and exit 1, never an abort.
    std::fprintf(stderr, "fbm: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
