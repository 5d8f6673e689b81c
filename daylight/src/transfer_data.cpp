#include "daylight/transfer_data.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "daylight/math.hpp"

#include "daylight/conventions.hpp"
#include "daylight/error.hpp"
#include "daylight/sh.hpp"
#include "daylight/sky_patches.hpp"

namespace dl {

namespace {

int bands_of_size(std::size_t n) {
  const int b = static_cast<int>(std::lround(std::sqrt(static_cast<double>(n))));
  if (b < 1 || static_cast<std::size_t>(b) * static_cast<std::size_t>(b) != n)
    throw InvalidArgument("sky coefficient count = " + std::to_string(n) +
                          " is not a square number bands² with bands in [1, 64]");
  return b;
}

}  // namespace

TransferField::TransferField(int bands_, std::size_t points_) : bands(bands_), points(points_) {
  require_in_range("transfer bands", bands_, 1, 64);
  sky.assign(points_ * static_cast<std::size_t>(bands_ * bands_), 0.0);
  ground.assign(points_, 0.0);
}

bool TransferField::consistent() const {
  return bands >= 1 && bands <= 64 &&
         sky.size() == points * static_cast<std::size_t>(coefficients()) && ground.size() == points;
}

double transferred_luminance_cd_m2(const TransferField& field, std::size_t point,
                                   std::span<const double> sky_coefficients_cd_m2,
                                   double ground_luminance_cd_m2) {
  if (point >= field.points)
    throw InvalidArgument("transfer point index = " + std::to_string(point) + " is out of range [0, " +
                          std::to_string(field.points) + ")");
  const int b = std::min(bands_of_size(sky_coefficients_cd_m2.size()), field.bands);
  const std::span<const double> t = field.sky_row(point);
  double s = 0.0;
  for (int i = 0; i < b * b; ++i) s += sky_coefficients_cd_m2[static_cast<std::size_t>(i)] * t[static_cast<std::size_t>(i)];
  return s + ground_luminance_cd_m2 * field.ground[point];
}

double illuminance_lx(const TransferField& field, std::size_t point,
                      std::span<const double> sky_coefficients_cd_m2, double ground_luminance_cd_m2,
                      double sun_lx) {
  return kPi * transferred_luminance_cd_m2(field, point, sky_coefficients_cd_m2, ground_luminance_cd_m2) +
         sun_lx;
}

double exitant_luminance_cd_m2(const TransferField& field, std::size_t point,
                               std::span<const double> sky_coefficients_cd_m2,
                               double ground_luminance_cd_m2, double reflectance, double sun_lx) {
  require_in_range("reflectance", reflectance, 0.0, 1.0);
  return reflectance * illuminance_lx(field, point, sky_coefficients_cd_m2, ground_luminance_cd_m2, sun_lx) /
         kPi;
}

void illuminance_all_lx(const TransferField& field, std::span<const double> sky_coefficients_cd_m2,
                        double ground_luminance_cd_m2, std::span<const double> sun_lx,
                        std::span<double> out_lx) {
  if (out_lx.size() != field.points || (!sun_lx.empty() && sun_lx.size() != field.points))
    throw InvalidArgument("illuminance_all_lx: output size = " + std::to_string(out_lx.size()) +
                          " (and sun size = " + std::to_string(sun_lx.size()) + ") must equal points = " +
                          std::to_string(field.points));
  const int b = std::min(bands_of_size(sky_coefficients_cd_m2.size()), field.bands);
  const std::size_t stride = static_cast<std::size_t>(field.coefficients());
  const std::size_t n = static_cast<std::size_t>(b * b);
  for (std::size_t p = 0; p < field.points; ++p) {
    const double* t = field.sky.data() + p * stride;
    double s = 0.0;
    for (std::size_t i = 0; i < n; ++i) s += sky_coefficients_cd_m2[i] * t[i];
    out_lx[p] = kPi * (s + ground_luminance_cd_m2 * field.ground[p]) + (sun_lx.empty() ? 0.0 : sun_lx[p]);
  }
}

double direct_sun_illuminance_lx(double visibility, double E_vn_lx, double cos_incidence) {
  return std::clamp(visibility, 0.0, 1.0) * E_vn_lx * std::max(cos_incidence, 0.0);
}

IlluminanceParts illuminance_parts(const TransferField& direct, const TransferField& total,
                                   std::size_t point, std::span<const double> sky_coefficients_cd_m2,
                                   double ground_luminance_cd_m2, double sun_direct_lx,
                                   double sun_interreflected_lx) {
  if (direct.bands != total.bands || direct.points != total.points)
    throw InvalidArgument("illuminance_parts: direct and total transfer differ in bands or points");
  IlluminanceParts parts;
  parts.sky_lx = kPi * transferred_luminance_cd_m2(direct, point, sky_coefficients_cd_m2, 0.0);
  parts.ground_lx = kPi * ground_luminance_cd_m2 * direct.ground[point];
  const double all = kPi * transferred_luminance_cd_m2(total, point, sky_coefficients_cd_m2,
                                                        ground_luminance_cd_m2);
  parts.sun_lx = sun_direct_lx;
  parts.interreflected_lx = all - parts.sky_lx - parts.ground_lx + sun_interreflected_lx;
  return parts;
}

void unshadowed_transfer(int bands, const Vec3& unit_normal, std::span<double> sky_out, double& ground_out) {
  require_in_range("transfer bands", bands, 1, sh::kMaxBands);
  const std::size_t nc = static_cast<std::size_t>(bands * bands);
  if (sky_out.size() < nc) throw InvalidArgument("unshadowed_transfer: output shorter than bands²");
  const double len = glm::length(unit_normal);
  if (!(len > 0.0) || !std::isfinite(len)) throw InvalidArgument("unshadowed_transfer: normal must be non-zero and finite");
  const Vec3 n = unit_normal / len;
  std::fill(sky_out.begin(), sky_out.begin() + static_cast<std::ptrdiff_t>(nc), 0.0);
  ground_out = std::clamp(0.5 * (1.0 - n.z), 0.0, 1.0);
  const double beta = safe_acos(n.z);        // angle of n from the zenith [rad]
  const double width = kPi - beta;           // dihedral angle of the lune [rad]
  if (width <= 0.0) return;                  // n = −z: nothing above the horizon is in front
  // Lune frame: a ⊥ z and ⊥ n (edge axis), e = horizontal unit direction of n (any, at the zenith).
  const double h = std::hypot(n.x, n.y);
  const Vec3 e = h > 1e-300 ? Vec3{n.x / h, n.y / h, 0.0} : Vec3{1.0, 0.0, 0.0};
  const Vec3 z{0.0, 0.0, 1.0};
  const Vec3 a = glm::cross(z, e);
  const int nq = bands + 12;
  std::vector<double> x(static_cast<std::size_t>(nq)), w(static_cast<std::size_t>(nq));
  sh::gauss_legendre(nq, x, w);
  std::vector<double> y(nc), acc(nc, 0.0);
  const double chi0 = beta - kHalfPi, chi1 = kHalfPi;
  for (int ip = 0; ip < nq; ++ip) {
    const double psi = 0.5 * kPi * (x[static_cast<std::size_t>(ip)] + 1.0);
    const double wpsi = 0.5 * kPi * w[static_cast<std::size_t>(ip)];
    const double sp = std::sin(psi), cp = std::cos(psi);
    for (int ic = 0; ic < nq; ++ic) {
      const double chi = chi0 + 0.5 * (chi1 - chi0) * (x[static_cast<std::size_t>(ic)] + 1.0);
      const double wchi = 0.5 * (chi1 - chi0) * w[static_cast<std::size_t>(ic)];
      const Vec3 d = glm::normalize(cp * a + sp * (std::cos(chi) * z + std::sin(chi) * e));
      const double cosn = std::max(glm::dot(n, d), 0.0);
      const double weight = wpsi * wchi * sp * cosn / kPi;  // dω = sin ψ dψ dχ; 1/π of DESIGN.md §4
      if (weight == 0.0) continue;
      sh::evaluate_basis(bands, d, y);
      for (std::size_t i = 0; i < nc; ++i) acc[i] += weight * y[i];
    }
  }
  std::copy(acc.begin(), acc.end(), sky_out.begin());
}

void append_points(TransferField& field, const TransferField& other) {
  if (field.points == 0 && field.bands == 0) {
    field = other;
    return;
  }
  if (field.bands != other.bands)
    throw InvalidArgument("cannot merge transfer of " + std::to_string(other.bands) + " bands into " +
                          std::to_string(field.bands) + " bands");
  field.sky.insert(field.sky.end(), other.sky.begin(), other.sky.end());
  field.ground.insert(field.ground.end(), other.ground.begin(), other.ground.end());
  field.points += other.points;
}

double PatchField::transferred_luminance_cd_m2(std::size_t point, std::span<const double> L) const {
  if (point >= points)
    throw InvalidArgument("patch transfer point index = " + std::to_string(point) + " is out of range [0, " +
                          std::to_string(points) + ")");
  double s = 0.0;
  const std::size_t e = offsets[point + 1];
  for (std::size_t i = offsets[point]; i < e; ++i) s += value[i] * L[patch[i]];
  return s;
}

bool PatchField::consistent() const {
  if (points == 0) return offsets.size() <= 1 && patch.empty() && value.empty();
  if (subdivision < 1 || subdivision > SkyPatches::kMaxSubdivision || group < 1 || subdivision % group != 0) return false;
  if (offsets.size() != points + 1 || offsets.front() != 0 || offsets.back() != value.size() ||
      patch.size() != value.size())
    return false;
  const auto m = static_cast<std::uint32_t>(subdivision / group);
  const std::uint32_t count = 144u * m * m + 1u;
  for (std::size_t p = 0; p < points; ++p) {
    // Non-decreasing and within the values (a file's offsets may jump past the end and come back).
    if (offsets[p] > offsets[p + 1] || offsets[p + 1] > value.size()) return false;
    for (std::size_t i = offsets[p]; i < offsets[p + 1]; ++i) {
      if (patch[i] >= count || !std::isfinite(value[i])) return false;
      if (i > offsets[p] && patch[i] <= patch[i - 1]) return false;
    }
  }
  return true;
}

void append_points(PatchField& field, const PatchField& other) {
  if (other.points == 0) return;
  if (field.points == 0) {
    field = other;
    return;
  }
  if (field.subdivision != other.subdivision || field.group != other.group)
    throw InvalidArgument("cannot append sky-patch transfer of subdivision " + std::to_string(other.subdivision) + "/" +
                          std::to_string(other.group) + " to one of subdivision " + std::to_string(field.subdivision) +
                          "/" + std::to_string(field.group));
  const std::uint64_t base = field.offsets.back();
  for (std::size_t p = 1; p < other.offsets.size(); ++p) field.offsets.push_back(base + other.offsets[p]);
  field.patch.insert(field.patch.end(), other.patch.begin(), other.patch.end());
  field.value.insert(field.value.end(), other.value.begin(), other.value.end());
  field.points += other.points;
}

}  // namespace dl
