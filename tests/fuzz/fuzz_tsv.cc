// libFuzzer target: the Qualisys TSV reader.
#include "fbm/io/tsv.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fbm::fuzz::Run([&] {
    const fbm::Capture c = fbm::ParseTsv(fbm::fuzz::Text(data, size), "fuzz.tsv");
    (void)fbm::EncodeTsv(c);
  });
}
