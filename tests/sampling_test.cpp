// Where samples go (pixel strata, shutter times, the Phong lobe) and the closed forms of
// refraction (Snell, Fresnel). Pure functions: tested against exact properties, independent
// textbook formulas, and moments of their distributions. Statistical checks use fixed seeds
// and a tolerance of kSigmas standard errors of the estimator, computed from its known
// variance, so a correct implementation passes for (almost) any seed.

#include <adaptrace/render/dielectric.h>
#include <adaptrace/render/sampling.h>
#include <adaptrace/util/random.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace adaptrace {
namespace {

constexpr double kSigmas = 4;  // two-sided: a correct estimator fails with probability 6e-5
constexpr double kDegree = 3.14159265358979323846 / 180;

// ----------------------------------------------------------------------------------------
// Stratified pixel samples.

// The stratum sample j of n is confined to: StratifiedSample is affine in u, so u = (0, 0)
// and u = (1, 1) give its corners.
struct Cell {
  double x0, y0, x1, y1;
  double Area() const { return (x1 - x0) * (y1 - y0); }
};
Cell StratumOf(int j, int n) {
  const Vec2 lo = StratifiedSample(j, n, {0, 0}), hi = StratifiedSample(j, n, {1, 1});
  return {lo.x, lo.y, hi.x, hi.y};
}

class StratifiedStrata : public ::testing::TestWithParam<int> {};

// Unbiased for every n only if the n strata tile the unit square with area 1/n each:
// otherwise some of the pixel is never sampled, or sampled with the wrong weight.
TEST_P(StratifiedStrata, TileThePixelWithEqualAreas) {
  const int n = GetParam();
  std::vector<Cell> cells;
  double total = 0;
  for (int j = 0; j < n; ++j) {
    const Cell c = StratumOf(j, n);
    EXPECT_GE(c.x0, 0.0) << "j=" << j;
    EXPECT_GE(c.y0, 0.0) << "j=" << j;
    EXPECT_LE(c.x1, 1.0) << "j=" << j;
    EXPECT_LE(c.y1, 1.0) << "j=" << j;
    EXPECT_NEAR(c.Area(), 1.0 / n, 1e-6) << "stratum " << j << " of " << n;
    total += c.Area();
    cells.push_back(c);
  }
  EXPECT_NEAR(total, 1.0, 1e-5) << "strata of " << n << " samples do not cover the pixel";
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      const double w = std::min(cells[a].x1, cells[b].x1) - std::max(cells[a].x0, cells[b].x0);
      const double h = std::min(cells[a].y1, cells[b].y1) - std::max(cells[a].y0, cells[b].y0);
      EXPECT_FALSE(w > 1e-6 && h > 1e-6) << "strata " << a << " and " << b << " of " << n;
    }
}

// The same statistically: with random jitter, the samples of a pattern average to the
// pixel centre, and a test region (the corner [2/3, 1]^2, where an incomplete grid leaves a
// hole) gets its share of samples. Per stratum the indicator has variance <= 1/4, so the
// pattern mean over K patterns has standard error <= 1/(2 sqrt(n K)).
TEST_P(StratifiedStrata, JitteredPatternIsUnbiased) {
  const int n = GetParam();
  constexpr int kPatterns = 2000;
  const RandomStream random(1234 + n);
  double sum_x = 0, sum_y = 0, corner = 0;
  for (int p = 0; p < kPatterns; ++p)
    for (int j = 0; j < n; ++j) {
      const Vec2 s = StratifiedSample(j, n, random.Uniform2D(uint64_t(p) * n + j));
      ASSERT_GE(s.x, 0.0f);
      ASSERT_LE(s.x, 1.0f);
      ASSERT_GE(s.y, 0.0f);
      ASSERT_LE(s.y, 1.0f);
      sum_x += s.x, sum_y += s.y;
      corner += (s.x >= 2.0f / 3 && s.y >= 2.0f / 3) ? 1 : 0;
    }
  const double count = double(kPatterns) * n;
  const double error_bound = kSigmas * 0.5 / std::sqrt(count);
  EXPECT_NEAR(sum_x / count, 0.5, error_bound);
  EXPECT_NEAR(sum_y / count, 0.5, error_bound);
  EXPECT_NEAR(corner / count, 1.0 / 9, error_bound) << n << " samples";
}

