// Unit: the crater measurement of docs/model.md 6 on synthetic surfaces. The same axisymmetric crater
// sampled as 3d columns and as rz rings gives the same rim; a quarter of the 3d target gives the
// full target's profile; loose grains resting here and there on the ejecta blanket (one in a
// few dozen columns of a bin, from just outside the crest) do not move the rim, as they did when
// a 3d bin's surface was the highest of its columns. The apparent crater (radius and volume
// below the pre-impact level) of columns and of rings is that of the surface sampled.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "measure/crater_history.hpp"
#include "measure/crater_profile.hpp"

using namespace crater;

namespace {
constexpr double kH = 0.0025, kR = 0.08;

/// Bowl of depth 2 cm and radius 3 cm with a 0.5 cm rim ridge at 3.6 cm.
double surface(double r) {
  const double bowl = r < 0.03 ? -0.02 * (1.0 - (r / 0.03) * (r / 0.03)) : 0.0;
  return bowl + 0.005 * std::exp(-std::pow((r - 0.036) / 0.006, 2));
}

/// A column of particles spaced h from below the surface up to its top.
void addColumn(Particles& P, double x, double y, double top) {
  for (int k = 0; k < 12; ++k) P.add(Vec3(x, y, top - k * kH), Vec3::Zero(), 1600.0, 1.0, 0, false, kTarget);
}

enum class Sampling { Full3d, Quarter3d, Rings };

Particles target(Sampling s, bool flat, bool loose_grains) {
  Particles P;
  const int n = int(kR / kH);
  if (s == Sampling::Rings) {
    for (int i = 0; i < n; ++i) addColumn(P, (i + 0.5) * kH, 0.0, flat ? 0.0 : surface((i + 0.5) * kH));
    return P;
  }
  const int i0 = s == Sampling::Quarter3d ? 0 : -n;
  for (int i = i0; i < n; ++i)
    for (int j = i0; j < n; ++j) {
      const double x = (i + 0.5) * kH, y = (j + 0.5) * kH, r = std::hypot(x, y);
      if (r > kR) continue;
      const double top = flat ? 0.0 : surface(r);
      addColumn(P, x, y, top);
      // About one column in 23 beyond the rim carries a grain resting on its top (no gap: it is
      // grounded, not in flight); chosen by the column's mirror-folded indices, so every quadrant
      // has the same grains.
      const int fi = i < 0 ? -i - 1 : i, fj = j < 0 ? -j - 1 : j;
      if (loose_grains && r > 0.038 && r < 0.07 && (7 * fi + 13 * fj) % 23 == 0)
        P.add(Vec3(x, y, top + kH), Vec3::Zero(), 1600.0, 1.0, 0, false, kTarget);
    }
  return P;
}

ProfileOptions options(bool rings) {
  ProfileOptions o;
  o.bin = kH;
  o.r_max = kR;
  o.min_neighbours = 1;
  o.max_gap = 2.0 * kH;
  o.rings = rings;
  return o;
}

CraterMetrics measure(Sampling s, bool loose_grains, SurfaceProfile* profile = nullptr) {
  const bool rings = s == Sampling::Rings;
  const Particles flat = target(s, true, false), crater = target(s, false, loose_grains);
  const std::vector<int> nb_flat(flat.size(), 100), nb(crater.size(), 100);
  const SurfaceProfile fin = surfaceProfile(crater, nb, options(rings));
  if (profile) *profile = fin;
  return measureCrater(surfaceProfile(flat, nb_flat, options(rings)), fin);
}
}  // namespace

TEST(CraterProfile, ColumnsAndRingsOfTheSameCraterGiveTheSameRim) {
  const CraterMetrics full = measure(Sampling::Full3d, false), rings = measure(Sampling::Rings, false);
  std::printf("R_rim 3d %.5g m, rz %.5g m; d_c 3d %.5g m, rz %.5g m\n", full.rim_radius, rings.rim_radius,
              full.depth, rings.depth);
  ASSERT_TRUE(full.found && rings.found);
  EXPECT_NEAR(rings.rim_radius, 0.036, 0.5 * kH);  // the ridge's crest
  EXPECT_NEAR(full.rim_radius, rings.rim_radius, 0.5 * kH);
  EXPECT_NEAR(full.depth, rings.depth, 0.5 * kH);
}

