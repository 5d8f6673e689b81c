// The sky in a study's basis: SH or sky patches, chosen by the SH error bound (sky_basis.hpp).

#include "daylight/sky_basis.hpp"

#include "daylight/error.hpp"

namespace dl {

std::string to_string(SkyBasis b) { return b == SkyBasis::SphericalHarmonics ? "sh" : "patches"; }

std::string to_string(SkyBasisMode m) {
  switch (m) {
    case SkyBasisMode::Automatic: return "auto";
    case SkyBasisMode::SphericalHarmonics: return "sh";
    case SkyBasisMode::Patches: return "patches";
  }
  return "auto";
}

SkyBasisMode parse_sky_basis_mode(std::string_view text) {
  if (text == "auto") return SkyBasisMode::Automatic;
  if (text == "sh") return SkyBasisMode::SphericalHarmonics;
  if (text == "patches") return SkyBasisMode::Patches;
  throw InvalidArgument("sky basis '" + std::string(text) + "' is not one of: auto, sh, patches");
}

void SkyBasisSettings::validate() const {
  require_in_range("SH bands", bands, 1, 16);
  require_in_range("direct-light sky patches (Reinhart MF)", direct_patches, 1, SkyPatches::kMaxSubdivision);
  require_in_range("interreflected-light sky patches (Reinhart MF)", interreflected_patches, 0,
                   SkyPatches::kMaxSubdivision);
  if (interreflected_patches > 0 && direct_patches % interreflected_patches != 0)
    throw InvalidArgument("interreflected-light sky patches MF = " + std::to_string(interreflected_patches) +
                          " must divide the direct-light sky patches MF = " + std::to_string(direct_patches));
  require_in_range("SH error target (fraction of the horizontal sky illuminance)", sh_error_target, 0.0, 1.0);
}

namespace {
SkyBasisSettings validated(const SkyBasisSettings& s) {
  s.validate();
  return s;
}
}  // namespace

SkyBasisProjector::SkyBasisProjector(const SkyBasisSettings& settings)
    : m_settings(validated(settings)), m_sh(settings.bands), m_direct(SkyPatches(settings.direct_patches)) {
  m_direct.tabulate_sh(settings.bands);
  const SkyPatches& fine = m_direct.patches();
  for (const auto& p : fine.patches()) m_direct_omega.push_back(p.solid_angle_sr);
  if (settings.interreflected_patches > 0) {
    m_interreflected.emplace(settings.direct_patches, settings.direct_patches / settings.interreflected_patches);
    for (int k = 0; k < fine.count(); ++k) m_group_of.push_back(m_interreflected->index(fine.centre(k)));
    for (const auto& p : m_interreflected->patches()) m_group_omega.push_back(p.solid_angle_sr);
  }
}

bool SkyBasisProjector::sh_meets_target(const Sky& sky, double* bound_out) const {
  std::vector<double> c(static_cast<std::size_t>(m_settings.bands * m_settings.bands));
  m_sh.project(sky, c);
  const double bound = m_direct.sh_error_bound_lx(sky, c);
  if (bound_out) *bound_out = bound;
  return bound <= m_settings.sh_error_target * sky.horizontal_sky_illuminance_lx();
}

SkyCoefficients SkyBasisProjector::project(const Sky& sky) const {
  SkyCoefficients r;
  r.sh_cd_m2.resize(static_cast<std::size_t>(m_settings.bands * m_settings.bands));
  m_sh.project(sky, r.sh_cd_m2);
  r.ground_luminance_cd_m2 = sky.ground_luminance_cd_m2();
  r.diffuse_horizontal_lx = sky.horizontal_sky_illuminance_lx();
  std::vector<double> nodes(m_direct.node_count());
  m_direct.node_luminance(sky, nodes);  // one evaluation for the SH bound and the patch means
  r.sh_error_bound_lx = m_direct.sh_error_bound_from_nodes(nodes, r.sh_cd_m2);
  r.basis = choose_basis(r);
  if (r.basis == SkyBasis::Patches) {
    r.direct_patches_cd_m2.resize(static_cast<std::size_t>(m_direct.patches().count()));
    r.patch_error_bound_lx = m_direct.project_from_nodes(sky, nodes, r.direct_patches_cd_m2).patch_error_bound_lx;
    group_patches(r);
  }
  return r;
}

SkyBasis SkyBasisProjector::choose_basis(const SkyCoefficients& r) const {
  const bool sh_ok = r.sh_error_bound_lx <= m_settings.sh_error_target * r.diffuse_horizontal_lx;
  return m_settings.mode == SkyBasisMode::Patches || (m_settings.mode == SkyBasisMode::Automatic && !sh_ok)
             ? SkyBasis::Patches
             : SkyBasis::SphericalHarmonics;
}

void SkyBasisProjector::group_patches(SkyCoefficients& r) const {
  if (!m_interreflected) return;
  auto& g = r.interreflected_patches_cd_m2;
  g.assign(static_cast<std::size_t>(m_interreflected->count()), 0.0);
  for (std::size_t k = 0; k < m_group_of.size(); ++k)
    g[static_cast<std::size_t>(m_group_of[k])] += m_direct_omega[k] * r.direct_patches_cd_m2[k];
  for (std::size_t q = 0; q < g.size(); ++q) g[q] /= m_group_omega[q];
}

SkyBasisProjector::SkyAndCoefficients SkyBasisProjector::make_sky(const SkySpec& spec, HorizontalAngles sun,
                                                                  double earth_sun_distance_au,
                                                                  double sun_angular_radius_rad) const {
  // L/Lz at the nodes and the relative patch means first: their cosine-weighted sum is Dv/Lz, which gives Lz.
  const RelativeSkyModel model = relative_sky_model(spec, sun, earth_sun_distance_au);
  std::vector<double> nodes(m_direct.node_count());
  m_direct.node_relative_luminance(model, nodes);
  std::vector<double> means(static_cast<std::size_t>(m_direct.patches().count()));
  const SkyPatchProjector::Result rel = m_direct.project_from_nodes(model, 1.0, nodes, means);
  SkyAndCoefficients out{Sky(spec, sun, earth_sun_distance_au, sun_angular_radius_rad, rel.horizontal_illuminance_lx),
                         {}};
  const Sky& sky = out.sky;
  const double Lz = sky.zenith_luminance_cd_m2();
  for (double& v : nodes) v *= Lz;
  SkyCoefficients& r = out.coefficients;
  r.sh_cd_m2.resize(static_cast<std::size_t>(m_settings.bands * m_settings.bands));
  m_sh.project(sky, r.sh_cd_m2);
  r.ground_luminance_cd_m2 = sky.ground_luminance_cd_m2();
  r.diffuse_horizontal_lx = sky.horizontal_sky_illuminance_lx();
  // Only the decision needs the bound here: the scan stops once it exceeds the target (a lower bound then).
  r.sh_error_bound_lx = m_direct.sh_error_bound_from_nodes(
      nodes, r.sh_cd_m2, m_settings.mode == SkyBasisMode::Automatic ? m_settings.sh_error_target * r.diffuse_horizontal_lx : 0.0);
  r.basis = choose_basis(r);
  if (r.basis == SkyBasis::Patches) {
    for (double& m : means) m *= Lz;
    r.direct_patches_cd_m2 = std::move(means);
    r.patch_error_bound_lx = Lz * rel.patch_error_bound_lx;
    group_patches(r);
  }
  return out;
}

IlluminanceParts illuminance_parts(const SensorSkyTransfer& t, std::size_t i, const SkyCoefficients& sky,
                                   double sun_direct_lx, double sun_interreflected_lx) {
  IlluminanceParts parts;
  const double Lg = sky.ground_luminance_cd_m2;
  const bool bounce = !t.interreflected.sky.empty();
  parts.ground_lx = kPi * Lg * t.direct.ground.at(i);
  parts.sun_lx = sun_direct_lx;
  double ir_sky = 0.0;
  if (sky.basis == SkyBasis::Patches) {
    if (!t.has_patches() || sky.direct_patches_cd_m2.empty())
      throw InvalidArgument("sky-patch evaluation needs the transfer's sky-patch coefficients and the sky's patch luminances");
    parts.sky_lx = kPi * t.direct_patches.transferred_luminance_cd_m2(i, sky.direct_patches_cd_m2);
    if (bounce) {
      const bool patch_bounce = !t.interreflected_patches.empty() && !sky.interreflected_patches_cd_m2.empty();
      ir_sky = patch_bounce ? t.interreflected_patches.transferred_luminance_cd_m2(i, sky.interreflected_patches_cd_m2)
                            : transferred_luminance_cd_m2(t.interreflected, i, sky.sh_cd_m2, 0.0);
    }
  } else {
    parts.sky_lx = kPi * transferred_luminance_cd_m2(t.direct, i, sky.sh_cd_m2, 0.0);
    if (bounce) ir_sky = transferred_luminance_cd_m2(t.interreflected, i, sky.sh_cd_m2, 0.0);
  }
  parts.interreflected_lx = sun_interreflected_lx;
  if (bounce) parts.interreflected_lx += kPi * (ir_sky + Lg * t.interreflected.ground.at(i));
  return parts;
}

}  // namespace dl
