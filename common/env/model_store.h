// Loading MJCF models: each file is compiled once per process and shared read-only (const mjModel) by every
// env instance of that task. MuJoCo 2.2's XML loader keeps global parser state, so loads are serialised under one
// lock; a loaded model is never modified, so using it from many threads needs no lock.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "common/util/status.h"

namespace lcerl::env {

using SharedModel = std::shared_ptr<const mjModel>;

// Compiles `path` (or returns the cached model compiled from it). IOError with MuJoCo's message on failure.
StatusOr<SharedModel> LoadModel(const std::string& path);

// The full path of shipped model `file_name` (e.g. "hopper.xml") in the first of ModelSearchDirs() holding it;
// NotFound naming every path tried otherwise.
StatusOr<std::string> FindShippedModel(const std::string& file_name);

}  // namespace lcerl::env
