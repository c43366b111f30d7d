#include "fbm/structure/vertical.h"

#include <cctype>


namespace fbm {
Eigen::Vector3d FileVertical(const Capture& capture, std::string* source) {
  if (const Parameter* p = capture.c3d_parameters.Find("POINT", "Y_SCREEN")) {
    const auto s = p->AsStrings();
    if (!s.empty() && s[0].size() >= 2) {
      const char sign = s[0][0];
      const char axis = static_cast<char>(std::tolower(static_cast<unsigned char>(s[0][1])));
      if ((sign == '+' || sign == '-') && axis >= 'x' && axis <= 'z') {
        Eigen::Vector3d v = Eigen::Vector3d::Zero();
        v[axis - 'x'] = sign == '+' ? 1.0 : -1.0;
        *source = "POINT:Y_SCREEN " + s[0];
        return v;
      }
    }
  }
  *source = "the convention of ." + (capture.source.format.empty() ? std::string("c3d") : capture.source.format) + " files";
  return capture.source.format == "trc" ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
}

}  // namespace fbm
