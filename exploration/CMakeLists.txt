rbpf_embed_text(explorer_default_yaml_cpp config/default.yaml rbpf::exploration kDefaultExplorerYaml)
rbpf_embed_text(explorer_mapper_yaml_cpp config/mapper.yaml rbpf::exploration kExplorationMapperYaml)

# The decision library: planner, strategies, information gain, entropy, costmap, the OMPL adapter,
# the goal supervisor and the Navigation seam. It must not depend on the simulator (loop/ joins
# the two).
rbpf_library(exploration
  src/entropy.cpp
  src/goal_supervisor.cpp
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
  ${explorer_mapper_yaml_cpp})
target_link_libraries(rbpf_exploration
  PUBLIC rbpf::mapper Eigen3::Eigen
  PRIVATE rbpf::stats $<BUILD_INTERFACE:rbpf_warnings> ompl::ompl)
get_target_property(rbpf_exploration_links rbpf_exploration LINK_LIBRARIES)
if(rbpf_exploration_links MATCHES "rbpf(::|_)sim")
  message(FATAL_ERROR "rbpf::exploration must not link the simulator (rbpf::sim)")
endif()
