// Writing export files so that a failure never leaves half of them: each
// file is written beside its target under a temporary name of its own, and
// only when every one is written are they renamed into place. A full disk
// or the file-size limit is said in a person's words ("disk full while
// writing F (No space left on device): nothing was written").
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace motive {

/// Files written together or not at all.
class OutputFiles {
 public:
  /// `force`: replace existing files; `create_folders`: make missing parent
  /// folders (removed again when the write fails).
  explicit OutputFiles(bool force, bool create_folders = false) : force_(force), create_folders_(create_folders) {}

  /// Adds a file. Throws std::runtime_error naming it when it exists and
  /// `force` is off, or when its folder does not exist and may not be made.
  OutputFiles& Add(const std::string& path, std::string bytes);

  /// Writes every file added. On failure nothing is left behind (no
  /// temporary, no new folder, no target changed) and std::runtime_error
  /// says which file failed and why.
  void Write();

 private:
  bool force_;
  bool create_folders_;
  std::vector<std::pair<std::string, std::string>> files_;
};

/// Writes `bytes` to `path` (created or truncated), checking every write.
/// On failure the file is removed and std::runtime_error names it and the
/// cause.
void WriteWholeFile(const std::string& path, std::string_view bytes);

/// Writes `text` to `path`; refuses to overwrite an existing file unless
/// `force`. All or nothing (OutputFiles).
void WriteOutputFile(const std::string& path, const std::string& text, bool force);

}  // namespace motive