INSTANTIATE_TEST_SUITE_P(Counts, StratifiedStrata,
                         ::testing::Values(1, 2, 3, 4, 5, 6, 8, 9, 12, 16, 32, 100, 128, 256));

TEST(StratifiedSample, SquareCountPutsOneSampleInEachCellOfTheGrid) {
  const RandomStream random(5);
  std::vector<int> hits(64, 0);
  for (int j = 0; j < 64; ++j) {
    const Vec2 s = StratifiedSample(j, 64, random.Uniform2D(j));
    ++hits[int(s.y * 8) * 8 + int(s.x * 8)];
  }
  for (int cell = 0; cell < 64; ++cell) EXPECT_EQ(hits[cell], 1) << "cell " << cell;
}

// ----------------------------------------------------------------------------------------
// Shutter times.

TEST(ShutterTimes, EvenTimesAreSliceMidpointsAndJitteredTimesStayInTheirSlice) {
  for (int n : {1, 2, 7, 64}) {
    double sum = 0;
    for (int j = 0; j < n; ++j) {
      EXPECT_FLOAT_EQ(EvenTime(j, n), (j + 0.5f) / n);
      sum += EvenTime(j, n);
      EXPECT_FLOAT_EQ(JitteredTime(j, n, 0.0f), float(j) / n);
      const float t = JitteredTime(j, n, 0.999f);
      EXPECT_GE(t, float(j) / n);
      EXPECT_LT(t, float(j + 1) / n);
    }
    EXPECT_NEAR(sum / n, 0.5, 1e-6);  // the midpoint rule is exact for a linear motion
  }
}

// ----------------------------------------------------------------------------------------
// The Phong lobe: density (n + 1) / (2 pi) cos^n(alpha) over the hemisphere around the
// axis, so cos(alpha) has density (n + 1) c^n on [0, 1]:
//   E[c^k] = (n + 1) / (n + 1 + k).

double PhongCosineMoment(double n, int k) { return (n + 1) / (n + 1 + k); }

class PhongLobe : public ::testing::TestWithParam<float> {};

TEST_P(PhongLobe, CosineMomentsAndAzimuthMatchTheCosPowerDensity) {
  const double n = GetParam();
  const Vec3 axis = Normalize(Vec3(0.3f, -0.5f, 0.8f));
  // Our own basis around the axis, to measure the azimuthal components.
  const Vec3 helper = std::abs(axis.x) < 0.9f ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
  const Vec3 s = Normalize(Cross(axis, helper)), t = Cross(axis, s);
  constexpr int kSamples = 40000;
  const RandomStream random(99);
  double sum_c = 0, sum_c2 = 0, sum_s = 0, sum_t = 0;
  for (int k = 0; k < kSamples; ++k) {
    const Vec3 w = SamplePhongLobe(axis, float(n), random.Uniform2D(k));
    ASSERT_NEAR(Length(w), 1.0f, 2e-6f);
    const double c = Dot(w, axis);
    ASSERT_GE(c, -1e-6) << "lobe samples stay in the hemisphere of the axis";
    sum_c += c, sum_c2 += c * c, sum_s += Dot(w, s), sum_t += Dot(w, t);
  }
  const double mean_c = PhongCosineMoment(n, 1), mean_c2 = PhongCosineMoment(n, 2);
  const double var_c = mean_c2 - mean_c * mean_c;
  const double var_c2 = PhongCosineMoment(n, 4) - mean_c2 * mean_c2;
  // Each transverse component is sin(alpha) cos(phi): mean 0, variance E[sin^2] / 2.
  const double var_transverse = (1 - mean_c2) / 2;
  const double root_n = std::sqrt(double(kSamples));
  EXPECT_NEAR(sum_c / kSamples, mean_c, kSigmas * std::sqrt(var_c) / root_n)
      << "mean cosine for exponent " << n << " should be (n+1)/(n+2) = " << mean_c;
  EXPECT_NEAR(sum_c2 / kSamples, mean_c2, kSigmas * std::sqrt(var_c2) / root_n);
  EXPECT_NEAR(sum_s / kSamples, 0, kSigmas * std::sqrt(var_transverse) / root_n);
  EXPECT_NEAR(sum_t / kSamples, 0, kSigmas * std::sqrt(var_transverse) / root_n);
}

