#pragma once
// Measurement artefacts of optical motion capture, each with physical parameters and defaults
// from the literature (all off at 0).
//
//  noise      white Gaussian noise of sigma `noise_mm` per coordinate (real systems report
//             0.1-2 mm; Chiari et al. 2005), optionally AR(1)-correlated in time with time
//             constant `noise_correlation_s`;
//  breathing  markers on the anterior side (offset x > 0) of segments marked `chest` move along
//             the segment's anterior axis by breathing_mm sin(2 pi f t + phi); posterior ones by
//             10 % of it (quiet breathing: a few mm at 0.2-0.3 Hz; De Groote et al. 1997);
//  STA        markers of segments marked `sta` move relative to the bone by
//             sta_mm_per_rad x (the proximal joint's rotation from rest, rad) along a fixed
//             random direction per marker, plus a low-frequency (0.5-2 Hz) wobble of
//             sta_wobble_mm (thigh STA of 10-20 mm; Leardini et al. 2005);
//  occlusion  per marker a two-state Markov chain with stationary occluded fraction
//             `occluded_fraction` and mean gap `mean_gap_frames`; `dropout_markers` markers are
//             lost for the whole capture;
//  swaps      `swaps` events in which two markers exchange labels for 0.2-1 s;
//  ghosts     `ghosts` extra markers (GHOST1, ...) seen for short stretches near the body.

#include <cstdint>
#include <string>

namespace fbm::synth {

struct ArtefactOptions {
  double noise_mm = 0.0;
  double noise_correlation_s = 0.0;  // 0: white
  double breathing_mm = 0.0;
  double breathing_hz = 0.25;  // 15 breaths per minute
  double sta_mm_per_rad = 0.0;
  double sta_wobble_mm = 0.0;
  double occluded_fraction = 0.0;  // [0, 0.9]
  double mean_gap_frames = 20.0;   // >= 1
  int dropout_markers = 0;
  int swaps = 0;
  int ghosts = 0;

  bool IsValid(std::string* error) const;
};

// The realistic artefacts of `fbm demo` and of the experiments' conditions: 0.5 mm noise, 5 mm
// breathing, 10 mm/rad soft-tissue artefact with 2 mm wobble, 2 % occlusion (gaps of 20 frames).
inline ArtefactOptions DemoArtefacts() {
  ArtefactOptions a;
  a.noise_mm = 0.5;
  a.breathing_mm = 5;
  a.sta_mm_per_rad = 10;
  a.sta_wobble_mm = 2;
  a.occluded_fraction = 0.02;
  return a;
}

}  // namespace fbm::synth
