// libFuzzer target: the whole read-then-infer path of `fbm infer` on small inputs of any format
// (recognised by content), both methods, and the model written as JSON.
#include "fbm/io/capture_io.h"
#include "fbm/io/model_io.h"
#include "fbm/structure/pipeline.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fbm::fuzz::Run([&] {
    fbm::Capture c = fbm::ParseCapture(fbm::fuzz::Bytes(data, size), "fuzz", std::nullopt);
    // Inference costs markers^2 x frames; bound it so that an execution stays well under a second.
    if (c.NumMarkers() > 32 || c.NumFrames() > 1500) return;
    std::vector<std::string> dropped;
    c = fbm::DropNeverSeenMarkers(std::move(c), &dropped);
    for (const fbm::FbmMethod method : {fbm::FbmMethod::kPaper, fbm::FbmMethod::kAuto}) {
      fbm::FbmOptions o;
      o.method = method;
      o.ranges.num_threads = 1;
      o.gmm.num_threads = 1;
      o.automatic.parts.num_threads = 1;
      const fbm::FbmResult r = fbm::InferFbm(o, c);
      (void)fbm::ModelToJson(r.model).dump();
    }
  });
}
