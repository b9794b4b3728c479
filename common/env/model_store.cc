#include "common/env/model_store.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>

#include "common/env/registry.h"

namespace lcerl::env {

namespace {

std::mutex& LoadMutex() {
  static std::mutex mu;
  return mu;
}

std::map<std::string, SharedModel>& Cache() {
  static std::map<std::string, SharedModel> cache;
  return cache;
}

std::string ExecutableDir() {
  std::error_code ec;
  std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  return exe.parent_path().string();
}

}  // namespace

std::vector<std::string> ModelSearchDirs() {
  // An explicit LCERL_MODEL_DIR wins alone: silently falling back to another copy would hide a wrong setting.
  if (const char* dir = std::getenv("LCERL_MODEL_DIR"); dir != nullptr && *dir != '\0') return {dir};
  std::string exe_dir = ExecutableDir();
  if (exe_dir.empty()) return {};
  return {(std::filesystem::path(exe_dir) / ".." / "share" / "lcerl" / "models").lexically_normal().string()};
}

StatusOr<std::string> FindShippedModel(const std::string& file_name) {
  std::string tried;
  for (const std::string& dir : ModelSearchDirs()) {
    std::filesystem::path candidate = std::filesystem::path(dir) / file_name;
    std::error_code ec;
    if (std::filesystem::is_regular_file(candidate, ec)) return candidate.string();
    tried += (tried.empty() ? "" : ", ") + candidate.string();
  }
  return Status::NotFound("model file " + file_name + " not found; tried: " + (tried.empty() ? "(none)" : tried) +
                          " (set LCERL_MODEL_DIR to the directory holding the lcerl models)");
}

StatusOr<SharedModel> LoadModel(const std::string& path) {
  std::error_code ec;
  std::string key = std::filesystem::weakly_canonical(path, ec).string();
  if (ec) key = path;
  std::lock_guard<std::mutex> lock(LoadMutex());
  auto it = Cache().find(key);
  if (it != Cache().end()) return it->second;
  if (!std::filesystem::is_regular_file(key, ec)) return Status::NotFound("model file " + path + " does not exist");
  char error[1024] = {0};
  mjModel* model = mj_loadXML(key.c_str(), nullptr, error, sizeof(error));
  if (model == nullptr) return Status::IOError("cannot load model " + path + ": " + error);
  SharedModel shared(model, [](const mjModel* m) { mj_deleteModel(const_cast<mjModel*>(m)); });
  Cache().emplace(key, shared);
  return shared;
}

}  // namespace lcerl::env
