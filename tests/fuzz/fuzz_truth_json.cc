// libFuzzer target: truth.json and label maps, as `fbm score` reads them.
#include "fbm/io/internal/json_text.h"
#include "fbm/io/label_map.h"
#include "fbm/io/truth_io.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fbm::fuzz::Run([&] {
    const nlohmann::json j = fbm::internal::ParseJsonText(fbm::fuzz::Text(data, size), "fuzz.json");
    const std::vector<std::string> labels = {"LASI", "RASI", "LKNE", "RKNE", "C7", "head1", "Lthigh1"};
    if (fbm::IsLabelMap(j)) {
      (void)fbm::ReferenceFromLabelMap(j, labels, "fuzz.json");
    } else {
      (void)fbm::ReferenceFromTruthJson(j, "fuzz.json");
    }
  });
}
