#include "fbm/signal/artefact_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "fbm/core/error.h"
#include "fbm/core/internal/parallel.h"
#include "fbm/stats/quantile.h"

namespace fbm {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kMinPairFrames = 10;  // frames both markers of a pair need for its usual distance

struct Mate {
  int marker = 0;
  double median_mm = 0.0, spread_mm = 0.0;
};

struct Run {
  int first = 0, last = 0;
  bool used = false;
};

// One marker's mates, its deviation (mm) and z per frame (NaN where not judged), its runs.
struct Evidence {
  std::vector<Mate> mates;
  std::vector<float> deviation, z;
  std::vector<Run> runs;
  std::vector<Run> spikes;  // runs of the local test, at most spike_max_frames long
  std::vector<float> local_deviation, local_z;  // the local test per frame (NaN where not judged)
};

// One value from the k > 0 values of a marker's mates, so that one bad mate does not condemn
// it: the median of three or more, the smaller of two, the one of one. Sorts `values`.
double CombineMates(double* values, int k) {
  std::sort(values, values + k);
  if (k < 3) return values[0];
  return k % 2 ? values[k / 2] : 0.5 * (values[k / 2 - 1] + values[k / 2]);
}

// The local test for spikes: each mate distance against the line through the medians of the
// windows [t - 4S, t - S - 1] and [t + S + 1, t + 4S] (S = spike_max_frames), which follows slow
// changes (soft tissue, breathing) and leaves out a spike at t; its spread is the robust sd of
// those departures over the capture. Aggregated over mates as the global test; returns the runs.
std::vector<Run> LocalSpikes(const ArtefactCheckOptions& o, const Trajectories& t, int m, const std::vector<Mate>& mates,
                             std::vector<float>* local_deviation, std::vector<float>* local_z) {
  const int n = t.NumFrames(), s = o.spike_max_frames, w = 4 * o.spike_max_frames;
  std::vector<std::vector<float>> dev(mates.size(), std::vector<float>(static_cast<std::size_t>(n), std::numeric_limits<float>::quiet_NaN()));
  std::vector<double> dist(static_cast<std::size_t>(n)), window, spread_values;
  std::vector<double> spread(mates.size(), o.min_spread_mm);
  for (std::size_t k = 0; k < mates.size(); ++k) {
    const int j = mates[k].marker;
    for (int f = 0; f < n; ++f) {
      dist[static_cast<std::size_t>(f)] = t.IsValid(m, f) && t.IsValid(j, f) ? (t.Position(m, f) - t.Position(j, f)).norm() : kNaN;
    }
    auto side_median = [&](int from, int to) {
      window.clear();
      for (int f = std::max(0, from); f <= std::min(n - 1, to); ++f) {
        if (std::isfinite(dist[static_cast<std::size_t>(f)])) window.push_back(dist[static_cast<std::size_t>(f)]);
      }
      return window.size() * 2 >= static_cast<std::size_t>(w - s) ? Percentile(window, 50.0) : kNaN;  // half the window seen
    };
    spread_values.clear();
    for (int f = 0; f < n; ++f) {
      if (!std::isfinite(dist[static_cast<std::size_t>(f)])) continue;
      const double left = side_median(f - w, f - s - 1), right = side_median(f + s + 1, f + w);
      if (!std::isfinite(left) || !std::isfinite(right)) continue;
      // A spike departs from both sides, which agree; at a step (a jump's edge) they do not.
      const double d = std::abs(dist[static_cast<std::size_t>(f)] - 0.5 * (left + right));
      spread_values.push_back(d);
      dev[k][static_cast<std::size_t>(f)] = std::abs(left - right) > d ? 0.0f : static_cast<float>(d);
    }
    if (!spread_values.empty()) spread[k] = std::max(o.min_spread_mm, 1.4826 * Percentile(spread_values, 50.0));
  }
  std::vector<Run> runs;
  Run run{-1, -1};
  double devs[64], zs[64];
  local_deviation->assign(static_cast<std::size_t>(n), std::numeric_limits<float>::quiet_NaN());
  *local_z = *local_deviation;
  for (int f = 0; f < n; ++f) {
    int k = 0;
    for (std::size_t i = 0; i < mates.size() && k < 64; ++i) {
      const float d = dev[i][static_cast<std::size_t>(f)];
      if (!std::isfinite(d)) continue;
      devs[k] = d;
      zs[k] = d / spread[i];
      ++k;
    }
    if (k == 0) continue;
    const double dv = CombineMates(devs, k);
    const double z = CombineMates(zs, k);
    (*local_deviation)[static_cast<std::size_t>(f)] = static_cast<float>(dv);
    (*local_z)[static_cast<std::size_t>(f)] = static_cast<float>(z);
    if (!(z > o.z_limit && dv > o.min_deviation_mm)) continue;
    if (run.first >= 0 && f == run.last + 1) {
      run.last = f;
    } else {
      if (run.first >= 0) runs.push_back(run);
      run = {f, f};
    }
  }
  if (run.first >= 0) runs.push_back(run);
  runs.erase(std::remove_if(runs.begin(), runs.end(), [&](const Run& r) { return r.last - r.first + 1 > s; }), runs.end());
  return runs;
}

double Median(std::vector<double> v) { return v.empty() ? kNaN : Percentile(v, 50.0); }

// The mates of m among `group` whose distance to m varies least (at most max_mates).
std::vector<Mate> ChooseMates(const ArtefactCheckOptions& o, const Trajectories& t, int m, const std::vector<int>& group) {
  std::vector<Mate> mates;
  std::vector<double> d;
  for (int j : group) {
    if (j == m) continue;
    d.clear();
    for (int f = 0; f < t.NumFrames(); ++f) {
      if (t.IsValid(m, f) && t.IsValid(j, f)) d.push_back((t.Position(m, f) - t.Position(j, f)).norm());
    }
    if (static_cast<int>(d.size()) < kMinPairFrames) continue;
    const double median = Median(d);
    for (double& x : d) x = std::abs(x - median);
    mates.push_back({j, median, std::max(o.min_spread_mm, 1.4826 * Median(d))});
  }
  std::sort(mates.begin(), mates.end(), [](const Mate& a, const Mate& b) {
    return a.spread_mm != b.spread_mm ? a.spread_mm < b.spread_mm : a.marker < b.marker;
  });
  if (static_cast<int>(mates.size()) > o.max_mates) mates.resize(static_cast<std::size_t>(o.max_mates));
  return mates;
}

// How far position p at frame f is from the place `mates` expect (their distances), leaving out
// marker `skip`: the median over three or more mates seen, the smaller of two, the one of one.
// Returns the number of mates used (0: not judged).
int Judge(const Trajectories& t, const Eigen::Vector3d& p, int f, const std::vector<Mate>& mates, int skip, double* deviation_mm,
          double* z) {
  double dev[64], zz[64];
  int k = 0;
  for (const Mate& mate : mates) {
    if (mate.marker == skip || !t.IsValid(mate.marker, f) || k == 64) continue;
    dev[k] = std::abs((p - t.Position(mate.marker, f)).norm() - mate.median_mm);
    zz[k] = dev[k] / mate.spread_mm;
    ++k;
  }
  if (k == 0) return 0;
  *deviation_mm = CombineMates(dev, k);
  *z = CombineMates(zz, k);
  return k;
}

bool Off(const ArtefactCheckOptions& o, double deviation_mm, double z) { return z > o.z_limit && deviation_mm > o.min_deviation_mm; }

double Overlap(const Run& a, const Run& b) {
  const int inter = std::min(a.last, b.last) - std::max(a.first, b.first) + 1;
  const int uni = std::max(a.last, b.last) - std::min(a.first, b.first) + 1;
  return inter > 0 ? static_cast<double>(inter) / uni : 0.0;
}

// Whether the deviation steps at a boundary of the run: `outside` is the frame beyond it, `inside`
// the first (or last) frames within it. A marker missing just outside reappears (or vanishes)
// there: a step too. The capture's edge says nothing.
bool StepAt(const ArtefactCheckOptions& o, const Trajectories& t, const Evidence& e, int m, int outside, int inside_from,
            int inside_to, double median_mm) {
  if (outside < 0 || outside >= t.NumFrames()) return false;
  if (!t.IsValid(m, outside)) return true;
  const double before = e.deviation[static_cast<std::size_t>(outside)];
  if (!std::isfinite(before)) return true;
  double within = 0.0;
  for (int f = std::max(0, inside_from); f <= std::min(t.NumFrames() - 1, inside_to); ++f) {
    const double d = e.deviation[static_cast<std::size_t>(f)];
    if (std::isfinite(d)) within = std::max(within, d);
  }
  return within - before >= o.step_share * median_mm;
}

// The size of the second difference of marker m at frame f (0 where not seen on both sides).
double Acceleration(const Trajectories& t, int m, int f) {
  if (f < 1 || f + 1 >= t.NumFrames() || !t.IsValid(m, f - 1) || !t.IsValid(m, f) || !t.IsValid(m, f + 1)) return 0.0;
  return (t.Position(m, f + 1) - 2.0 * t.Position(m, f) + t.Position(m, f - 1)).norm();
}

std::string Fmt(const char* format, double a, double b = 0.0, double c = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, a, b, c);
  return buf;
}

}  // namespace

