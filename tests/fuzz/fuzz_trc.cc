// libFuzzer target: the TRC reader.
#include "fbm/io/trc.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fbm::fuzz::Run([&] {
    const fbm::Capture c = fbm::ParseTrc(fbm::fuzz::Text(data, size), "fuzz.trc");
    (void)fbm::EncodeTrc(c, "fuzz.trc");  // what was read can be written again
  });
}
