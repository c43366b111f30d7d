// fbm: infer a body's kinematic structure from raw marker trajectories.
#include <cstdio>
#include <exception>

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
  fbm::cli::AddJointsCommand(app);
  fbm::cli::AddSynthCommand(app);
  fbm::cli::AddScoreCommand(app);
  fbm::cli::AddGmmCommand(app);
  fbm::cli::AddDemoCommand(app);
  fbm::cli::AddSweepCommand(app);
  fbm::cli::AddViewCommand(app);
  fbm::cli::AddFillCommand(app);
  fbm::cli::AddCheckCommand(app);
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