// Exponent 0 is the uniform hemisphere; 18 is roughness 0.3; 1000 a near mirror.
INSTANTIATE_TEST_SUITE_P(Exponents, PhongLobe, ::testing::Values(0.0f, 1.0f, 18.0f, 1000.0f));

// The lobe sampler's own exp2/log2 and sin/cos against libm in double precision, at the
// edges of u (0, the smallest and largest floats the streams draw, the quarter turns) and
// at random u, for exponents from the uniform hemisphere to the narrowest lobe roughness
// gives (2e6). Within 2e-6, and for narrow lobes within 1e-4 of the sine of the lobe angle:
// a cosine rounded to float and then 1 - cos^2 would miss that by percent.
TEST(PhongLobe, SamplesMatchTheClosedFormInDoublePrecision) {
  const Vec3 axis = Normalize(Vec3(-0.2f, 0.9f, 0.35f));
  const Frame frame = Frame::FromNormal(axis);
  std::vector<Vec2> u;
  const float edges_x[] = {0.0f, 0x1p-24f, 1e-3f, 0.25f, 0.5f, 0.999f, 1.0f - 0x1p-24f};
  const float edges_y[] = {0.0f,   0.125f, 0.25f,  0.375f,         0.5f,
                           0.625f, 0.75f,  0.875f, 1.0f - 0x1p-24f};
  for (float x : edges_x)
    for (float y : edges_y) u.push_back({x, y});
  const RandomStream random(7);
  for (int k = 0; k < 2000; ++k) u.push_back(random.Uniform2D(k));
  for (const float n : {0.0f, 1.0f, 18.0f, 1000.0f, GlossyExponent(1e-3f)}) {
    std::vector<Vec3> w(u.size());
    SamplePhongLobes(axis, n, u.data(), static_cast<int>(u.size()), w.data());
    for (size_t i = 0; i < u.size(); ++i) {
      const double cos_alpha = std::pow(double(u[i].x), 1.0 / (double(n) + 1));
      const double sin_alpha = std::sqrt(1 - cos_alpha * cos_alpha);
      const double phi = 2 * 3.14159265358979323846 * u[i].y;
      const double local[3] = {sin_alpha * std::cos(phi), sin_alpha * std::sin(phi), cos_alpha};
      const double expected[3] = {
          frame.s.x * local[0] + frame.t.x * local[1] + frame.n.x * local[2],
          frame.s.y * local[0] + frame.t.y * local[1] + frame.n.y * local[2],
          frame.s.z * local[0] + frame.t.z * local[1] + frame.n.z * local[2]};
      const double got[3] = {w[i].x, w[i].y, w[i].z};
      for (int c = 0; c < 3; ++c)
        ASSERT_NEAR(got[c], expected[c], 2e-6 + (n > 100 ? 0 : 1e-4 * sin_alpha))
            << "exponent " << n << ", u = (" << u[i].x << ", " << u[i].y << "), component " << c;
    }
  }
}

