// The overlay commands (app/cmd_overlay.cc): `render`, `export video`, and
// the picture `explain --png` writes.
#pragma once

#include "app/cli.h"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace motive {

/// The `video` subcommand of `export`: `sub` is the subcommand, `run` runs it
/// once parsed (export's runner calls it when export_cmd.got_subcommand(sub)).
struct VideoExportHook {
  CLI::App* sub = nullptr;
  std::function<int()> run;
};
VideoExportHook AddVideoExport(CLI::App& export_cmd, CommandEnv& env);

/// Writes the explanation picture of a segment (explain --png); `run_id` 0:
/// the newest complete run with decisions for the demo. Throws CommandError
/// for a bad request.
void WriteExplanationPng(const std::string& db_path, const std::string& demo, int segment, int64_t run_id,
                         const std::string& png, bool force, CommandEnv& env);

}  // namespace motive
