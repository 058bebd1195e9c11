// The rnn baseline from its shared library (libmotive_rnn.so, the only code
// with LibTorch), loaded on first use so that every other command starts
// without LibTorch's libraries.
#pragma once

#include "reasoning/methods.h"
#include "reasoning/rnn_baseline.h"

#include <memory>
#include <string>

namespace motive {

/// The environment variable that names the module instead of the default.
inline constexpr char kRnnModuleEnv[] = "MOTIVE_RNN_MODULE";

/// The module LoadRnnMethod loads: $MOTIVE_RNN_MODULE when set; otherwise
/// the first that exists of libmotive_rnn.so in the executable's directory
/// (/proc/self/exe), in ../lib/motive/ from it (where `cmake --install` puts
/// it), and where the build wrote it (for the test programs, which run
/// commands in their own process from another directory).
std::string RnnModulePath();

/// MakeRnnMethod(params) through the module, which is loaded (once, and
/// never unloaded: the methods' code lives in it) on the first call. Throws
/// CommandError naming the module and dlerror() when it cannot be loaded or
/// is not of this build.
std::unique_ptr<GoalMethod> LoadRnnMethod(const RnnParams& params = {});

}  // namespace motive