TEST(PhongLobe, OneSampleGivesTheBitsOfItsLaneInABatch) {
  const Vec3 axis = Normalize(Vec3(0.6f, 0.1f, -0.8f));
  const RandomStream random(3);
  for (int count = 1; count <= 9; ++count) {
    std::vector<Vec2> u(count);
    for (int k = 0; k < count; ++k) u[k] = random.Uniform2D(100 * count + k);
    std::vector<Vec3> batch(count);
    SamplePhongLobes(axis, 40.0f, u.data(), count, batch.data());
    for (int k = 0; k < count; ++k) {
      const Vec3 one = SamplePhongLobe(axis, 40.0f, u[k]);
      EXPECT_EQ(one.x, batch[k].x) << "lane " << k << " of " << count;
      EXPECT_EQ(one.y, batch[k].y) << "lane " << k << " of " << count;
      EXPECT_EQ(one.z, batch[k].z) << "lane " << k << " of " << count;
    }
  }
}

TEST(PhongLobe, LanesWithLobesOfTheirOwnHaveTheBitsOfEachLobeAlone) {
  const RandomStream random(11);
  for (int count = 1; count <= 20; ++count) {
    std::vector<Vec3> axes(count), batch(count);
    std::vector<float> exponents(count);
    std::vector<Vec2> u(count);
    for (int k = 0; k < count; ++k) {
      const Vec2 a = random.Uniform2D(1000 + k);
      axes[k] = Normalize(Vec3(a.x - 0.5f, a.y - 0.5f, k % 3 == 0 ? -0.4f : 0.7f));
      exponents[k] = k % 4 == 0 ? 0.0f : 3.0f * k * k;
      u[k] = random.Uniform2D(k);
    }
    SamplePhongLobes(axes.data(), exponents.data(), u.data(), count, batch.data());
    for (int k = 0; k < count; ++k) {
      const Vec3 one = SamplePhongLobe(axes[k], exponents[k], u[k]);
      EXPECT_EQ(one, batch[k]) << "lane " << k << " of " << count;
    }
  }
}

// The glossy packets' order: a permutation, by grid cell in Morton order (index order within
// a cell), whose packets of eight cover a third or less of the unit square's area that eight
// samples taken as drawn cover (bounding boxes, fixed seed).
TEST(SortLobeSamples, PermutesIntoCompactPacketsOfEight) {
  const RandomStream random(0x10be);
  for (int count : {1, 4, 7, 100, kMaxSortedLobeSamples}) {
    std::vector<Vec2> u(count);
    for (int k = 0; k < count; ++k)
      u[k] = random.Uniform2D(static_cast<uint64_t>(count * 1000 + k));
    std::vector<int> order(count);
    SortLobeSamples(u.data(), count, order.data());
    std::vector<int> seen(count, 0);
    for (int k : order) {
      ASSERT_GE(k, 0);
      ASSERT_LT(k, count);
      ++seen[k];
    }
    EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), count) << count;
    const auto morton = [&](int k) {
      unsigned code = 0;
      const unsigned x = std::min(7u, static_cast<unsigned>(u[k].x * 8));
      const unsigned y = std::min(7u, static_cast<unsigned>(u[k].y * 8));
      for (int b = 0; b < 3; ++b) code |= (x >> b & 1) << (2 * b) | (y >> b & 1) << (2 * b + 1);
      return code;
    };
    for (int j = 1; j < count; ++j) {
      const int a = order[j - 1], b = order[j];
      ASSERT_TRUE(morton(a) < morton(b) || (morton(a) == morton(b) && a < b)) << count << " " << j;
    }
    if (count < 64) continue;
    // Mean bounding-box area of each packet of eight, sorted and as drawn.
    const auto mean_area = [&](const auto& index_of) {
      double total = 0;
      int packets = 0;
      for (int p = 0; p + 8 <= count; p += 8, ++packets) {
        float x0 = 1, x1 = 0, y0 = 1, y1 = 0;
        for (int j = p; j < p + 8; ++j) {
          const Vec2 v = u[index_of(j)];
          x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y),
          y1 = std::max(y1, v.y);
        }
        total += double(x1 - x0) * (y1 - y0);
      }
      return total / packets;
    };
    const double sorted = mean_area([&](int j) { return order[j]; });
    const double drawn = mean_area([](int j) { return j; });
    EXPECT_LT(sorted, drawn / 3) << count << ": " << sorted << " vs " << drawn;
  }
}

