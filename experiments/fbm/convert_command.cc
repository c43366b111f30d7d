// fbm convert IN OUT: any readable format to .c3d, .trc, .tsv or .csv, chosen by OUT's extension.
#include <cstdio>

#include "experiments/fbm/commands.h"
#include "fbm/core/error.h"
#include "fbm/io/capture_io.h"
#include "fbm/io/file.h"

namespace fbm::cli {
namespace {

struct ConvertArgs {
  std::string in, out;
  bool c3d_int = false;
  ReadOptions read;
};

}  // namespace

void AddConvertCommand(CLI::App& app) {
  auto args = std::make_shared<ConvertArgs>();
  CLI::App* cmd = app.add_subcommand("convert", "convert a capture to .c3d, .trc, .tsv or .csv (by OUT's extension)");
  cmd->add_option("IN", args->in, "input capture (.c3d, .trc, .tsv)")->required();
  cmd->add_option("OUT", args->out, "output file (.c3d, .trc, .tsv, .csv)")->required();
  cmd->add_flag("--c3d-int", args->c3d_int, "write C3D as scaled int16 instead of float");
  AddReadOptions(cmd, &args->read);
  cmd->callback([args] {
    if (!FormatFromExtension(args->out)) throw Error(args->out + ": cannot write this format (fbm writes .c3d, .trc, .tsv and .csv)");
    CheckOutputPath(args->out, {args->in});
    const Capture cap = ReadCapture(args->in, args->read);
    WriteOptions w;
    w.c3d.storage = args->c3d_int ? C3dStorage::kInt16 : C3dStorage::kFloat;
    WriteCapture(cap, args->out, w);
    std::printf("wrote %s: %d markers, %d frames\n", args->out.c_str(), cap.NumMarkers(), cap.NumFrames());
  });
}

}  // namespace fbm::cli
