rbpf_embed_text(explorer_default_yaml_cpp config/default.yaml rbpf::exploration kDefaultExplorerYaml)
rbpf_embed_text(explorer_mapper_yaml_cpp config/mapper.yaml rbpf::exploration kExplorationMapperYaml)
rbpf_embed_text(entropy_gp_cpp plots/entropy.gp rbpf::exploration kEntropyPlotGp)
rbpf_embed_text(final_gp_cpp plots/final.gp rbpf::exploration kFinalPlotGp)

add_library(rbpf_exploration
  src/entropy.cpp
  src/explorer.cpp
  src/goal_supervisor.cpp
  src/run_record.cpp
  src/frontier.cpp
  src/information_gain.cpp
  src/navigation.cpp
  src/options.cpp
  src/navigation_grid.cpp
  src/ompl_path_planner.cpp
  src/planner.cpp
  src/strategy.cpp
  src/strategy_registry.cpp
  src/streaming.cpp
  src/suggest.cpp
  ${explorer_default_yaml_cpp}
  ${explorer_mapper_yaml_cpp}
  ${entropy_gp_cpp}
  ${final_gp_cpp})
add_library(rbpf::exploration ALIAS rbpf_exploration)
set_target_properties(rbpf_exploration PROPERTIES EXPORT_NAME exploration)
target_include_directories(rbpf_exploration PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(rbpf_exploration
  PUBLIC rbpf::mapper rbpf::sim Eigen3::Eigen
  PRIVATE rbpf::stats $<BUILD_INTERFACE:rbpf_warnings> ompl::ompl)
