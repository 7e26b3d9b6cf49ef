#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace rbpf::mapper {

// How beam i of an n-beam scan without its own geometry (FLASER) gets its angle.
enum class BeamAngles {
  kCarmen,     // -pi/2 + i*step (CARMEN's reader)
  kSymmetric,  // GMapping's carmenconfiguration.cpp: symmetric about 0, no 0-beam for even n
};

// Which pose of the best particle's path rbpf-slam writes for a processed scan.
enum class TrajectoryEstimate {
  kMean,    // the mean of the proposal the pose was drawn from (TrajectoryNode::estimate)
  kSample,  // the drawn pose itself, the one the particle's map was built from
};

// Log-odds cell update, as probabilities (converted with logit). Ranges: 0.5 < hit < 1,
// 0 < miss < 0.5, 0 < min < 0.5 < max < 1.
struct OccupancyOptions {
  double hit;
  double miss;
  double min;
  double max;
};

// The improved proposal of Grisetti et al. 2007 (eq. 16-18).
struct ProposalOptions {
  int samples;        // K >= 7 poses evaluated around the scan-match mode
  double xy_range_m;  // half-width of the sampled box in x and y
  double theta_range_rad;
  int min_beams;        // degenerate-match threshold on valid beams at the mode
  double start_spread;  // scale of the motion-model spread of each particle's search start
  double mode_prior;    // weight of the motion prior in the mode search (0: GMapping's, none)
  bool outside_mass;    // add the motion prior's mass outside the box to η (outsideMass)
  double outside_mass_margin;  // outsideMass counts when the floor is within e^this
                               // (outsideMassMargin)
};

// The calibrated drift covariance beside the particle cloud (mapper/drift.h).
struct DriftOptions {
  bool enabled;               // drift.enabled
  double xy_per_sqrt_m;       // drift.xy: a, σ of position drift per √m driven
  double theta_per_sqrt_m;    // drift.theta: b, σ of heading drift per √m driven
  double theta_per_sqrt_rad;  // drift.thetaTurn: r, σ of heading drift per √rad turned
  double match_scale;         // drift.match: c, the scale of the scan-match covariance
  double reentry_radius_m;    // drift.reentryRadius
  double reentry_path_m;      // drift.reentryPath
  double key_spacing_m;       // drift.keySpacing: path poses kept for re-entry
};

// Every parameter of the mapper. Defaults live once, in mapper/config/default.yaml; each field
// is documented there under its YAML name (given after the field).
struct MapperOptions {
  int particles;                         // particles
  std::uint64_t seed;                    // seed
  int threads;                           // threads (0 = all cores)
  double delta_m;                        // delta
  OccupancyOptions occupancy;            // occupancy.*
  double max_range_m;                    // maxRange
  double max_usable_range_m;             // maxUrange
  double range_margin_m = 1.0;           // rangeMargin
  BeamAngles beam_angles;                // beamAngles: carmen | symmetric
  std::optional<double> laser_offset_m;  // laserOffset (nullopt = from the log's PARAM)
  double sigma;                          // sigma
  int kernel_size;                       // kernelSize
  double lstep_m;                        // lstep
  double astep_rad;                      // astep
  int iterations;                        // iterations
  double lsigma;                         // lsigma
  double ogain;                          // ogain
  int lskip;                             // lskip
  double minimum_score;                  // minimumScore
  double unknown_score;                  // unknownScore
  double srr, srt, str, stt;             // motion model, see motion_model.h
  ProposalOptions proposal;              // proposal.*
  DriftOptions drift;                    // drift.*
  struct OdometryCorrection {
    bool enabled;                // odometryCorrection.enabled
    double min_sigma_xy_m;       // odometryCorrection.minSigmaXy
    double min_sigma_theta_rad;  // odometryCorrection.minSigmaTheta
    int window;                  // odometryCorrection.window
    int beam_stride;             // odometryCorrection.beamStride
    double surface_gap = 0.0;    // odometryCorrection.surfaceGap
    int iterations = 5;          // odometryCorrection.iterations
  } odometry_correction;
  struct OdometryCalibration {
    bool enabled;     // odometryCalibration.enabled
    double window_m;  // odometryCalibration.window
    double prior_m;   // odometryCalibration.prior
    bool scale;       // odometryCalibration.scale
  } odometry_calibration;
  double linear_update_m;     // linearUpdate
  double angular_update_rad;  // angularUpdate
  double temporal_update_s;   // temporalUpdate (< 0: off)
  double resample_threshold;  // resampleThreshold, fraction of particles
  double octomap_height_m;    // octomapHeight
  double max_odometry_step_m =
      5.0;  // maxOdometryStep: a larger jump between laser lines is malformed
  TrajectoryEstimate trajectory_estimate = TrajectoryEstimate::kMean;  // trajectoryEstimate

  // Throws InputError naming the key of the first out-of-range value; `where` (when given) says
  // where a key was set ("--set mapper.srt=1e10: key 'mapper.srt'", as StrictConfig::Where).
  void Validate(const std::function<std::string(const std::string&)>& where = nullptr) const;
};

// The built-in defaults (the text of mapper/config/default.yaml).
const std::string& DefaultMapperConfigYaml();
template <class Options>
class SettingsTable;
// Every key of DefaultMapperConfigYaml() with its member of MapperOptions (the ranges are
// Validate's): loads the options.
const SettingsTable<MapperOptions>& MapperSettings();

// Defaults, then `config_path` (if not empty), then each "key=value" of `sets`. Validated.
// Throws InputError on unknown keys, wrong types and out-of-range values.
MapperOptions LoadMapperOptions(const std::string& config_path,
                                const std::vector<std::string>& sets);

// A profile over the defaults: its YAML text (named `profile_name` in messages) is merged after
// the defaults and before `config_path` and `sets`, and may only set keys the defaults have.
struct MapperProfile {
  std::string yaml;
  std::string name;
  std::string set_prefix;  // how the tool's users write a mapper --set key ("mapper." or "")
};
// With `merged_yaml`: the merged settings as YAML text too (--print-config).
MapperOptions LoadMapperOptions(const MapperProfile& profile, const std::string& config_path,
                                const std::vector<std::string>& sets,
                                std::string* merged_yaml = nullptr);

}  // namespace rbpf::mapper
