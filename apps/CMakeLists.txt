# The `armsim` command: one *_cmd.cc per subcommand, each parsing its options, calling the
# libraries and printing (docs/architecture.md).
add_executable(armsim
  armsim.cc
  allan_cmd.cc
  calibrate_cmd.cc
  export_cmd.cc
  provenance_cmds.cc
  regress.cc
  render_cmd.cc
  seed_study.cc
  sweep_cmd.cc
  track_cmd.cc)
target_link_libraries(armsim PRIVATE armsim::render armsim::sim CLI11::CLI11)
armsim_warnings(armsim)