TEST(CraterProfile, QuarterTargetGivesTheFullTargetsProfile) {
  SurfaceProfile full, quarter;
  measure(Sampling::Full3d, true, &full);
  measure(Sampling::Quarter3d, true, &quarter);
  ASSERT_EQ(full.z.size(), quarter.z.size());
  for (size_t b = 0; b < full.z.size(); ++b) {
    if (std::isnan(full.z[b])) { EXPECT_TRUE(std::isnan(quarter.z[b])) << "bin " << b; continue; }
    EXPECT_EQ(full.z[b], quarter.z[b]) << "bin " << b;
  }
}

TEST(CraterProfile, LooseGrainsOnTheBlanketDoNotMoveTheRim) {
  const CraterMetrics clean = measure(Sampling::Full3d, false), grains = measure(Sampling::Full3d, true);
  std::printf("R_rim without grains %.5g m, with grains %.5g m\n", clean.rim_radius, grains.rim_radius);
  ASSERT_TRUE(grains.found);
  EXPECT_EQ(grains.rim_radius, clean.rim_radius);
  EXPECT_EQ(grains.rim_height, clean.rim_height);
}

TEST(CraterProfile, AFlatTargetsSettlingBumpIsNoRim) {
  // An unstruck target settles into nanometre bumps; the highest of them is not a crater rim.
  // A rim of 1 mm (0.4 h) is.
  for (const double bump : {6e-9, 1e-3}) {
    Particles flat, bumped;
    const int n = int(kR / kH);
    for (int i = 0; i < n; ++i) {
      const double r = (i + 0.5) * kH;
      addColumn(flat, r, 0.0, 0.0);
      addColumn(bumped, r, 0.0, i == 10 ? bump : 0.0);
    }
    const std::vector<int> nb(flat.size(), 100);
    const CraterMetrics m = measureCrater(surfaceProfile(flat, nb, options(true)), surfaceProfile(bumped, nb, options(true)));
    EXPECT_EQ(m.found, bump > 1e-6) << "bump " << bump;
    // The crest is read off the parabola through the window, which a one-bin bump only lifts.
    EXPECT_GT(m.rim_height, 0.0);
    EXPECT_LE(m.rim_height, bump);
  }
}

namespace {
/// The apparent crater of surface(): the radius where it first rises to 0, and the volume below 0
/// inside it, by bisection and a fine midpoint rule.
void exactApparentCrater(double& radius, double& volume) {
  double lo = 0.0, hi = 0.036;
  for (int k = 0; k < 200; ++k) (surface(0.5 * (lo + hi)) < 0 ? lo : hi) = 0.5 * (lo + hi);
  radius = lo;
  volume = 0.0;
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    const double r = (k + 0.5) * radius / n;
    volume -= 2.0 * M_PI * r * surface(r) * radius / n;
  }
}
}  // namespace

TEST(CraterProfile, ApparentCraterOfColumnsAndRingsMatchesTheSurface) {
  double R0 = 0.0, V0 = 0.0;
  exactApparentCrater(R0, V0);
  const CraterMetrics full = measure(Sampling::Full3d, false), rings = measure(Sampling::Rings, false);
  std::printf("apparent radius exact %.5g m, 3d %.5g m, rz %.5g m; volume exact %.5g m^3, 3d %.5g, rz %.5g\n", R0,
              full.apparent_radius, rings.apparent_radius, V0, full.apparent_volume, rings.apparent_volume);
  ASSERT_TRUE(full.apparent_found && rings.apparent_found);
  // The level crossing interpolated between bin centres: well inside a bin of the surface's.
  EXPECT_NEAR(rings.apparent_radius, R0, 0.1 * kH);
  EXPECT_NEAR(full.apparent_radius, R0, 0.1 * kH);
  // Rings: a midpoint rule over h-wide bins (here 12 across the cavity) up to the last bin
  // centre below the level; measured -0.1%. Columns: a bin's median column lies further out
  // than the bin centre (the columns of a bin grow in number with r), where this bowl is
  // shallower; most in the central bins, whose columns sit at 0.7-1.6 h against centres at
  // 0.5-1.5 h. Measured -2.0%.
  EXPECT_NEAR(rings.apparent_volume, V0, 0.01 * V0);
  EXPECT_NEAR(full.apparent_volume, V0, 0.03 * V0);
  EXPECT_LT(full.apparent_volume, V0);  // the bias has that sign
  // A flat target has no cavity, a nanometre dip at its centre none either.
  Particles flat, dipped;
  const int n = int(kR / kH);
  for (int i = 0; i < n; ++i) {
    addColumn(flat, (i + 0.5) * kH, 0.0, 0.0);
    addColumn(dipped, (i + 0.5) * kH, 0.0, i == 0 ? -6e-9 : 0.0);
  }
  const std::vector<int> nb(flat.size(), 100);
  EXPECT_FALSE(measureCrater(surfaceProfile(flat, nb, options(true)), surfaceProfile(flat, nb, options(true))).apparent_found);
  EXPECT_FALSE(measureCrater(surfaceProfile(flat, nb, options(true)), surfaceProfile(dipped, nb, options(true))).apparent_found);
}

