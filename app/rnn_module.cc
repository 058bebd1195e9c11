#include "app/rnn_module.h"

#include "app/cli.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <system_error>

namespace motive {
namespace {

namespace fs = std::filesystem;

struct LoadedModule {
  RnnModuleFactory factory = nullptr;
  std::string path;
  std::string error;  ///< why it did not load, when factory is null
};

LoadedModule Load() {
  LoadedModule module;
  module.path = RnnModulePath();
  // RTLD_LOCAL: the module's symbols (LibTorch's among them) stay out of the
  // program's namespace. RTLD_NOW: a broken install fails here, not mid-run.
  void* handle = ::dlopen(module.path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* error = ::dlerror();
    module.error = error ? error : "unknown dlopen error";
    return module;
  }
  void* symbol = ::dlsym(handle, kRnnModuleFactory);
  if (!symbol) {
    const char* error = ::dlerror();
    module.error = error ? error : std::string("no symbol ") + kRnnModuleFactory;
    ::dlclose(handle);
    return module;
  }
  module.factory = reinterpret_cast<RnnModuleFactory>(symbol);
  return module;
}

}  // namespace

std::string RnnModulePath() {
  const char* from_env = std::getenv(kRnnModuleEnv);
  if (from_env && *from_env) return from_env;
  const std::string name = MOTIVE_RNN_MODULE_NAME;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const fs::path beside = ec ? fs::path(name) : exe.parent_path() / name;
  if (fs::exists(beside, ec)) return beside.string();
  // Installed: bin/motive and lib/motive/libmotive_rnn.so (cmake --install).
  if (!exe.empty()) {
    const fs::path installed = (exe.parent_path() / MOTIVE_RNN_MODULE_FROM_BIN / name).lexically_normal();
    if (fs::exists(installed, ec)) return installed.string();
  }
  // The build tree's copy, for a motive run from elsewhere in the build.
  if (fs::exists(MOTIVE_RNN_MODULE_BUILD_PATH, ec)) return MOTIVE_RNN_MODULE_BUILD_PATH;
  return beside.string();
}

std::unique_ptr<GoalMethod> LoadRnnMethod(const RnnParams& params) {
  // Loaded once per process; a failure is final too (the file will not
  // appear mid-run, and every method factory call then fails the same way).
  static const LoadedModule module = Load();
  if (!module.factory)
    throw CommandError("rnn: cannot load the LibTorch module " + module.path + ": " + module.error + " (set " +
                       kRnnModuleEnv + " to libmotive_rnn.so's path)");
  GoalMethod* method = module.factory(kRnnModuleAbi, &params);
  if (!method)
    throw CommandError("rnn: the module " + module.path +
                       " was built from other sources than this program (rebuild both)");
  return std::unique_ptr<GoalMethod>(method);
}

}  // namespace motive
