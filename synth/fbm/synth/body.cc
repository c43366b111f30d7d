#include "fbm/synth/body.h"

#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>

#include <Eigen/Geometry>

#include "fbm/core/error.h"
#include "fbm/io/file.h"
#include "fbm/io/internal/json_text.h"

namespace fbm::synth {
namespace {

using V = Eigen::Vector3d;

Joint Ball(double x_lo, double x_hi, double y_lo, double y_hi, double z_lo, double z_hi) {
  Joint j;
  j.type = JointType::kBall;
  j.limits_deg = {{{x_lo, x_hi}, {y_lo, y_hi}, {z_lo, z_hi}}};
  return j;
}

Joint Hinge(const V& axis, double lo, double hi) {
  Joint j;
  j.type = JointType::kHinge;
  j.axis = axis.normalized();
  j.limits_deg = {{{lo, hi}, {0, 0}, {0, 0}}};
  return j;
}

struct Builder {
  Body body;
  int Add(const std::string& name, const std::string& parent, const V& joint, const Joint& j, bool sta = false,
          bool chest = false) {
    Segment s;
    s.name = name;
    s.parent = parent.empty() ? -1 : body.FindSegment(parent);
    s.joint_in_parent_mm = joint;
    s.joint = j;
    s.sta = sta;
    s.chest = chest;
    body.segments.push_back(s);
    return static_cast<int>(body.segments.size()) - 1;
  }
  void Mark(const std::string& name, const std::string& segment, const V& offset) {
    body.markers.push_back({name, body.FindSegment(segment), offset});
  }
};

// Plug-in-Gait-like human in a T-pose: 1.75 m tall, pelvis origin midway between the hip joint
// centres 950 mm up. Joint ranges are those of active ROM (about 80 % of the passive range).
Body Human(bool dense) {
  Builder b;
  b.body.name = dense ? "human-dense" : "human";
  b.Add("pelvis", "", V(0, 0, 950), Ball(-20, 20, -20, 20, -30, 30));
  b.Add("thorax", "pelvis", V(0, 0, 100), Ball(-25, 25, -20, 35, -35, 35), false, true);
  b.Add("head", "thorax", V(0, 0, 450), Ball(-35, 35, -40, 45, -60, 60));
  for (int side : {+1, -1}) {
    const std::string s = side > 0 ? "L" : "R";
    const double y = side;
    b.Add(s + "upperarm", "thorax", V(0, 180 * y, 400), Ball(-70, 70, -80, 80, -70, 70), true);
    // Elbow flexion about the vertical axis of the T-pose, bending the forearm forward.
    b.Add(s + "forearm", s + "upperarm", V(0, 300 * y, 0), Hinge(V(0, 0, -y), 0, 140));
    b.Add(s + "hand", s + "forearm", V(0, 260 * y, 0), Ball(-50, 50, -60, 60, -20, 20));
    b.Add(s + "thigh", "pelvis", V(0, 90 * y, 0), Ball(-35, 35, -90, 30, -35, 35), true);
    // Knee flexion about the medio-lateral axis, taking the shank backwards.
    b.Add(s + "shank", s + "thigh", V(0, 0, -430), Hinge(V(0, 1, 0), 0, 120), true);
    b.Add(s + "foot", s + "shank", V(0, 0, -420), Hinge(V(0, 1, 0), -25, 35));
  }
  b.body.head = b.body.FindSegment("head");
  if (!dense) {
    b.Mark("LFHD", "head", V(80, 60, 150));
    b.Mark("RFHD", "head", V(80, -60, 150));
    b.Mark("LBHD", "head", V(-90, 60, 130));
    b.Mark("RBHD", "head", V(-90, -60, 130));
    b.Mark("C7", "thorax", V(-70, 0, 440));
    b.Mark("T10", "thorax", V(-110, 0, 200));
    b.Mark("CLAV", "thorax", V(70, 0, 400));
    b.Mark("STRN", "thorax", V(110, 0, 220));
    b.Mark("RBAK", "thorax", V(-100, -80, 300));
    b.Mark("LASI", "pelvis", V(80, 120, 60));
    b.Mark("RASI", "pelvis", V(80, -120, 60));
    b.Mark("LPSI", "pelvis", V(-90, 50, 80));
    b.Mark("RPSI", "pelvis", V(-90, -50, 80));
    for (int side : {+1, -1}) {
      const std::string s = side > 0 ? "L" : "R";
      const double y = side;
      b.Mark(s + "SHO", s + "upperarm", V(0, 10 * y, 50));
      b.Mark(s + "UPA", s + "upperarm", V(-30, 150 * y, -40));
      b.Mark(s + "ELB", s + "upperarm", V(0, 290 * y, 40));
      b.Mark(s + "FRA", s + "forearm", V(30, 120 * y, 40));
      b.Mark(s + "WRA", s + "forearm", V(40, 255 * y, 0));
      b.Mark(s + "WRB", s + "forearm", V(-40, 255 * y, 0));
      b.Mark(s + "FIN", s + "hand", V(0, 80 * y, 10));
      b.Mark(s + "HND", s + "hand", V(30, 50 * y, -15));
      b.Mark(s + "THI", s + "thigh", V(20, 70 * y, -220));
      b.Mark(s + "KNE", s + "thigh", V(0, 55 * y, -430));
      b.Mark(s + "TIB", s + "shank", V(20, 50 * y, -200));
      b.Mark(s + "ANK", s + "shank", V(0, 40 * y, -420));
      b.Mark(s + "HEE", s + "foot", V(-60, 0, -60));
      b.Mark(s + "TOE", s + "foot", V(150, 0, -40));
      b.Mark(s + "MT5", s + "foot", V(110, 40 * y, -50));
    }
    return b.body;
  }
  // Dense: 6 to 10 markers per segment on a cylinder about the segment's long axis.
  struct Shape {
    V axis;  // from the proximal joint to the distal end
    double radius;
  };
  auto shape = [](const std::string& n) -> Shape {
    const double y = n[0] == 'R' ? -1 : 1;
    if (n == "pelvis") return {V(0, 0, 120), 110};
    if (n == "thorax") return {V(0, 0, 420), 120};
    if (n == "head") return {V(0, 0, 200), 90};
    if (n.ends_with("upperarm")) return {V(0, 280 * y, 0), 50};
    if (n.ends_with("forearm")) return {V(0, 240 * y, 0), 40};
    if (n.ends_with("hand")) return {V(0, 90 * y, 0), 35};
    if (n.ends_with("thigh")) return {V(0, 0, -400), 70};
    if (n.ends_with("shank")) return {V(0, 0, -390), 50};
    return {V(160, 0, -50), 40};  // foot
  };
  for (int s = 0; s < static_cast<int>(b.body.segments.size()); ++s) {
    const std::string& n = b.body.segments[s].name;
    const Shape sh = shape(n);
    const int k = 6 + (s * 7) % 5;  // 6..10, fixed per segment
    const V a = sh.axis.normalized();
    const V u = (std::abs(a.z()) > 0.9 ? V(1, 0, 0) : V(0, 0, 1)).cross(a).normalized();
    const V w = a.cross(u);
    for (int m = 0; m < k; ++m) {
      const double phi = 2 * std::numbers::pi * (m + 0.37 * (m % 2)) / k;
      const double along = 0.15 + 0.7 * ((m * 0.618034) - std::floor(m * 0.618034));
      b.Mark(n + "_" + std::to_string(m + 1), n, along * sh.axis + sh.radius * (std::cos(phi) * u + std::sin(phi) * w));
    }
  }
  return b.body;
}

// A medium-sized dog standing: body along +x (head forward), withers 550 mm up.
Body Dog() {
  Builder b;
  b.body.name = "dog";
  b.Add("pelvis", "", V(-250, 0, 520), Ball(-15, 15, -20, 20, -20, 20));
  b.Add("thorax", "pelvis", V(300, 0, 20), Ball(-20, 20, -25, 25, -25, 25), false, true);
  b.Add("neck", "thorax", V(220, 0, 60), Ball(-25, 25, -50, 30, -40, 40));
  b.Add("head", "neck", V(120, 0, 120), Ball(-30, 30, -40, 40, -45, 45));
  b.Add("tail1", "pelvis", V(-120, 0, 20), Ball(-40, 40, -50, 50, -50, 50));
  b.Add("tail2", "tail1", V(-120, 0, -10), Ball(-40, 40, -50, 50, -50, 50));
  b.Add("tail3", "tail2", V(-110, 0, -10), Ball(-40, 40, -50, 50, -50, 50));
  for (int side : {+1, -1}) {
    const std::string s = side > 0 ? "L" : "R";
    const double y = side;
    // Hind leg: thigh, crus (lower leg), hind paw; fore leg: upper arm, forearm, fore paw.
    b.Add(s + "thigh", "pelvis", V(0, 80 * y, -30), Ball(-15, 15, -50, 40, -15, 15), true);
    b.Add(s + "crus", s + "thigh", V(60, 0, -200), Hinge(V(0, 1, 0), -60, 10), true);
    b.Add(s + "hindpaw", s + "crus", V(-70, 0, -190), Hinge(V(0, 1, 0), -20, 50));
    b.Add(s + "upperarm", "thorax", V(60, 90 * y, -60), Ball(-15, 15, -40, 50, -15, 15), true);
    b.Add(s + "forearm", s + "upperarm", V(-40, 0, -180), Hinge(V(0, 1, 0), -10, 70));
    b.Add(s + "forepaw", s + "forearm", V(0, 0, -190), Hinge(V(0, 1, 0), -40, 20));
  }
  b.body.head = b.body.FindSegment("head");
  auto three = [&](const std::string& seg, const V& a, const V& c, const V& d) {
    b.Mark(seg + "1", seg, a);
    b.Mark(seg + "2", seg, c);
    b.Mark(seg + "3", seg, d);
  };
  three("pelvis", V(-60, 50, 70), V(-60, -50, 70), V(40, 0, 90));
  three("thorax", V(60, 0, 110), V(180, 60, 60), V(180, -60, 60));
  b.Mark("neck1", "neck", V(60, 0, 90));
  b.Mark("neck2", "neck", V(80, 50, 40));
  b.Mark("neck3", "neck", V(80, -50, 40));
  three("head", V(40, 50, 60), V(40, -50, 60), V(150, 0, 0));
  b.Mark("head4", "head", V(0, 0, 90));
  for (const char* t : {"tail1", "tail2", "tail3"}) {
    b.Mark(std::string(t) + "a", t, V(-60, 15, 25));
    b.Mark(std::string(t) + "b", t, V(-80, -15, -10));
  }
  for (int side : {+1, -1}) {
    const std::string s = side > 0 ? "L" : "R";
    const double y = side;
    three(s + "thigh", V(40, 40 * y, -60), V(30, 45 * y, -150), V(-20, 40 * y, -100));
    three(s + "crus", V(-20, 35 * y, -60), V(-50, 30 * y, -150), V(0, 30 * y, -110));
    b.Mark(s + "hindpaw1", s + "hindpaw", V(20, 25 * y, -80));
    b.Mark(s + "hindpaw2", s + "hindpaw", V(50, 0, -100));
    three(s + "upperarm", V(20, 40 * y, -60), V(-10, 45 * y, -140), V(30, 40 * y, -120));
    three(s + "forearm", V(20, 30 * y, -60), V(10, 30 * y, -150), V(-20, 30 * y, -110));
    b.Mark(s + "forepaw1", s + "forepaw", V(20, 25 * y, -80));
    b.Mark(s + "forepaw2", s + "forepaw", V(50, 0, -100));
  }
  return b.body;
}

// A chain hanging from 2 m: segment i > 0 joins segment i - 1 by a ball joint 300 mm below it.
Body Chain(int segments, int markers) {
  if (segments < 1 || markers < 1) throw Error("chain: needs at least 1 segment and 1 marker per segment");
  Builder b;
  b.body.name = "chain";
  for (int s = 0; s < segments; ++s) {
    b.Add("S" + std::to_string(s), s == 0 ? "" : "S" + std::to_string(s - 1), s == 0 ? V(0, 0, 2000) : V(0, 0, -300),
          Ball(-45, 45, -45, 45, -45, 45));
    for (int m = 0; m < markers; ++m) {
      const double phi = 2 * std::numbers::pi * (m + 0.3 * (m % 2)) / markers;
      const double along = -300 * (0.2 + 0.6 * m / std::max(1, markers - 1));
      b.Mark("S" + std::to_string(s) + "M" + std::to_string(m), "S" + std::to_string(s),
             V(60 * std::cos(phi), 60 * std::sin(phi), along));
    }
  }
  b.body.head = 0;
  return b.body;
}

V VectorFromJson(const nlohmann::json& j, const std::string& what) {
  if (!j.is_array() || j.size() != 3) throw Error(what + ": expected an array of 3 numbers");
  return V(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
}

}  // namespace

int Body::FindSegment(const std::string& n) const {
  for (std::size_t i = 0; i < segments.size(); ++i) {
    if (segments[i].name == n) return static_cast<int>(i);
  }
  return -1;
}

void Body::Validate() const {
  if (segments.empty()) throw Error("body '" + name + "': no segments");
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const Segment& s = segments[i];
    if (s.parent >= static_cast<int>(i)) throw Error("body '" + name + "': segment '" + s.name + "' comes before its parent");
    if (i > 0 && s.parent < 0) throw Error("body '" + name + "': segment '" + s.name + "' has no parent (one root only)");
    for (int a = 0; a < s.joint.NumAngles(); ++a) {
      if (!(s.joint.limits_deg[a][0] <= 0 && s.joint.limits_deg[a][1] >= 0)) {
        throw Error("body '" + name + "': the limits of joint '" + s.name + "' exclude the rest pose (0)");
      }
    }
  }
  if (segments[0].parent != -1) throw Error("body '" + name + "': the first segment must be the root");
  for (const auto& m : markers) {
    if (m.segment < 0 || m.segment >= static_cast<int>(segments.size())) {
      throw Error("body '" + name + "': marker '" + m.name + "' is on an unknown segment");
    }
  }
  if (head < 0 || head >= static_cast<int>(segments.size())) throw Error("body '" + name + "': unknown head segment");
}

std::vector<std::string> BuiltinBodyNames() { return {"human", "human-dense", "dog", "chain"}; }

Body BuiltinBody(const std::string& name, int chain_segments, int chain_markers) {
  Body b;
  if (name == "human") {
    b = Human(false);
  } else if (name == "human-dense") {
    b = Human(true);
  } else if (name == "dog") {
    b = Dog();
  } else if (name == "chain") {
    b = Chain(chain_segments, chain_markers);
  } else {
    throw Error("unknown body '" + name + "' (built-in: human, human-dense, dog, chain, or a JSON file)");
  }
  b.Validate();
  return b;
}

nlohmann::json BodyToJson(const Body& b) {
  nlohmann::json segs = nlohmann::json::array(), marks = nlohmann::json::array();
  for (const auto& s : b.segments) {
    nlohmann::json joint;
    joint["type"] = s.joint.type == JointType::kBall ? "ball" : s.joint.type == JointType::kHinge ? "hinge" : "fixed";
    if (s.joint.type == JointType::kHinge) {
      joint["axis"] = {s.joint.axis.x(), s.joint.axis.y(), s.joint.axis.z()};
      joint["limits_deg"] = {s.joint.limits_deg[0][0], s.joint.limits_deg[0][1]};
    } else if (s.joint.type == JointType::kBall) {
      joint["limits_deg"] = nlohmann::json::array();
      for (int a = 0; a < 3; ++a) joint["limits_deg"].push_back({s.joint.limits_deg[a][0], s.joint.limits_deg[a][1]});
    }
    segs.push_back({{"name", s.name},
                    {"parent", s.parent < 0 ? nlohmann::json(nullptr) : nlohmann::json(b.segments[s.parent].name)},
                    {"joint_in_parent_mm", {s.joint_in_parent_mm.x(), s.joint_in_parent_mm.y(), s.joint_in_parent_mm.z()}},
                    {"joint", joint},
                    {"sta", s.sta},
                    {"chest", s.chest}});
  }
  for (const auto& m : b.markers) {
    marks.push_back({{"name", m.name},
                     {"segment", b.segments[m.segment].name},
                     {"offset_in_segment_mm", {m.offset_in_segment_mm.x(), m.offset_in_segment_mm.y(), m.offset_in_segment_mm.z()}}});
  }
  return {{"name", b.name}, {"head", b.segments[b.head].name}, {"segments", segs}, {"markers", marks}};
}

Body BodyFromJson(const nlohmann::json& j, const std::string& source) {
  try {
    Body b;
    b.name = j.value("name", "body");
    for (const auto& s : j.at("segments")) {
      Segment seg;
      seg.name = s.at("name").get<std::string>();
      if (!s.contains("parent") || s.at("parent").is_null()) {
        seg.parent = -1;
      } else {
        seg.parent = b.FindSegment(s.at("parent").get<std::string>());
        if (seg.parent < 0) throw Error(source + ": segment '" + seg.name + "' has an unknown (or later) parent");
      }
      seg.joint_in_parent_mm = VectorFromJson(s.at("joint_in_parent_mm"), source + ": " + seg.name + ".joint_in_parent_mm");
      const auto& jt = s.at("joint");
      const std::string type = jt.at("type").get<std::string>();
      if (type == "ball") {
        seg.joint.type = JointType::kBall;
        const auto& l = jt.at("limits_deg");
        for (int a = 0; a < 3; ++a) seg.joint.limits_deg[a] = {l.at(a).at(0).get<double>(), l.at(a).at(1).get<double>()};
      } else if (type == "hinge") {
        seg.joint.type = JointType::kHinge;
        seg.joint.axis = VectorFromJson(jt.at("axis"), source + ": " + seg.name + ".axis").normalized();
        seg.joint.limits_deg[0] = {jt.at("limits_deg").at(0).get<double>(), jt.at("limits_deg").at(1).get<double>()};
      } else if (type == "fixed") {
        seg.joint.type = JointType::kFixed;
      } else {
        throw Error(source + ": segment '" + seg.name + "' has an unknown joint type '" + type + "'");
      }
      seg.sta = s.value("sta", false);
      seg.chest = s.value("chest", false);
      b.segments.push_back(seg);
    }
    for (const auto& m : j.at("markers")) {
      Marker mk;
      mk.name = m.at("name").get<std::string>();
      mk.segment = b.FindSegment(m.at("segment").get<std::string>());
      if (mk.segment < 0) throw Error(source + ": marker '" + mk.name + "' is on an unknown segment");
      mk.offset_in_segment_mm = VectorFromJson(m.at("offset_in_segment_mm"), source + ": " + mk.name);
      b.markers.push_back(mk);
    }
    b.head = j.contains("head") ? b.FindSegment(j.at("head").get<std::string>()) : 0;
    b.Validate();
    return b;
  } catch (const nlohmann::json::exception& e) {
    throw Error(source + ": malformed body: " + e.what());
  }
}

Body ParseBodyJson(std::string_view text, const std::string& source) {
  return BodyFromJson(internal::ParseJsonText(text, source), source);
}

Body LoadBody(const std::string& name_or_path) {
  for (const auto& n : BuiltinBodyNames()) {
    if (n == name_or_path) return BuiltinBody(n);
  }
  std::error_code ec;
  if (!std::filesystem::exists(name_or_path, ec)) {
    throw Error("unknown body '" + name_or_path + "' (built-in: human, human-dense, dog, chain, or a JSON file)");
  }
  const MappedFile file(name_or_path);
  return ParseBodyJson(file.text(), name_or_path);
}

Body PerturbBody(const Body& body, const AnthropometryOptions& o, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Body b = body;
  std::vector<double> scale(b.segments.size(), 1.0);
  for (std::size_t s = 0; s < b.segments.size(); ++s) {
    scale[s] = 1.0 + o.length_variation * u(rng);
    if (b.segments[s].parent >= 0) b.segments[s].joint_in_parent_mm *= scale[b.segments[s].parent];
  }
  for (auto& m : b.markers) {
    V d;
    do {
      d = V(u(rng), u(rng), u(rng));
    } while (d.norm() > 1.0);
    m.offset_in_segment_mm = m.offset_in_segment_mm * scale[m.segment] + o.offset_variation_mm * d;
  }
  return b;
}

}  // namespace fbm::synth
