// libFuzzer target: model.json, as `fbm joints` and `fbm score` read it.
#include "fbm/io/model_io.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fbm::fuzz::Run([&] {
    const fbm::FbmModel m = fbm::ParseModelJson(fbm::fuzz::Text(data, size), "fuzz.json");
    (void)fbm::ModelToJson(m).dump();  // a model read is a model that can be written
    (void)fbm::ModelToDot(m);
  });
}
