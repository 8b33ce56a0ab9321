#include "real_shots_scan.hpp"

#include <cmath>
#include <stdexcept>

namespace hvi {

std::vector<RealShot> real_shot_scan_variants(const RealShot& shot, const TransitionScanParams& params) {
  std::vector<RealShot> variants;
  // Wide bounds: a shot's grid is never clamped (the projectile's mesh follows its diameter).
  for (double d : transition_scan_diameters(params, shot.diameter_mm, 1e-3, 1e3)) {
    RealShot v = shot;
    // The grid's point at the shot's diameter, rounded to 1e-4 mm, is the shot itself: its run is
    // the one the plain validation makes, found in the store by the same key.
    v.diameter_mm = std::abs(d - shot.diameter_mm) < 5e-5 ? shot.diameter_mm : d;
    variants.push_back(v);
  }
  return variants;
}

std::vector<RealShotScan> score_real_shot_scans(const std::vector<RealShot>& shots,
                                                const std::vector<RealShotResult>& results,
                                                const TransitionScanParams& params) {
  std::vector<RealShotScan> scans;
  std::size_t next = 0;
  for (const RealShot& shot : shots) {
    RealShotScan scan;
    scan.shot = shot;
    std::vector<TransitionPoint> points;
    const std::size_t variants = real_shot_scan_variants(shot, params).size();
    if (results.size() - next < variants) throw std::logic_error("score_real_shot_scans: fewer results than variants");
    for (std::size_t k = 0; k < variants; ++k) {
      const RealShotResult& r = results[next++];
      scan.runs.push_back(r);
      if (r.has_outcome()) points.push_back({r.shot.diameter_mm, r.fails()});
    }
    scan.fit = fit_failure_transition(points);
    if (scan.fit.d50_mm) {
      const double p = failure_probability(scan.fit, shot.diameter_mm);
      if (std::isfinite(p)) scan.p_fail = p;
    } else if (scan.fit.runs > 0 && scan.fit.failures == 0) {
      scan.p_fail = 0.0;
    } else if (scan.fit.runs > 0 && scan.fit.failures == scan.fit.runs) {
      scan.p_fail = 1.0;
    }
    scans.push_back(std::move(scan));
  }
  return scans;
}

}  // namespace hvi
