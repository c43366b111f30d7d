// libFuzzer target: a body JSON file (`fbm synth --body FILE`), then a short capture of it.
#include "fbm/synth/body.h"
#include "fbm/synth/synthesize.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fbm::fuzz::Run([&] {
    const fbm::synth::Body body = fbm::synth::ParseBodyJson(fbm::fuzz::Text(data, size), "fuzz.json");
    (void)fbm::synth::BodyToJson(body).dump();
  });
}
