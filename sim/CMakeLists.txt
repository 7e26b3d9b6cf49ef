rbpf_embed_text(world_default_yaml_cpp config/world_default.yaml rbpf::sim kDefaultWorldYaml)

rbpf_library(sim
  src/carmen_writer.cpp
  src/follower.cpp
  src/map_builder.cpp
  src/map_server.cpp
  src/metrics.cpp
  src/render.cpp
  src/robot.cpp
  src/simulator.cpp
  src/world.cpp
  ${world_default_yaml_cpp})
target_link_libraries(rbpf_sim
  PUBLIC rbpf::mapper Eigen3::Eigen yaml-cpp::yaml-cpp
  PRIVATE $<BUILD_INTERFACE:rbpf_warnings> rbpf::stats PNG::PNG)