bool ArtefactCheckOptions::IsValid(std::string* error) const {
  if (!(z_limit > 0.0) || !(min_deviation_mm >= 0.0) || !(min_spread_mm > 0.0)) {
    *error = "check: z_limit and min_spread_mm must be > 0, min_deviation_mm >= 0";
    return false;
  }
  if (max_mates < 1 || max_mates > 64 || merge_frames < 0 || spike_max_frames < 1 || step_frames < 1) {
    *error = "check: max_mates in [1, 64], merge_frames >= 0, spike_max_frames and step_frames >= 1";
    return false;
  }
  if (!(swap_share > 0.0 && swap_share <= 1.0) || !(step_share > 0.0)) {
    *error = "check: swap_share in (0, 1], step_share > 0";
    return false;
  }
  return true;
}

nlohmann::json ArtefactCheckOptions::ToJson() const {
  return {{"z_limit", z_limit},         {"min_deviation_mm", min_deviation_mm}, {"min_spread_mm", min_spread_mm},
          {"max_mates", max_mates},     {"merge_frames", merge_frames},         {"spike_max_frames", spike_max_frames},
          {"swap_share", swap_share},   {"step_frames", step_frames},           {"step_share", step_share}};
}

const char* ArtefactKindName(ArtefactKind kind) {
  switch (kind) {
    case ArtefactKind::kSwap: return "swap";
    case ArtefactKind::kJump: return "jump";
    case ArtefactKind::kSlide: return "slide";
    case ArtefactKind::kSpike: return "spike";
  }
  return "?";
}

