#include "export_cmd.h"

#include <cstdio>
#include <filesystem>

#include "exit_codes.h"
#include "sim/io/errors.h"
#include "sim/run/export.h"

namespace armsim::apps {

void AddExportCommand(CLI::App& app, ExportCliState& st) {
  st.command = app.add_subcommand(
      "export",
      "Write a run folder in a standard format: opensim (OpenSense orientation .sto files of the "
      "estimate and the truth, and a .mot of the joint angles), json-lines (each CSV as one JSON "
      "object per row) or csv");
  st.command->add_option("run_dir", st.run_dir, "Run folder written by `armsim run`")->required();
  st.command->add_option("--format", st.format, "Output format")
      ->check(CLI::IsMember({"opensim", "json-lines", "csv"}))
      ->capture_default_str();
  st.command->add_option("-o,--out", st.out, "Folder to write (default: RUN_DIR/export-FORMAT)");
}

int RunExport(const ExportCliState& st) {
  const std::string out =
      st.out.empty() ? (std::filesystem::path(st.run_dir) / ("export-" + st.format)).string()
                     : st.out;
  try {
    const sim::ExportResult r = sim::ExportRun(st.run_dir, *sim::ParseExportFormat(st.format), out);
    std::printf("wrote %s/ (", out.c_str());
    for (std::size_t k = 0; k < r.files.size(); ++k)
      std::printf("%s%s", k ? ", " : "", r.files[k].c_str());
    std::printf("): %zu samples\n", r.rows);
    return kOk;
  } catch (const sim::OutputError& e) {
    std::fprintf(stderr, "armsim export: error: %s\n", e.what());
    return kOutputFailed;
  } catch (const sim::InputError& e) {
    std::fprintf(stderr, "armsim export: error: %s\n", e.what());
    return kBadInput;
  }
}

}  // namespace armsim::apps