TEST(CraterProfile, AJetStandingInADeepBowlIsNoRim) {
  // A bowl 3 cm deep and 5 cm across the rim's foot, a 0.8 cm rim at 6 cm, and the central jet: a
  // column one to three bins wide standing 3 cm above the level near the axis, taller than wide
  // and with cliffs on both sides (the 1000 m/s quartz run in rz ends with one two bins wide).
  // Neither R_rim, d_c nor the apparent crater may see it: the same as without the jet.
  auto deep = [](double r) {
    const double bowl = r < 0.05 ? -0.03 * (1.0 - (r / 0.05) * (r / 0.05)) : 0.0;
    return bowl + 0.008 * std::exp(-std::pow((r - 0.06) / 0.008, 2));
  };
  const int n = int(kR / kH);
  Particles flat;
  for (int i = 0; i < n; ++i) addColumn(flat, (i + 0.5) * kH, 0.0, 0.0);
  const std::vector<int> nb(flat.size(), 100);
  const SurfaceProfile level = surfaceProfile(flat, nb, options(true));
  auto crater = [&](int jet_first, int jet_last) {
    Particles P;
    for (int i = 0; i < n; ++i) {
      const bool jet = i >= jet_first && i <= jet_last;
      addColumn(P, (i + 0.5) * kH, 0.0, jet ? 0.03 : deep((i + 0.5) * kH));
    }
    return measureCrater(level, surfaceProfile(P, nb, options(true)));
  };
  const CraterMetrics clean = crater(-1, -1);
  ASSERT_TRUE(clean.found && clean.apparent_found);
  EXPECT_NEAR(clean.rim_radius, 0.06, 0.5 * kH);
  for (const auto& [first, last] : {std::pair{2, 2}, std::pair{2, 3}, std::pair{1, 3}, std::pair{0, 1}}) {
    const CraterMetrics m = crater(first, last);
    std::printf("jet in bins %d-%d: R_rim %.5g m, d_c %.5g m, apparent radius %.5g m\n", first, last, m.rim_radius,
                m.depth, m.apparent_radius);
    EXPECT_TRUE(m.found);
    EXPECT_EQ(m.rim_radius, clean.rim_radius) << "jet in bins " << first << "-" << last;
    EXPECT_EQ(m.rim_height, clean.rim_height);
    // A jet on the axis hides the floor's lowest bins: d_c is then read from the lowest bin seen,
    // here 0.45 mm (0.18 h) higher.
    EXPECT_NEAR(m.depth, clean.depth, first == 0 ? 0.25 * kH : 1e-12);
    EXPECT_NEAR(m.apparent_radius, clean.apparent_radius, 1e-12);
  }
}

namespace {
/// A profile of rings (one column per bin) whose tops are `top(r)`.
SurfaceProfile ringProfile(const std::function<double(double)>& top) {
  Particles P;
  const int n = int(kR / kH);
  for (int i = 0; i < n; ++i) addColumn(P, (i + 0.5) * kH, 0.0, top((i + 0.5) * kH));
  return surfaceProfile(P, std::vector<int>(P.size(), 100), options(true));
}
SurfaceProfile levelProfile() { return ringProfile([](double) { return 0.0; }); }
}  // namespace

TEST(CraterProfile, TheFittedCrestLiesBetweenBinsWithItsError) {
  // A ridge whose crest lies 0.3 bins off a bin centre: the parabola through the window finds it
  // within a tenth of a bin, and says it is located.
  const double crest = 0.0375 - 0.2 * kH;
  auto ridge = [&](double r) {
    const double bowl = r < 0.03 ? -0.02 * (1.0 - (r / 0.03) * (r / 0.03)) : 0.0;
    return bowl + 0.005 * std::exp(-std::pow((r - crest) / 0.008, 2));
  };
  const CraterMetrics m = measureCrater(levelProfile(), ringProfile(ridge));
  std::printf("crest %.5g m: fitted %.5g +- %.2g m (bin measure %.5g m), window %.3g m\n", crest, m.rim_radius,
              m.rim_radius_se, m.rim_radius_bin, m.fit_window);
  ASSERT_TRUE(m.found && m.rim_located);
  EXPECT_NEAR(m.rim_radius, crest, 0.1 * kH);
  EXPECT_GT(m.rim_radius_se, 0.0);
  EXPECT_LT(m.rim_radius_se, 0.2 * kH);
  EXPECT_NEAR(m.depth, 0.02 + 0.005, 0.1 * kH);  // the floor fitted too: bowl bottom to crest
}