TEST(PhongLobe, GlossyExponentIsTwoOverRoughnessSquaredMinusTwo) {
  EXPECT_FLOAT_EQ(GlossyExponent(1.0f), 0.0f);
  EXPECT_FLOAT_EQ(GlossyExponent(0.5f), 6.0f);
  EXPECT_NEAR(GlossyExponent(0.3f), 2 / 0.09f - 2, 1e-4f);
  EXPECT_GT(GlossyExponent(0.01f), GlossyExponent(0.1f));
}

// ----------------------------------------------------------------------------------------
// Fresnel, against the textbook form in angles (double precision):
//   r_s = -sin(i - t) / sin(i + t),  r_p = tan(i - t) / tan(i + t),  n1 sin i = n2 sin t.

struct FresnelTerms {
  double r_s, r_p;
  double Reflectance() const { return 0.5 * (r_s * r_s + r_p * r_p); }
};
FresnelTerms TextbookFresnel(double incident, double n1, double n2) {
  const double transmitted = std::asin(n1 / n2 * std::sin(incident));
  if (incident == 0) {
    const double r = (n1 - n2) / (n1 + n2);
    return {r, -r};
  }
  return {-std::sin(incident - transmitted) / std::sin(incident + transmitted),
          std::tan(incident - transmitted) / std::tan(incident + transmitted)};
}

struct Interface {
  double n1, n2;  // incident and transmitted index
};

class Fresnel : public ::testing::TestWithParam<Interface> {};

TEST_P(Fresnel, NormalIncidenceIsSquaredIndexContrast) {
  const auto [n1, n2] = GetParam();
  const double expected = std::pow((n1 - n2) / (n1 + n2), 2);
  EXPECT_NEAR(FresnelDielectric(1.0f, float(n1 / n2)), expected, 1e-6);
}

TEST_P(Fresnel, AtBrewstersAngleOnlyTheSPolarisationIsReflected) {
  const auto [n1, n2] = GetParam();
  const double brewster = std::atan(n2 / n1);
  const FresnelTerms terms = TextbookFresnel(brewster, n1, n2);
  EXPECT_NEAR(terms.r_p, 0, 1e-12);
  // Independently of the angle form: r_s from the cosines, cos t = sin i at Brewster.
  const double ci = std::cos(brewster), ct = std::sin(brewster);
  const double r_s = (n1 * ci - n2 * ct) / (n1 * ci + n2 * ct);
  EXPECT_NEAR(terms.r_s, r_s, 1e-12);
  EXPECT_NEAR(FresnelDielectric(float(ci), float(n1 / n2)), r_s * r_s / 2, 1e-6);
}

TEST_P(Fresnel, MatchesTheTextbookFormulaBelowTheCriticalAngle) {
  const auto [n1, n2] = GetParam();
  const double critical = n1 > n2 ? std::asin(n2 / n1) : 90 * kDegree;
  for (double degrees = 1; degrees < 90; degrees += 4) {
    const double incident = degrees * kDegree;
    if (incident >= critical - 0.1 * kDegree) break;
    const float f = FresnelDielectric(float(std::cos(incident)), float(n1 / n2));
    EXPECT_NEAR(f, TextbookFresnel(incident, n1, n2).Reflectance(), 2e-5) << degrees << " deg";
    // Reciprocity: the same fraction is reflected going the other way.
    const double transmitted = std::asin(n1 / n2 * std::sin(incident));
    EXPECT_NEAR(FresnelDielectric(float(std::cos(transmitted)), float(n2 / n1)), f, 2e-5);
  }
}

TEST_P(Fresnel, GrazingIncidenceReflectsEverything) {
  const auto [n1, n2] = GetParam();
  EXPECT_NEAR(FresnelDielectric(0.0f, float(n1 / n2)), 1.0f, 1e-6f);
}

