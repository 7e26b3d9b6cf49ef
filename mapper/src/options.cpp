#include "mapper/options.h"

#include <cmath>

#include "mapper/error.h"
#include "mapper/settings.h"
#include "mapper/yaml_config.h"

namespace rbpf::mapper {

extern const char* const kDefaultMapperYaml;  // generated from config/default.yaml

const std::string& DefaultMapperConfigYaml() {
  static const std::string text(kDefaultMapperYaml);
  return text;
}

// Every numeric setting has a range that keeps the filter's computation finite and bounded:
// noise, search boxes and steps large enough to send poses beyond the map's size limit, or to
// make the matcher's loops unbounded, are refused here (the ranges are wide: 10x and more the
// values any log or world of the project uses).
void MapperOptions::Validate(const std::function<std::string(const std::string&)>& where) const {
  const auto Require = [&](bool ok, const char* key, const char* what) {
    if (!ok)
      throw InputError((where ? where(key) : std::string("mapper config: key '") + key + "'") +
                       " " + what);
  };
  Require(particles >= 1 && particles <= 10000, "particles", "must be in [1, 10000]");
  Require(threads >= 0 && threads <= 1024, "threads", "must be in [0, 1024]");
  Require(seed <= 9223372036854775807ull, "seed", "must be in [0, 2^63 - 1]");
  Require(delta_m >= 0.005 && delta_m <= 1.0, "delta", "must be in [0.005, 1] m");
  Require(occupancy.hit > 0.5 && occupancy.hit < 1.0, "occupancy.hit", "must be in (0.5, 1)");
  Require(occupancy.miss > 0.0 && occupancy.miss < 0.5, "occupancy.miss", "must be in (0, 0.5)");
  Require(occupancy.min > 0.0 && occupancy.min < 0.5, "occupancy.min", "must be in (0, 0.5)");
  Require(occupancy.max > 0.5 && occupancy.max < 1.0, "occupancy.max", "must be in (0.5, 1)");
  Require(max_range_m > 0.0 && max_range_m <= 1000.0, "maxRange", "must be in (0, 1000] m");
  Require(
      max_usable_range_m > 0.0 && max_usable_range_m <= max_range_m && max_usable_range_m <= 200.0,
      "maxUrange", "must be in (0, maxRange] and at most 200 m");
  Require(!laser_offset_m || std::abs(*laser_offset_m) < 10.0, "laserOffset",
          "must be 'auto' or a number in (-10, 10) m");
  Require(range_margin_m >= 0.0 && range_margin_m <= 100.0, "rangeMargin", "must be in [0, 100] m");
  Require(sigma > 0.0 && sigma <= 10.0, "sigma", "must be in (0, 10]");
  Require(kernel_size >= 0 && kernel_size <= 6, "kernelSize", "must be in [0, 6]");
  Require(lstep_m > 0.0 && lstep_m <= 1.0, "lstep", "must be in (0, 1] m");
  Require(astep_rad > 0.0 && astep_rad <= 1.0, "astep", "must be in (0, 1] rad");
  Require(iterations >= 0 && iterations <= 30, "iterations", "must be in [0, 30]");
  Require(lsigma > 0.0 && lsigma <= 10.0, "lsigma", "must be in (0, 10]");
  Require(ogain > 0.0 && ogain <= 1000.0, "ogain", "must be in (0, 1000]");
  Require(lskip >= 0 && lskip <= 10000, "lskip", "must be in [0, 10000]");
  Require(minimum_score >= 0.0 && minimum_score <= 1e6, "minimumScore", "must be in [0, 1e6]");
  Require(srr >= 0.0 && srr <= 2.0, "srr", "must be in [0, 2]");
  Require(srt >= 0.0 && srt <= 2.0, "srt", "must be in [0, 2]");
  Require(str >= 0.0 && str <= 2.0, "str", "must be in [0, 2]");
  Require(stt >= 0.0 && stt <= 2.0, "stt", "must be in [0, 2]");
  Require(proposal.samples >= 7 && proposal.samples <= 10000, "proposal.samples",
          "must be in [7, 10000]");
  Require(proposal.xy_range_m > 0.0 && proposal.xy_range_m <= 1.0, "proposal.xyRange",
          "must be in (0, 1] m");
  Require(proposal.theta_range_rad > 0.0 && proposal.theta_range_rad <= 1.0, "proposal.thetaRange",
          "must be in (0, 1] rad");
  Require(proposal.min_beams >= 0 && proposal.min_beams <= 100000, "proposal.minBeams",
          "must be in [0, 100000]");
  Require(proposal.start_spread >= 0.0 && proposal.start_spread <= 10.0, "proposal.startSpread",
          "must be in [0, 10]");
  Require(unknown_score >= 0.0 && unknown_score <= 1.0, "unknownScore", "must be in [0, 1]");
  Require(proposal.mode_prior >= 0.0 && proposal.mode_prior <= 100.0, "proposal.modePrior",
          "must be in [0, 100]");
  Require(proposal.outside_mass_margin > 0.0 && proposal.outside_mass_margin <= 700.0,
          "proposal.outsideMassMargin", "must be in (0, 700]");
  Require(odometry_correction.min_sigma_xy_m > 0.0 && odometry_correction.min_sigma_xy_m <= 10.0,
          "odometryCorrection.minSigmaXy", "must be in (0, 10] m");
  Require(odometry_correction.min_sigma_theta_rad > 0.0 &&
              odometry_correction.min_sigma_theta_rad <= M_PI,
          "odometryCorrection.minSigmaTheta", "must be in (0, pi] rad");
  Require(odometry_correction.beam_stride >= 1 && odometry_correction.beam_stride <= 10000,
          "odometryCorrection.beamStride", "must be in [1, 10000]");
  Require(odometry_correction.iterations >= 0 && odometry_correction.iterations <= 30,
          "odometryCorrection.iterations", "must be in [0, 30]");
  Require(odometry_correction.surface_gap >= 0.0 && odometry_correction.surface_gap <= 1.0,
          "odometryCorrection.surfaceGap", "must be in [0, 1]");
  Require(odometry_correction.window >= 1 && odometry_correction.window <= 10000,
          "odometryCorrection.window", "must be in [1, 10000]");
  Require(odometry_calibration.window_m > 0.0 && odometry_calibration.window_m <= 1e6,
          "odometryCalibration.window", "must be in (0, 1e6] m");
  Require(odometry_calibration.prior_m > 0.0 && odometry_calibration.prior_m <= 1e6,
          "odometryCalibration.prior", "must be in (0, 1e6] m");
  Require(drift.xy_per_sqrt_m >= 0.0 && drift.xy_per_sqrt_m <= 10.0, "drift.xy",
          "must be in [0, 10] m per sqrt(m)");
  Require(drift.theta_per_sqrt_m >= 0.0 && drift.theta_per_sqrt_m <= 10.0, "drift.theta",
          "must be in [0, 10] rad per sqrt(m)");
  Require(drift.theta_per_sqrt_rad >= 0.0 && drift.theta_per_sqrt_rad <= 10.0, "drift.thetaTurn",
          "must be in [0, 10] rad per sqrt(rad)");
  Require(drift.match_scale >= 0.0 && drift.match_scale <= 1e6, "drift.match",
          "must be in [0, 1e6]");
  Require(drift.reentry_radius_m > 0.0 && drift.reentry_radius_m <= 100.0, "drift.reentryRadius",
          "must be in (0, 100] m");
  Require(drift.reentry_path_m >= 0.0 && drift.reentry_path_m <= 1e6, "drift.reentryPath",
          "must be in [0, 1e6] m");
  Require(drift.key_spacing_m > 0.0 && drift.key_spacing_m <= 100.0, "drift.keySpacing",
          "must be in (0, 100] m");
  Require(linear_update_m >= 0.0 && linear_update_m <= 100.0, "linearUpdate",
          "must be in [0, 100] m");
  Require(angular_update_rad >= 0.0 && angular_update_rad <= 2.0 * M_PI, "angularUpdate",
          "must be in [0, 2 pi] rad");
  Require(temporal_update_s <= 1e6, "temporalUpdate", "must be at most 1e6 s (negative: off)");
  Require(resample_threshold >= 0.0 && resample_threshold <= 1.0, "resampleThreshold",
          "must be in [0, 1]");
  Require(octomap_height_m > 0.0 && octomap_height_m <= 100.0, "octomapHeight",
          "must be in (0, 100] m");
  Require(max_odometry_step_m > 0.0 && max_odometry_step_m <= 1000.0, "maxOdometryStep",
          "must be in (0, 1000] m");
}

const SettingsTable<MapperOptions>& MapperSettings() {
  // The ranges are MapperOptions::Validate's: some depend on one another (maxUrange <= maxRange).
  static const SettingsTable<MapperOptions> table = [] {
    SettingsTable<MapperOptions> t;
    t.Number(
        "particles", [](auto& o) -> auto& { return o.particles; });
    t.Seed(
        "seed", [](auto& o) -> auto& { return o.seed; });
    t.Number(
        "threads", [](auto& o) -> auto& { return o.threads; });
    t.Number(
        "delta", [](auto& o) -> auto& { return o.delta_m; });
    t.Number(
        "occupancy.hit", [](auto& o) -> auto& { return o.occupancy.hit; });
    t.Number(
        "occupancy.miss", [](auto& o) -> auto& { return o.occupancy.miss; });
    t.Number(
        "occupancy.min", [](auto& o) -> auto& { return o.occupancy.min; });
    t.Number(
        "occupancy.max", [](auto& o) -> auto& { return o.occupancy.max; });
    t.Number(
        "maxRange", [](auto& o) -> auto& { return o.max_range_m; });
    t.Number(
        "maxUrange", [](auto& o) -> auto& { return o.max_usable_range_m; });
    t.Number(
        "rangeMargin", [](auto& o) -> auto& { return o.range_margin_m; });
    t.Choice(
        "beamAngles", [](auto& o) -> auto& { return o.beam_angles; },
        std::vector<std::pair<std::string, BeamAngles>>{{"carmen", BeamAngles::kCarmen},
                                                        {"symmetric", BeamAngles::kSymmetric}});
    t.Custom(
        "laserOffset",
        [](const StrictConfig& cfg, MapperOptions& o) {
          if (cfg.GetString("laserOffset") == "auto")
            o.laser_offset_m.reset();
          else
            o.laser_offset_m = cfg.GetDouble("laserOffset");
        },
        [](const MapperOptions& a, const MapperOptions& b) {
          return a.laser_offset_m == b.laser_offset_m;
        });
    t.Number(
        "sigma", [](auto& o) -> auto& { return o.sigma; });
    t.Number(
        "kernelSize", [](auto& o) -> auto& { return o.kernel_size; });
    t.Number(
        "lstep", [](auto& o) -> auto& { return o.lstep_m; });
    t.Number(
        "astep", [](auto& o) -> auto& { return o.astep_rad; });
    t.Number(
        "iterations", [](auto& o) -> auto& { return o.iterations; });
    t.Number(
        "lsigma", [](auto& o) -> auto& { return o.lsigma; });
    t.Number(
        "ogain", [](auto& o) -> auto& { return o.ogain; });
    t.Number(
        "lskip", [](auto& o) -> auto& { return o.lskip; });
    t.Number(
        "minimumScore", [](auto& o) -> auto& { return o.minimum_score; });
    t.Number(
        "unknownScore", [](auto& o) -> auto& { return o.unknown_score; });
    t.Number(
        "srr", [](auto& o) -> auto& { return o.srr; });
    t.Number(
        "srt", [](auto& o) -> auto& { return o.srt; });
    t.Number(
        "str", [](auto& o) -> auto& { return o.str; });
    t.Number(
        "stt", [](auto& o) -> auto& { return o.stt; });
    t.Number(
        "proposal.samples", [](auto& o) -> auto& { return o.proposal.samples; });
    t.Number(
        "proposal.xyRange", [](auto& o) -> auto& { return o.proposal.xy_range_m; });
    t.Number(
        "proposal.thetaRange", [](auto& o) -> auto& { return o.proposal.theta_range_rad; });
    t.Number(
        "proposal.minBeams", [](auto& o) -> auto& { return o.proposal.min_beams; });
    t.Number(
        "proposal.startSpread", [](auto& o) -> auto& { return o.proposal.start_spread; });
    t.Number(
        "proposal.modePrior", [](auto& o) -> auto& { return o.proposal.mode_prior; });
    t.Flag(
        "proposal.outsideMass", [](auto& o) -> auto& { return o.proposal.outside_mass; });
    t.Number(
        "proposal.outsideMassMargin",
        [](auto& o) -> auto& { return o.proposal.outside_mass_margin; });
    t.Flag(
        "odometryCorrection.enabled",
        [](auto& o) -> auto& { return o.odometry_correction.enabled; });
    t.Number(
        "odometryCorrection.minSigmaXy",
        [](auto& o) -> auto& { return o.odometry_correction.min_sigma_xy_m; });
    t.Number(
        "odometryCorrection.minSigmaTheta",
        [](auto& o) -> auto& { return o.odometry_correction.min_sigma_theta_rad; });
    t.Number(
        "odometryCorrection.window", [](auto& o) -> auto& { return o.odometry_correction.window; });
    t.Number(
        "odometryCorrection.beamStride",
        [](auto& o) -> auto& { return o.odometry_correction.beam_stride; });
    t.Number(
        "odometryCorrection.surfaceGap",
        [](auto& o) -> auto& { return o.odometry_correction.surface_gap; });
    t.Number(
        "odometryCorrection.iterations",
        [](auto& o) -> auto& { return o.odometry_correction.iterations; });
    t.Flag(
        "odometryCalibration.enabled",
        [](auto& o) -> auto& { return o.odometry_calibration.enabled; });
    t.Number(
        "odometryCalibration.window",
        [](auto& o) -> auto& { return o.odometry_calibration.window_m; });
    t.Number(
        "odometryCalibration.prior",
        [](auto& o) -> auto& { return o.odometry_calibration.prior_m; });
    t.Flag(
        "odometryCalibration.scale", [](auto& o) -> auto& { return o.odometry_calibration.scale; });
    t.Flag(
        "drift.enabled", [](auto& o) -> auto& { return o.drift.enabled; });
    t.Number(
        "drift.xy", [](auto& o) -> auto& { return o.drift.xy_per_sqrt_m; });
    t.Number(
        "drift.theta", [](auto& o) -> auto& { return o.drift.theta_per_sqrt_m; });
    t.Number(
        "drift.thetaTurn", [](auto& o) -> auto& { return o.drift.theta_per_sqrt_rad; });
    t.Number(
        "drift.match", [](auto& o) -> auto& { return o.drift.match_scale; });
    t.Number(
        "drift.reentryRadius", [](auto& o) -> auto& { return o.drift.reentry_radius_m; });
    t.Number(
        "drift.reentryPath", [](auto& o) -> auto& { return o.drift.reentry_path_m; });
    t.Number(
        "drift.keySpacing", [](auto& o) -> auto& { return o.drift.key_spacing_m; });
    t.Number(
        "linearUpdate", [](auto& o) -> auto& { return o.linear_update_m; });
    t.Number(
        "angularUpdate", [](auto& o) -> auto& { return o.angular_update_rad; });
    t.Number(
        "temporalUpdate", [](auto& o) -> auto& { return o.temporal_update_s; });
    t.Number(
        "resampleThreshold", [](auto& o) -> auto& { return o.resample_threshold; });
    t.Number(
        "octomapHeight", [](auto& o) -> auto& { return o.octomap_height_m; });
    t.Number(
        "maxOdometryStep", [](auto& o) -> auto& { return o.max_odometry_step_m; });
    t.Choice(
        "trajectoryEstimate", [](auto& o) -> auto& { return o.trajectory_estimate; },
        std::vector<std::pair<std::string, TrajectoryEstimate>>{
            {"mean", TrajectoryEstimate::kMean}, {"sample", TrajectoryEstimate::kSample}});
    return t;
  }();
  return table;
}

MapperOptions LoadMapperOptions(const std::string& config_path,
                                const std::vector<std::string>& sets) {
  return LoadMapperOptions(MapperProfile{}, config_path, sets);
}

MapperOptions LoadMapperOptions(const MapperProfile& profile, const std::string& config_path,
                                const std::vector<std::string>& sets, std::string* merged_yaml) {
  StrictConfig cfg(DefaultMapperConfigYaml(), "mapper/config/default.yaml");
  cfg.SetPrefix(profile.set_prefix);
  if (!profile.yaml.empty()) cfg.MergeText(profile.yaml, profile.name);
  if (!config_path.empty()) cfg.MergeFile(config_path);
  for (const auto& s : sets) cfg.Set(s);

  MapperOptions o;
  MapperSettings().Load(cfg, &o);
  o.Validate([&](const std::string& key) { return cfg.Where(key); });
  if (merged_yaml) *merged_yaml = cfg.Yaml();
  return o;
}

}  // namespace rbpf::mapper
