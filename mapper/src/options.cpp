#include "mapper/options.h"

#include <cmath>

#include "mapper/error.h"
#include "mapper/yaml_config.h"

namespace rbpf::mapper {

extern const char* const kDefaultMapperYaml;  // generated from config/default.yaml

const std::string& DefaultMapperConfigYaml() {
  static const std::string text(kDefaultMapperYaml);
  return text;
}

namespace {

// A key whose value is one of two names: the matching value, or InputError naming the key.
template <class E>
E GetChoice(const StrictConfig& cfg, const std::string& key, const char* a, E value_a,
            const char* b, E value_b) {
  const std::string v = cfg.GetString(key);
  if (v == a) return value_a;
  if (v == b) return value_b;
  throw InputError(cfg.Where(key) + " must be '" + a + "' or '" + b + "', got '" + v + "'");
}

}  // namespace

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
  o.particles = cfg.GetInt("particles");
  o.seed = cfg.GetSeed("seed");
  o.threads = cfg.GetInt("threads");
  o.delta_m = cfg.GetDouble("delta");
  o.occupancy = {cfg.GetDouble("occupancy.hit"), cfg.GetDouble("occupancy.miss"),
                 cfg.GetDouble("occupancy.min"), cfg.GetDouble("occupancy.max")};
  o.max_range_m = cfg.GetDouble("maxRange");
  o.max_usable_range_m = cfg.GetDouble("maxUrange");
  o.range_margin_m = cfg.GetDouble("rangeMargin");
  o.beam_angles = GetChoice(cfg, "beamAngles", "carmen", BeamAngles::kCarmen, "symmetric",
                            BeamAngles::kSymmetric);
  const std::string offset = cfg.GetString("laserOffset");
  if (offset != "auto") o.laser_offset_m = cfg.GetDouble("laserOffset");
  o.sigma = cfg.GetDouble("sigma");
  o.kernel_size = cfg.GetInt("kernelSize");
  o.lstep_m = cfg.GetDouble("lstep");
  o.astep_rad = cfg.GetDouble("astep");
  o.iterations = cfg.GetInt("iterations");
  o.lsigma = cfg.GetDouble("lsigma");
  o.ogain = cfg.GetDouble("ogain");
  o.lskip = cfg.GetInt("lskip");
  o.minimum_score = cfg.GetDouble("minimumScore");
  o.unknown_score = cfg.GetDouble("unknownScore");
  o.srr = cfg.GetDouble("srr");
  o.srt = cfg.GetDouble("srt");
  o.str = cfg.GetDouble("str");
  o.stt = cfg.GetDouble("stt");
  o.proposal = {cfg.GetInt("proposal.samples"),        cfg.GetDouble("proposal.xyRange"),
                cfg.GetDouble("proposal.thetaRange"),  cfg.GetInt("proposal.minBeams"),
                cfg.GetDouble("proposal.startSpread"), cfg.GetDouble("proposal.modePrior"),
                cfg.GetBool("proposal.outsideMass"),   cfg.GetDouble("proposal.outsideMassMargin")};
  o.odometry_correction = {cfg.GetBool("odometryCorrection.enabled"),
                           cfg.GetDouble("odometryCorrection.minSigmaXy"),
                           cfg.GetDouble("odometryCorrection.minSigmaTheta"),
                           cfg.GetInt("odometryCorrection.window"),
                           cfg.GetInt("odometryCorrection.beamStride"),
                           cfg.GetDouble("odometryCorrection.surfaceGap"),
                           cfg.GetInt("odometryCorrection.iterations")};
  o.odometry_calibration = {
      cfg.GetBool("odometryCalibration.enabled"), cfg.GetDouble("odometryCalibration.window"),
      cfg.GetDouble("odometryCalibration.prior"), cfg.GetBool("odometryCalibration.scale")};
  o.linear_update_m = cfg.GetDouble("linearUpdate");
  o.angular_update_rad = cfg.GetDouble("angularUpdate");
  o.temporal_update_s = cfg.GetDouble("temporalUpdate");
  o.resample_threshold = cfg.GetDouble("resampleThreshold");
  o.octomap_height_m = cfg.GetDouble("octomapHeight");
  o.max_odometry_step_m = cfg.GetDouble("maxOdometryStep");
  o.trajectory_estimate = GetChoice(cfg, "trajectoryEstimate", "mean", TrajectoryEstimate::kMean,
                                    "sample", TrajectoryEstimate::kSample);
  o.Validate([&](const std::string& key) { return cfg.Where(key); });
  if (merged_yaml) *merged_yaml = cfg.Yaml();
  return o;
}

}  // namespace rbpf::mapper
