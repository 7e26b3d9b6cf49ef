rbpf_embed_text(study_default_yaml_cpp config/default.yaml rbpf::study kDefaultStudyYaml)
rbpf_embed_text(curves_gp_cpp plots/curves.gp rbpf::study kCurvesPlotGp)
rbpf_embed_text(distance_gp_cpp plots/distance_to_95.gp rbpf::study kDistanceTo95PlotGp)

rbpf_library(study
  src/report.cpp
  src/cluster.cpp
  src/runner.cpp
  src/study.cpp
  ${study_default_yaml_cpp}
  ${curves_gp_cpp}
  ${distance_gp_cpp})
target_link_libraries(rbpf_study
  PUBLIC yaml-cpp::yaml-cpp
  PRIVATE rbpf::exploration rbpf::mapper rbpf::sim rbpf::stats $<BUILD_INTERFACE:rbpf_warnings>)