TEST(CraterProfile, AQuantisedRimIsTrackedBetweenBins) {
  // A broad rim whose column tops are whole quarter spacings (a grain landing raises a column
  // by a step), its crest moved outward by a tenth of a bin at a time: the fitted crest follows
  // it within a quarter of a bin; the highest single bin stays put, then jumps by a bin.
  double worst = 0.0, worst_bin = 0.0;
  for (int k = 0; k <= 10; ++k) {
    const double centre = 0.042 + 0.1 * kH * k;
    auto rim = [&](double r) {
      const double bowl = r < 0.03 ? -0.02 * (1.0 - (r / 0.03) * (r / 0.03)) : 0.0;
      const double hump = 0.006 * std::exp(-std::pow((r - centre) / 0.008, 2));
      return bowl + std::round(hump / (0.25 * kH)) * 0.25 * kH;
    };
    const CraterMetrics m = measureCrater(levelProfile(), ringProfile(rim));
    ASSERT_TRUE(m.found);
    worst = std::max(worst, std::abs(m.rim_radius - centre));
    worst_bin = std::max(worst_bin, std::abs(m.rim_radius_bin - centre));
  }
  std::printf("largest distance from the crest: fitted %.3g bins, single bin %.3g bins\n", worst / kH, worst_bin / kH);
  EXPECT_LT(worst, 0.25 * kH);
}

TEST(CraterProfile, ACrestTooFlatToLocateSaysSo) {
  // A rim whose top is flat over 4 cm: no curvature to fit. The crest is not snapped to a bin:
  // it is reported as not located, its error the window's spread.
  auto plateau = [](double r) {
    if (r < 0.03) return -0.02 * (1.0 - (r / 0.03) * (r / 0.03));
    return r < 0.07 ? 0.004 : 0.0;
  };
  const CraterMetrics m = measureCrater(levelProfile(), ringProfile(plateau));
  std::printf("flat crest: R_rim %.4g m +- %.3g m, located %d\n", m.rim_radius, m.rim_radius_se, int(m.rim_located));
  ASSERT_TRUE(m.found);
  EXPECT_FALSE(m.rim_located);
  EXPECT_NEAR(m.rim_radius_se, m.fit_window / std::sqrt(3.0), 1e-12);
}

TEST(AutoEnd, StopsOneWindowAfterTheApparentCraterFormedWhateverCreepsAfter) {
  // The apparent volume grows to 6e-5 m^3 by check 20 and then creeps by 0.1% a check (3% in 30
  // checks, as the reference scene's wall subsides); the bed's kinetic energy falls below 5% by
  // check 15. The volume holds within 2% of check 20's from there: formed at check 30 (10 checks
  // later), stopped 10 checks after, at 40, however the crater creeps on.
  auto V_app = [](int k) { return k < 20 ? 6e-5 * std::pow(k / 20.0, 3) : 6e-5 * (1.0 + 0.001 * (k - 20)); };
  AutoEndRule rule;
  int stop = -1;
  for (int k = 0; k < 100 && stop < 0; ++k) {
    rule.check(0.003 * k, V_app(k), k < 15 ? 0.5 : 0.01);
    if (rule.stopped) stop = k;
  }
  EXPECT_EQ(stop, 40);
  EXPECT_DOUBLE_EQ(rule.formed_t, 0.003 * 30);
  EXPECT_EQ(rule.stable, AutoEndRule::kStableChecks);
  // A crater that fills in by 0.5% a check after check 20 (5% a window, as a glass bed at
  // porosity 0.3 does) formed all the same: at check 30, stopped at 40.
  AutoEndRule filling;
  int filled = -1;
  for (int k = 0; k < 100 && filled < 0; ++k) {
    const double V = k < 20 ? 6e-5 * std::pow(k / 20.0, 3) : 6e-5 * (1.0 - 0.005 * (k - 20));
    filling.check(0.003 * k, V, k < 15 ? 0.5 : 0.01);
    if (filling.stopped) filled = k;
  }
  EXPECT_EQ(filled, 40);
  // A crater that still grows by 0.3% a check (3% a window) never forms.
  AutoEndRule growing;
  for (int k = 0; k < 60; ++k) growing.check(0.003 * k, 6e-5 * (1.0 + 0.003 * k), 0.01);
  EXPECT_FALSE(growing.stopped);
  EXPECT_LT(growing.formed_t, 0.0);
  // A bed still moving (kinetic energy above 5%) holds it back: formed at the first quiet check.
  AutoEndRule shaking;
  for (int k = 0; k < 60 && !shaking.stopped; ++k) shaking.check(0.003 * k, 6e-5, k < 25 ? 0.06 : 0.01);
  EXPECT_DOUBLE_EQ(shaking.formed_t, 0.003 * 25);
  // No crater at all (an unstruck target) is no change: it forms after the window and stops one
  // window later. A crater that then opens restarts the window.
  AutoEndRule none;
  for (int k = 0; k < 21; ++k) none.check(0.003 * k, 0.0, 0.01);
  EXPECT_TRUE(none.stopped);
  AutoEndRule opens;
  for (int k = 0; k < 21; ++k) opens.check(0.003 * k, k < 8 ? 0.0 : 1e-6, 0.01);
  EXPECT_FALSE(opens.stopped);
}

