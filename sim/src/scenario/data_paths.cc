#include "sim/scenario/data_paths.h"

#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "scenario/yaml_reader.h"

#ifndef ARMSIM_SOURCE_DIR
#define ARMSIM_SOURCE_DIR ""
#endif
#ifndef ARMSIM_INSTALL_DATADIR
#define ARMSIM_INSTALL_DATADIR ""
#endif

namespace armsim::sim {
namespace fs = std::filesystem;
using yaml_reader::Exists;

namespace {

/// Shipped data: the source tree this binary was built from, else <exe>/../share/armsim (an
/// installed tree, wherever it was installed), else the configured install prefix.
fs::path DataFile(const fs::path& in_source, const fs::path& installed) {
  const std::string src_dir = ARMSIM_SOURCE_DIR;
  if (!src_dir.empty() && Exists(fs::path(src_dir) / in_source))
    return fs::path(src_dir) / in_source;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path rel = exe.parent_path().parent_path() / "share" / "armsim" / installed;
    if (Exists(rel)) return rel;
  }
  return fs::path(ARMSIM_INSTALL_DATADIR) / "armsim" / installed;
}

}  // namespace

std::string PresetDir() {
  if (const char* env = std::getenv("ARMSIM_PRESETS"); env && *env) return env;
  return DataFile("sim/presets", "presets").string();
}

std::string DefaultModelPath() {
  if (const char* env = std::getenv("ARMSIM_MODEL"); env && *env) return env;
  return DataFile("models/arm.xml", "models/arm.xml").string();
}

}  // namespace armsim::sim
