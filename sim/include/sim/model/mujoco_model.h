#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <string>

/// Owning handles for MuJoCo's model and data, and the error hooks that keep MuJoCo from
/// prompting on the terminal.
namespace armsim::sim {

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using DataPtr = std::unique_ptr<mjData, MjDataDeleter>;

/// Installs mju_user_error (throws std::runtime_error) and mju_user_warning (ignored: MuJoCo's
/// warnings are counted in mjData). Idempotent; called by LoadModel.
void InstallMujocoErrorHandlers();

/// Loads and compiles an MJCF file. Throws std::runtime_error "PATH: <MuJoCo's message>" when the
/// file is missing or does not compile.
ModelPtr LoadModel(const std::string& path);

DataPtr MakeData(const mjModel* m);

/// Id of a named object, or throws std::runtime_error naming the kind and the name.
int RequireId(const mjModel* m, mjtObj type, const std::string& name);

}  // namespace armsim::sim
