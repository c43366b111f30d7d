// The page's files, embedded with the assembler's .incbin (ELF targets, GCC and Clang): the files
// are not copied into a C++ literal, so the build stays fast for three.js's 2 MB. CMake passes
// the paths (FBM_VIEW_*) and makes this file depend on them (OBJECT_DEPENDS).
#include "experiments/fbm/view_assets.h"

#define FBM_INCBIN(name, path)                                                           \
  __asm__(".pushsection .rodata\n.balign 16\n.global " #name "_begin\n" #name "_begin:\n" \
          ".incbin \"" path "\"\n.global " #name "_end\n" #name "_end:\n.byte 0\n.popsection\n"); \
  extern "C" const char name##_begin[];                                                  \
  extern "C" const char name##_end[];

FBM_INCBIN(fbm_view_page_html, FBM_VIEW_PAGE_HTML)
FBM_INCBIN(fbm_view_viewer_js, FBM_VIEW_VIEWER_JS)
#if FBM_VIEW_HAS_THREE
FBM_INCBIN(fbm_view_three_core_js, FBM_VIEW_THREE_CORE_JS)
FBM_INCBIN(fbm_view_three_module_js, FBM_VIEW_THREE_MODULE_JS)
FBM_INCBIN(fbm_view_orbit_controls_js, FBM_VIEW_ORBIT_CONTROLS_JS)
#endif

namespace fbm::cli {
namespace {

std::string_view View(const char* begin, const char* end) {
  return std::string_view(begin, static_cast<std::size_t>(end - begin));
}

}  // namespace

const ViewAssets& EmbeddedViewAssets() {
  static const ViewAssets assets = [] {
    ViewAssets a;
    a.page_html = View(fbm_view_page_html_begin, fbm_view_page_html_end);
    a.viewer_js = View(fbm_view_viewer_js_begin, fbm_view_viewer_js_end);
#if FBM_VIEW_HAS_THREE
    a.three_core_js = View(fbm_view_three_core_js_begin, fbm_view_three_core_js_end);
    a.three_module_js = View(fbm_view_three_module_js_begin, fbm_view_three_module_js_end);
    a.orbit_controls_js = View(fbm_view_orbit_controls_js_begin, fbm_view_orbit_controls_js_end);
    a.three_version = FBM_VIEW_THREE_VERSION;
#endif
    return a;
  }();
  return assets;
}

}  // namespace fbm::cli
