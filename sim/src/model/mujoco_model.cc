#include "sim/model/mujoco_model.h"

#include <array>
#include <filesystem>
#include <mutex>
#include <stdexcept>

#include "sim/io/file_names.h"
#include "sim/io/one_line.h"

namespace armsim::sim {
namespace {

void ThrowingError(const char* msg) { throw std::runtime_error(std::string("MuJoCo: ") + msg); }
void IgnoreWarning(const char*) {}

const char* ObjName(mjtObj type) {
  switch (type) {
    case mjOBJ_BODY:
      return "body";
    case mjOBJ_JOINT:
      return "joint";
    case mjOBJ_SITE:
      return "site";
    case mjOBJ_SENSOR:
      return "sensor";
    default:
      return "object";
  }
}

}  // namespace

void InstallMujocoErrorHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = ThrowingError;
    mju_user_warning = IgnoreWarning;
  });
}

ModelPtr LoadModel(const std::string& path) {
  InstallMujocoErrorHandlers();
  if (const std::string why = NotARegularFile(path); !why.empty())
    throw std::runtime_error(path + ": model file " + why);
  std::array<char, 1000> error{};
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error.data(), static_cast<int>(error.size()));
  if (m == nullptr) {
    // MuJoCo's message is lines of its parser's: one line, parts joined by "; "
    std::string msg = error.data();
    while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' ')) msg.pop_back();
    for (std::size_t i; (i = msg.find('\n')) != std::string::npos;) msg.replace(i, 1, "; ");
    throw std::runtime_error(path + ": " + msg);
  }
  return ModelPtr(m);
}

DataPtr MakeData(const mjModel* m) {
  mjData* d = mj_makeData(m);
  if (d == nullptr) throw std::runtime_error("MuJoCo: could not allocate mjData");
  return DataPtr(d);
}

int RequireId(const mjModel* m, mjtObj type, const std::string& name) {
  int id = mj_name2id(m, type, name.c_str());
  if (id < 0)
    throw std::runtime_error(std::string("model has no ") + ObjName(type) + " " + Quoted(name));
  return id;
}

}  // namespace armsim::sim