TEST(CraterProfile, ALandedEjectaRidgeBeyondTheRimIsNoRim) {
  // A 0.35 cm rim at 3.7 cm whose outer flank falls only to a 0.25 cm blanket, and at 6 cm a
  // ridge of landed ejecta two bins wide standing 0.7 cm (rz rings that landed together): the
  // rim is the crest beside the cavity, not the ridge (kRimReach: within 1.6 apparent radii).
  auto surface_with_ridge = [](double r) {
    if (r < 0.03) return -0.02 * (1.0 - (r / 0.03) * (r / 0.03));
    double z = 0.0035 * std::exp(-std::pow((r - 0.037) / 0.006, 2));
    if (r > 0.041 && r < 0.058) z = std::max(z, 0.0025);  // the blanket beyond the rim
    if (std::abs(r - 0.06) < kH) z = 0.007;                // the ridge
    return z;
  };
  const CraterMetrics m = measureCrater(levelProfile(), ringProfile(surface_with_ridge));
  std::printf("R_rim %.4g m (single bin %.4g m), apparent radius %.4g m\n", m.rim_radius, m.rim_radius_bin, m.apparent_radius);
  ASSERT_TRUE(m.found && m.apparent_found);
  // Within a bin of the crest: the blanket's shoulder inside the window pulls the parabola's
  // vertex outward (measured +0.5 bin).
  EXPECT_NEAR(m.rim_radius, 0.037, kH);
  EXPECT_NEAR(m.rim_radius_bin, 0.06, kH);  // the first-maximum rule takes the ridge
}

TEST(CraterProfile, GrainsRestingBesideALowColumnDoNotThrowItsSurfaceAway) {
  // The interpolated free surface (support > 0) scans down from 2h above a column's top for where
  // the colour field falls to half its lattice value. Three low-density grains resting 1.8 h up on
  // the two neighbouring ring columns put the field above half already at the scan's start; the
  // interpolation then extrapolated from two values above half, and a check of the reference
  // quartz scene (seed 0, 96 ms) read this column's surface at -0.33 m, and the rest of the
  // crater was taken for a jet standing on it: the whole profile inside 7.8 cm went NaN.
  ProfileOptions o = options(true);
  o.support = 2.0;
  Particles P;
  const int n = int(kR / kH), low = 20;
  for (int i = 0; i < n; ++i) addColumn(P, (i + 0.5) * kH, 0.0, i == low ? -0.2 * kH : 0.0);
  for (const double x : {(low - 0.01) * kH, (low + 1.17) * kH, (low + 1.24) * kH})
    P.add(Vec3(x, 0.0, 1.8 * kH), Vec3::Zero(), 1600.0, 1.0, 0, false, kTarget);
  const SurfaceProfile s = surfaceProfile(P, std::vector<int>(P.size(), 100), o);
  for (int i = low - 3; i <= low + 3; ++i) {
    ASSERT_TRUE(std::isfinite(s.z[size_t(i)])) << "bin " << i;
    // On the grains' field, between the lattice's face and just above the grains.
    EXPECT_GT(s.z[size_t(i)], -kH) << "bin " << i;
    EXPECT_LT(s.z[size_t(i)], 2.5 * kH) << "bin " << i;
  }
  // The grains raise the low column's surface to about their height, not beyond it.
  EXPECT_GT(s.z[size_t(low)], 0.5 * kH);
}
