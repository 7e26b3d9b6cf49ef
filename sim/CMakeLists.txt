rbpf_embed_text(world_default_yaml_cpp config/world_default.yaml rbpf::sim kDefaultWorldYaml)

add_library(rbpf_sim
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
add_library(rbpf::sim ALIAS rbpf_sim)
set_target_properties(rbpf_sim PROPERTIES EXPORT_NAME sim)
target_include_directories(rbpf_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(rbpf_sim
  PUBLIC rbpf::mapper Eigen3::Eigen yaml-cpp::yaml-cpp
  PRIVATE $<BUILD_INTERFACE:rbpf_warnings> PNG::PNG)