ArtefactCheckResult CheckArtefacts(const ArtefactCheckOptions& options, const Trajectories& points, const FbmModel& model) {
  std::string error;
  if (!options.IsValid(&error)) throw Error(error);
  if (static_cast<int>(model.markers.size()) != points.NumMarkers()) {
    throw Error("check: the model has " + std::to_string(model.markers.size()) + " markers, the capture " +
                std::to_string(points.NumMarkers()));
  }
  const int num_markers = points.NumMarkers(), num_frames = points.NumFrames();
  std::vector<int> group_of(static_cast<std::size_t>(num_markers), -1);
  for (std::size_t g = 0; g < model.groups.size(); ++g) {
    for (int m : model.groups[g].markers) {
      if (m < 0 || m >= num_markers) throw Error("check: the model names marker " + std::to_string(m) + " of " + std::to_string(num_markers));
      group_of[static_cast<std::size_t>(m)] = static_cast<int>(g);
    }
  }

  // Evidence per marker.
  std::vector<Evidence> ev(static_cast<std::size_t>(num_markers));
  internal::ParallelFor(static_cast<std::size_t>(num_markers), [&](std::size_t begin, std::size_t end) {
    for (std::size_t mi = begin; mi < end; ++mi) {
      const int m = static_cast<int>(mi);
      Evidence& e = ev[mi];
      if (group_of[mi] < 0) continue;
      e.mates = ChooseMates(options, points, m, model.groups[static_cast<std::size_t>(group_of[mi])].markers);
      e.deviation.assign(static_cast<std::size_t>(num_frames), std::numeric_limits<float>::quiet_NaN());
      e.z = e.deviation;
      if (e.mates.empty()) continue;
      Run run{-1, -1};
      for (int f = 0; f < num_frames; ++f) {
        if (!points.IsValid(m, f)) continue;
        double dev = 0.0, z = 0.0;
        if (Judge(points, points.Position(m, f), f, e.mates, -1, &dev, &z) == 0) continue;
        e.deviation[static_cast<std::size_t>(f)] = static_cast<float>(dev);
        e.z[static_cast<std::size_t>(f)] = static_cast<float>(z);
        // Hysteresis: a run goes on while the marker stays beyond half the limits.
        const bool open = run.first >= 0 && f - run.last - 1 <= options.merge_frames;
        if (open ? !Off(options, 2.0 * dev, 2.0 * z) : !Off(options, dev, z)) continue;
        if (open) {
          run.last = f;
        } else {
          if (run.first >= 0) e.runs.push_back(run);
          run = {f, f};
        }
      }
      if (run.first >= 0) e.runs.push_back(run);
      e.spikes = LocalSpikes(options, points, m, e.mates, &e.local_deviation, &e.local_z);
    }
  });

  ArtefactCheckResult result;
  for (int m = 0; m < num_markers; ++m) {
    const Evidence& e = ev[static_cast<std::size_t>(m)];
    if (e.mates.empty()) {  // alone in its group, unassigned, or never seen with a mate
      result.unchecked.push_back(m);
      continue;
    }
    ++result.checked_markers;
  }

  // A finding from a run of markers[0]: its statistics from `deviation` and `z` (the global or
  // the local test's), over the frames beyond the limits when `off_only`.
  auto make = [&](ArtefactKind kind, std::vector<int> markers, const Run& run, const std::vector<float>& deviation,
                  const std::vector<float>& z, bool off_only) {
    const int m = markers[0];
    ArtefactFinding f;
    f.kind = kind;
    f.markers = std::move(markers);
    f.group = group_of[static_cast<std::size_t>(m)];
    f.first_frame = run.first;
    f.last_frame = run.last;
    f.mates = static_cast<int>(ev[static_cast<std::size_t>(m)].mates.size());
    std::vector<double> dev;
    for (int t = run.first; t <= run.last; ++t) {
      const float d = deviation[static_cast<std::size_t>(t)], zt = z[static_cast<std::size_t>(t)];
      if (!std::isfinite(d) || (off_only && !Off(options, d, zt))) continue;
      dev.push_back(d);
      f.max_deviation_mm = std::max(f.max_deviation_mm, static_cast<double>(d));
      f.max_z = std::max(f.max_z, static_cast<double>(zt));
    }
    f.median_deviation_mm = Median(dev);
    return f;
  };
  auto make_global = [&](ArtefactKind kind, std::vector<int> markers, const Run& run) {
    const Evidence& e = ev[static_cast<std::size_t>(markers[0])];
    return make(kind, std::move(markers), run, e.deviation, e.z, true);
  };
  auto run_median = [&](int m, const Run& run) {
    std::vector<double> dev;
    const Evidence& e = ev[static_cast<std::size_t>(m)];
    for (int t = run.first; t <= run.last; ++t) {
      const float d = e.deviation[static_cast<std::size_t>(t)];
      if (std::isfinite(d) && Off(options, d, e.z[static_cast<std::size_t>(t)])) dev.push_back(d);
    }
    return Median(dev);
  };

  // The mate of a marker of a pair sees the same deviation: its runs over a finding of the marker
  // are that finding's.
  auto consume_pair_mate = [&](int m, const Run& span) {
    const Evidence& e = ev[static_cast<std::size_t>(m)];
    if (e.mates.size() != 1) return;
    for (Run& r : ev[static_cast<std::size_t>(e.mates[0].marker)].runs) {
      if (r.last >= span.first && r.first <= span.last) r.used = true;
    }
  };

  // Swaps: two overlapping runs whose markers each fit the other's place.
  for (int m = 0; m < num_markers; ++m) {
    for (Run& rm : ev[static_cast<std::size_t>(m)].runs) {
      if (rm.used) continue;
      for (int n = m + 1; n < num_markers && !rm.used; ++n) {
        for (Run& rn : ev[static_cast<std::size_t>(n)].runs) {
          if (rn.used || Overlap(rm, rn) < 0.5) continue;
          int judged = 0, fits = 0;
          const int from = std::max(rm.first, rn.first), to = std::min(rm.last, rn.last);
          for (int t = from; t <= to; ++t) {
            if (!points.IsValid(m, t) || !points.IsValid(n, t)) continue;
            double dm = 0.0, zm = 0.0, dn = 0.0, zn = 0.0;
            if (Judge(points, points.Position(m, t), t, ev[static_cast<std::size_t>(n)].mates, m, &dm, &zm) == 0 ||
                Judge(points, points.Position(n, t), t, ev[static_cast<std::size_t>(m)].mates, n, &dn, &zn) == 0) {
              continue;
            }
            ++judged;
            fits += !Off(options, dm, zm) && !Off(options, dn, zn);
          }
          if (judged == 0 || fits < options.swap_share * judged) continue;
          Run both{std::min(rm.first, rn.first), std::max(rm.last, rn.last)};
          ArtefactFinding f = make_global(ArtefactKind::kSwap, {m, n}, both);
          f.evidence = "each fits the other's place in " + std::to_string(fits) + " of " + std::to_string(judged) +
                       " frames; off its own group by up to " + Fmt("%.1f mm (%.0f robust sd)", f.max_deviation_mm, f.max_z);
          result.findings.push_back(std::move(f));
          rm.used = rn.used = true;
          consume_pair_mate(m, both);
          consume_pair_mate(n, both);
          break;
        }
      }
    }
  }

  // A swap with a marker that has no mate (it cannot be judged itself): during m's run that
  // marker sits where m belongs, and before the run it does not.
  auto share_fitting = [&](int m, int n, int from, int to) {
    int judged = 0, fits = 0;
    for (int t = std::max(0, from); t <= std::min(num_frames - 1, to); ++t) {
      if (!points.IsValid(n, t)) continue;
      double d = 0.0, z = 0.0;
      if (Judge(points, points.Position(n, t), t, ev[static_cast<std::size_t>(m)].mates, n, &d, &z) == 0) continue;
      ++judged;
      fits += !Off(options, d, z);
    }
    return std::pair<int, int>(fits, judged);
  };
  for (int m = 0; m < num_markers; ++m) {
    // m's place must be a point (three mates or more), and the run more than a spike.
    if (ev[static_cast<std::size_t>(m)].mates.size() < 3) continue;
    for (Run& rm : ev[static_cast<std::size_t>(m)].runs) {
      if (rm.used || rm.last - rm.first + 1 <= options.spike_max_frames) continue;
      for (int n = 0; n < num_markers; ++n) {
        if (n == m || !ev[static_cast<std::size_t>(n)].mates.empty()) continue;
        const auto [fits, judged] = share_fitting(m, n, rm.first, rm.last);
        if (judged == 0 || fits < options.swap_share * judged) continue;
        const int length = rm.last - rm.first + 1;
        const auto [fits_before, judged_before] = share_fitting(m, n, rm.first - 2 * length - 10, rm.first - 1);
        const auto [fits_after, judged_after] = share_fitting(m, n, rm.last + 1, rm.last + 2 * length + 10);
        if (judged_before + judged_after == 0 || fits_before + fits_after >= options.swap_share * (judged_before + judged_after)) continue;
        ArtefactFinding f = make_global(ArtefactKind::kSwap, {m, n}, rm);
        f.evidence = model.markers[static_cast<std::size_t>(n)] + " (no group mate) sits in " + model.markers[static_cast<std::size_t>(m)] +
                     "'s place in " + std::to_string(fits) + " of " + std::to_string(judged) + " frames and not around them; " +
                     model.markers[static_cast<std::size_t>(m)] + " off its group by up to " +
                     Fmt("%.1f mm (%.0f robust sd)", f.max_deviation_mm, f.max_z);
        result.findings.push_back(std::move(f));
        rm.used = true;
        break;
      }
    }
  }

  // The rest, one run at a time; the two markers of a pair together.
  for (int m = 0; m < num_markers; ++m) {
    Evidence& e = ev[static_cast<std::size_t>(m)];
    for (Run& run : e.runs) {
      if (run.used) continue;
      run.used = true;
      std::vector<int> markers = {m};
      Run span = run;
      if (e.mates.size() == 1) {
        const int j = e.mates[0].marker;
        for (Run& rj : ev[static_cast<std::size_t>(j)].runs) {
          if (rj.used || Overlap(run, rj) < 0.5) continue;
          rj.used = true;
          span = {std::min(run.first, rj.first), std::max(run.last, rj.last)};
          // The one whose path kinks more where the run starts first.
          markers = Acceleration(points, j, span.first) > Acceleration(points, m, span.first) ? std::vector<int>{j, m}
                                                                                               : std::vector<int>{m, j};
          break;
        }
      }
      const int lead = markers[0];
      const int length = span.last - span.first + 1;
      ArtefactKind kind = ArtefactKind::kSpike;
      if (length > options.spike_max_frames) {
        const double median = run_median(lead, span);
        const Evidence& le = ev[static_cast<std::size_t>(lead)];
        const bool step = StepAt(options, points, le, lead, span.first - 1, span.first, span.first + options.step_frames - 1, median) ||
                          StepAt(options, points, le, lead, span.last + 1, span.last - options.step_frames + 1, span.last, median);
        kind = step ? ArtefactKind::kJump : ArtefactKind::kSlide;
      }
      ArtefactFinding f = make_global(kind, markers, span);
      f.evidence = "off its group by up to " + Fmt("%.1f mm (%.0f robust sd), median %.1f mm", f.max_deviation_mm, f.max_z,
                                                    f.median_deviation_mm) +
                   " over " + std::to_string(f.mates) + (f.mates == 1 ? " mate" : " mates");
      if (markers.size() == 2) f.evidence += " (a pair: either marker may be the one)";
      if (kind == ArtefactKind::kJump) f.evidence += "; steps at its start or end";
      if (kind == ArtefactKind::kSlide) f.evidence += "; no step: it drifts";
      result.findings.push_back(std::move(f));
    }
  }
  // Spikes of the local test where no finding names the marker already.
  auto named = [&](int m, const Run& r) {
    for (const ArtefactFinding& f : result.findings) {
      if (f.last_frame >= r.first && f.first_frame <= r.last && std::find(f.markers.begin(), f.markers.end(), m) != f.markers.end()) return true;
    }
    return false;
  };
  for (int m = 0; m < num_markers; ++m) {
    Evidence& e = ev[static_cast<std::size_t>(m)];
    for (Run& run : e.spikes) {
      if (run.used || named(m, run)) continue;
      run.used = true;
      std::vector<int> markers = {m};
      if (e.mates.size() == 1) {
        const int j = e.mates[0].marker;
        for (Run& rj : ev[static_cast<std::size_t>(j)].spikes) {
          if (rj.used || rj.last < run.first || rj.first > run.last) continue;
          rj.used = true;
          markers = Acceleration(points, j, run.first) > Acceleration(points, m, run.first) ? std::vector<int>{j, m} : std::vector<int>{m, j};
          break;
        }
      }
      const Evidence& le = ev[static_cast<std::size_t>(markers[0])];
      ArtefactFinding f = make(ArtefactKind::kSpike, markers, run, le.local_deviation, le.local_z, false);
      f.evidence = "leaves its mates' local course by up to " + Fmt("%.1f mm (%.0f robust sd of that course)", f.max_deviation_mm, f.max_z) +
                   " over " + std::to_string(f.mates) + (f.mates == 1 ? " mate (a pair: either marker may be the one)" : " mates") +
                   ", and returns";
      result.findings.push_back(std::move(f));
    }
  }

  for (const Evidence& e : ev) {
    for (std::size_t t = 0; t < e.deviation.size(); ++t) result.off_frames += std::isfinite(e.deviation[t]) && Off(options, e.deviation[t], e.z[t]);
  }
  std::sort(result.findings.begin(), result.findings.end(), [](const ArtefactFinding& a, const ArtefactFinding& b) {
    return a.first_frame != b.first_frame ? a.first_frame < b.first_frame : a.markers[0] < b.markers[0];
  });
  return result;
}

