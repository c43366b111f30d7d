#pragma once
// The files `fbm view` writes into its page, embedded into the binary at build time: the page
// template and the viewer (experiments/fbm/view/), and three.js from npm
// (experiments/fbm/view/node_modules/three, pinned by package-lock.json; `./fbm.sh` installs it).

#include <string_view>

namespace fbm::cli {

struct ViewAssets {
  std::string_view page_html;       // viewer.html: a template whose @@FBM_KEY@@ markers BuildViewPage replaces with the data
  std::string_view viewer_js;       // viewer.js, an ES module
  std::string_view three_core_js;   // three/build/three.core.js
  std::string_view three_module_js; // three/build/three.module.js (imports ./three.core.js)
  std::string_view orbit_controls_js;  // three/examples/jsm/controls/OrbitControls.js (imports three)
  std::string_view three_version;   // "0.187.0"; empty when the build found no three.js
  bool HasThree() const { return !three_core_js.empty(); }
};

const ViewAssets& EmbeddedViewAssets();

}  // namespace fbm::cli
