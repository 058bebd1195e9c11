// The one exception type of store/: any SQLite failure, or a project file
// that cannot be used. Its kind tells a command what went wrong in words a
// person acts on (the disk is full, the file is read-only) without parsing
// the message.
#pragma once

#include <stdexcept>
#include <string>

namespace motive {

struct StoreError : std::runtime_error {
  enum class Kind {
    kOther,     ///< anything else (a bug, a foreign file, a newer schema, ...)
    kDiskFull,  ///< no space left, a quota, or the process's file-size limit
    kReadOnly,  ///< the file, its folder or the file system cannot be written
    kIo,        ///< the operating system failed a read or write
    kCorrupt,   ///< the file is damaged or not a database
  };

  explicit StoreError(const std::string& what, Kind kind = Kind::kOther, int system_errno = 0)
      : std::runtime_error(what), kind_(kind), system_errno_(system_errno) {}

  Kind kind() const { return kind_; }
  /// The operating system's errno behind the failure, 0 when none is known.
  int system_errno() const { return system_errno_; }
  /// A full disk or a failed write: the command's changes were rolled back.
  bool write_failed() const { return kind_ == Kind::kDiskFull || kind_ == Kind::kIo; }

 private:
  Kind kind_;
  int system_errno_;
};

}  // namespace motive