nlohmann::json ArtefactCheckToJson(const ArtefactCheckResult& result, const FbmModel& model, const ArtefactCheckOptions& options,
                                   int first_frame_number, double rate_hz) {
  auto label = [&](int m) { return model.markers[static_cast<std::size_t>(m)]; };
  auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
  nlohmann::json findings = nlohmann::json::array();
  nlohmann::json counts = {{"swap", 0}, {"jump", 0}, {"slide", 0}, {"spike", 0}};
  for (const ArtefactFinding& f : result.findings) {
    nlohmann::json labels = nlohmann::json::array();
    for (int m : f.markers) labels.push_back(label(m));
    counts[ArtefactKindName(f.kind)] = counts[ArtefactKindName(f.kind)].get<int>() + 1;
    findings.push_back({{"kind", ArtefactKindName(f.kind)},
                        {"markers", labels},
                        {"group", f.group},
                        {"first_frame", f.first_frame},
                        {"last_frame", f.last_frame},
                        {"first_frame_number", first_frame_number + f.first_frame},
                        {"last_frame_number", first_frame_number + f.last_frame},
                        {"start_s", rate_hz > 0.0 ? num(f.first_frame / rate_hz) : nlohmann::json(nullptr)},
                        {"duration_s", rate_hz > 0.0 ? num((f.last_frame - f.first_frame + 1) / rate_hz) : nlohmann::json(nullptr)},
                        {"max_deviation_mm", num(f.max_deviation_mm)},
                        {"median_deviation_mm", num(f.median_deviation_mm)},
                        {"max_z", num(f.max_z)},
                        {"mates", f.mates},
                        {"evidence", f.evidence}});
  }
  nlohmann::json unchecked = nlohmann::json::array();
  for (int m : result.unchecked) unchecked.push_back(label(m));
  return {{"schema", "fbm-check"},
          {"schema_version", 1},
          {"fbm_version", FBM_VERSION},
          {"source", {{"file", model.source.file}, {"frames", model.source.frames}, {"markers", model.source.markers}}},
          {"options", options.ToJson()},
          {"checked_markers", result.checked_markers},
          {"unchecked", unchecked},
          {"off_marker_frames", result.off_frames},
          {"counts", counts},
          {"findings", findings}};
}

}  // namespace fbm
