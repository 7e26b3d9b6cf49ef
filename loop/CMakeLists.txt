# The simulated exploration loop: the decision library (exploration/) driving the simulator (sim/)
# through SimNavigation, and the record of a run (summary.json, entropy.csv, decisions.jsonl,
# the trajectories, the pictures).
rbpf_embed_text(entropy_gp_cpp plots/entropy.gp rbpf::loop kEntropyPlotGp)
rbpf_embed_text(final_gp_cpp plots/final.gp rbpf::loop kFinalPlotGp)

rbpf_library(loop
  src/exploration_run.cpp
  src/run_record.cpp
  src/sim_navigation.cpp
  ${entropy_gp_cpp}
  ${final_gp_cpp})
target_link_libraries(rbpf_loop
  PUBLIC rbpf::exploration rbpf::sim rbpf::mapper Eigen3::Eigen
  PRIVATE rbpf::stats $<BUILD_INTERFACE:rbpf_warnings>)