INSTANTIATE_TEST_SUITE_P(Interfaces, Fresnel,
                         ::testing::Values(Interface{1.0, 1.5}, Interface{1.5, 1.0},
                                           Interface{1.0, 1.33}, Interface{1.0, 2.42},
                                           Interface{1.33, 1.0}));

TEST(Fresnel, TotalInternalReflectionBeyondTheCriticalAngle) {
  const float eta = 1.5f;  // leaving glass
  const double critical = std::asin(1 / 1.5);
  EXPECT_LT(FresnelDielectric(float(std::cos(critical - 0.5 * kDegree)), eta), 1.0f);
  for (double incident :
       {critical + 0.01 * kDegree, critical + 0.5 * kDegree, 60 * kDegree, 89.9 * kDegree}) {
    EXPECT_EQ(FresnelDielectric(float(std::cos(incident)), eta), 1.0f) << incident / kDegree;
    const Vec3 d(float(std::sin(incident)), -float(std::cos(incident)), 0);
    EXPECT_FALSE(Refract(d, {0, 1, 0}, eta).has_value()) << incident / kDegree;
  }
}

// ----------------------------------------------------------------------------------------
// Snell's law.

class Snell : public ::testing::TestWithParam<Interface> {};

TEST_P(Snell, RefractedDirectionObeysSnellsLaw) {
  const auto [n1, n2] = GetParam();
  const float eta = float(n1 / n2);
  const Vec3 n = Normalize(Vec3(0.2f, 1.0f, -0.4f));  // facing the incident side
  const Frame frame = Frame::FromNormal(n);
  const double critical = n1 > n2 ? std::asin(n2 / n1) : 90 * kDegree;
  for (double degrees : {0.0, 10.0, 25.0, 40.0, 55.0, 70.0, 85.0, 89.0}) {
    const double incident = degrees * kDegree;
    if (incident >= critical - 0.1 * kDegree) continue;
    const double phi = degrees * 7 * kDegree;  // some azimuth
    // Travelling towards the surface: against n.
    const Vec3 d =
        frame.ToWorld({float(std::sin(incident) * std::cos(phi)),
                       float(std::sin(incident) * std::sin(phi)), -float(std::cos(incident))});
    const auto t = Refract(d, n, eta);
    ASSERT_TRUE(t.has_value()) << degrees;
    EXPECT_NEAR(Length(*t), 1.0f, 1e-6f);
    EXPECT_LT(Dot(*t, n), 0.0f) << "goes through the surface";
    const double sin_i = Length(Cross(d, n)), sin_t = Length(Cross(*t, n));
    EXPECT_NEAR(n1 * sin_i, n2 * sin_t, 2e-6) << degrees << " deg";
    if (degrees == 0) {
      EXPECT_NEAR(Dot(*t, n), -1.0f, 1e-6f) << "normal incidence goes straight through";
      continue;
    }
    // In the plane of incidence, on the far side of the normal from where it came.
    EXPECT_NEAR(Dot(*t, Normalize(Cross(d, n))), 0, 1e-6) << degrees;
    EXPECT_GT(Dot(*t - n * Dot(*t, n), d - n * Dot(d, n)), 0) << degrees;
  }
}

INSTANTIATE_TEST_SUITE_P(Interfaces, Snell,
                         ::testing::Values(Interface{1.0, 1.5}, Interface{1.5, 1.0},
                                           Interface{1.0, 2.42}, Interface{1.33, 1.0}));

