// libFuzzer target: the C3D reader (every processor and storage variant, parameters, labels).
#include "fbm/io/c3d_reader.h"
#include "fbm/io/model_io.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fbm::fuzz::Run([&] {
    fbm::ReadOptions options;
    options.zero_is_missing = size % 2 == 0;  // both settings of each, chosen by the input
    options.keep_quality = size % 4 < 2;
    const fbm::Capture c = fbm::ParseC3d(fbm::fuzz::Bytes(data, size), "fuzz.c3d", options);
    // Whatever labels the file held must be writable as JSON (model.json holds them).
    (void)nlohmann::json(c.labels).dump();
  });
}
