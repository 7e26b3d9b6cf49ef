rbpf_embed_text(default_yaml_cpp config/default.yaml rbpf::mapper kDefaultMapperYaml)
rbpf_embed_text(nees_gp_cpp plots/nees.gp rbpf::mapper kNeesPlotGp)

rbpf_library(mapper
  src/carmen_log.cpp
  src/consistency.cpp
  src/drift.cpp
  src/scan_source.cpp
  src/distance_transform.cpp
  src/gnuplot.cpp
  src/json.cpp
  src/laser_odometry.cpp
  src/laser_scan.cpp
  src/map_io.cpp
  src/motion_model.cpp
  src/occupancy_grid.cpp
  src/odometry_calibration.cpp
  src/octomap_export.cpp
  src/options.cpp
  src/output_dir.cpp
  src/proposal.cpp
  src/rbpf.cpp
  src/relations.cpp
  src/resampling.cpp
  src/scan_matcher.cpp
  src/text.cpp
  src/trajectory_tree.cpp
  src/worker_pool.cpp
  src/yaml_config.cpp
  ${default_yaml_cpp}
  ${nees_gp_cpp})
target_link_libraries(rbpf_mapper
  PUBLIC Eigen3::Eigen yaml-cpp::yaml-cpp nlohmann_json::nlohmann_json
  PRIVATE $<BUILD_INTERFACE:rbpf_warnings> rbpf::stats PNG::PNG Threads::Threads fmt::fmt)