// A slab with parallel faces: in through one, out through the other, the ray leaves parallel
// to how it came, shifted sideways by h sin(i - t) / cos(t).
TEST(Snell, SlabExitsParallelToTheIncomingRay) {
  const Vec3 up(0, 1, 0);
  const float thickness = 0.5f, ior = 1.5f;
  for (double degrees : {0.0, 15.0, 30.0, 45.0, 60.0, 80.0}) {
    const double incident = degrees * kDegree;
    const Vec3 d(float(std::sin(incident)), -float(std::cos(incident)), 0);
    const auto inside = Refract(d, up, 1 / ior);  // top face, normal up
    ASSERT_TRUE(inside.has_value());
    // Bottom face seen from inside: its normal facing the ray is up too.
    const auto out = Refract(*inside, up, ior);
    ASSERT_TRUE(out.has_value()) << "no total internal reflection in a parallel slab";
    EXPECT_NEAR(out->x, d.x, 1e-6f) << degrees;
    EXPECT_NEAR(out->y, d.y, 1e-6f) << degrees;
    EXPECT_NEAR(out->z, d.z, 1e-6f) << degrees;
    // Lateral shift between the straight line and the ray that went through.
    const double t = std::asin(std::sin(incident) / ior);
    const double travel = thickness / -inside->y;  // length inside the slab
    const Vec3 exit_offset = *inside * float(travel);
    const Vec3 straight = d * float(thickness / -d.y);
    const double shift = Length(Cross(exit_offset - straight, d));
    EXPECT_NEAR(shift, thickness * std::sin(incident - t) / std::cos(t), 1e-6) << degrees;
  }
}

}  // namespace
}  // namespace adaptrace

namespace adaptrace {
namespace {

TEST(PermutedIndex, IsABijectionForEveryCountAndSeed) {
  for (int n = 1; n <= 130; ++n)
    for (uint64_t seed : {0ull, 1ull, 0x9e3779b97f4a7c15ull, 12345678901234ull}) {
      std::vector<int> seen(n, 0);
      for (int i = 0; i < n; ++i) {
        const int p = PermutedIndex(i, n, seed);
        ASSERT_GE(p, 0);
        ASSERT_LT(p, n);
        ++seen[p];
      }
      for (int k = 0; k < n; ++k) ASSERT_EQ(seen[k], 1) << "n " << n << " seed " << seed;
    }
}

TEST(PermutedIndex, DifferentSeedsShuffleDifferently) {
  int moved = 0, differ = 0;
  for (uint64_t seed = 1; seed <= 100; ++seed)
    for (int i = 0; i < 16; ++i) {
      moved += PermutedIndex(i, 16, seed) != i;
      differ += PermutedIndex(i, 16, seed) != PermutedIndex(i, 16, seed + 1000);
    }
  EXPECT_GT(moved, 1300);  // of 1600: a fixed point has chance 1/16
  EXPECT_GT(differ, 1300);
}

}  // namespace
}  // namespace adaptrace

#include <adaptrace/render/pixel_sampler.h>

namespace adaptrace {
namespace {

// Stratified film cells go row by row with the sample index; the shutter slices must not
// follow them, or moving edges are biased. Over many pixels, the film row and the time of a
// pixel's samples are uncorrelated (they were perfectly correlated when paired by index).
TEST(PixelSampler, StratifiedFilmCellsAndShutterSlicesAreNotPaired) {
  for (Method motion : {Method::kJittered, Method::kUniform}) {
    RenderSettings settings;
    settings.aa = {Method::kStratified, 16};
    settings.motion = {motion, 16};
    const PixelSampler sampler(settings);
    double sy = 0, st = 0, syy = 0, stt = 0, syt = 0;
    int n = 0;
    for (int x = 0; x < 64; ++x)
      for (int y = 0; y < 64; ++y) {
        const PixelStreams streams = sampler.Streams(PixelStream(7, x, y));
        for (int j = 0; j < 16; ++j) {
          const CameraSample s = sampler.Sample(x, y, j, streams);
          const double fy = s.film.y - y, t = s.time;
          sy += fy, st += t, syy += fy * fy, stt += t * t, syt += fy * t, ++n;
        }
      }
    const double cov = syt / n - (sy / n) * (st / n);
    const double correlation =
        cov / std::sqrt((syy / n - sy * sy / n / n) * (stt / n - st * st / n / n));
    // Independent pairs: the correlation's standard error is about 1 / sqrt(n) = 0.004.
    EXPECT_LT(std::abs(correlation), 0.02) << MethodName(Effect::kMotion, motion);
  }
}

}  // namespace
}  // namespace adaptrace
