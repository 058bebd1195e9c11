#include "exporters/output_files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace motive {
namespace {

namespace fs = std::filesystem;

bool NoSpace(int error) { return error == ENOSPC || error == EFBIG || error == EDQUOT; }

[[noreturn]] void ThrowWriteError(const std::string& path, int error) {
  const std::string cause = error == EFBIG ? "the file-size limit was reached" : std::strerror(error);
  if (NoSpace(error)) throw std::runtime_error("disk full while writing " + path + " (" + cause + "): nothing was written");
  throw std::runtime_error(path + ": cannot be written (" + cause + "): nothing was written");
}

/// Writes all of `bytes` to `fd` and closes it; errno of the failure, or 0.
int WriteAndClose(int fd, std::string_view bytes) {
  int error = 0;
  for (size_t done = 0; done < bytes.size() && error == 0;) {
    const ssize_t wrote = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (wrote < 0 && errno == EINTR) continue;
    if (wrote < 0) error = errno;
    else if (wrote == 0) error = ENOSPC;
    else done += static_cast<size_t>(wrote);
  }
  if (::close(fd) != 0 && error == 0) error = errno;
  return error;
}

/// A new file beside `target`, named target.XXXXXX.part, with the
/// permissions an ordinary new file gets; its name is returned.
std::string WriteTemporaryBeside(const std::string& target, std::string_view bytes) {
  std::string temporary = target + ".XXXXXX.part";
  const int fd = ::mkstemps(temporary.data(), 5);
  if (fd < 0) ThrowWriteError(target, errno);
  // mkstemp makes the file 0600; an export is the user's ordinary file.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  int error = ::fchmod(fd, 0666 & ~mask) != 0 ? errno : 0;
  if (error == 0) {
    error = WriteAndClose(fd, bytes);
  } else {
    ::close(fd);
  }
  if (error != 0) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    ThrowWriteError(target, error);
  }
  return temporary;
}

}  // namespace

OutputFiles& OutputFiles::Add(const std::string& path, std::string bytes) {
  if (path.empty()) throw std::runtime_error("no output file given (-o FILE)");
  std::error_code ec;
  if (fs::exists(path, ec) && !force_) throw std::runtime_error(path + ": exists; use --force to overwrite it");
  if (fs::is_directory(path, ec)) throw std::runtime_error(path + ": is a folder");
  const fs::path parent = fs::path(path).parent_path();
  if (!create_folders_ && !parent.empty() && !fs::is_directory(parent, ec))
    throw std::runtime_error(path + ": folder " + parent.string() + " does not exist");
  files_.emplace_back(path, std::move(bytes));
  return *this;
}

void OutputFiles::Write() {
  std::vector<fs::path> made_folders;  // outermost first
  std::vector<std::string> temporaries;
  const auto discard = [&] {
    std::error_code ignored;
    for (const auto& t : temporaries) fs::remove(t, ignored);
    for (auto it = made_folders.rbegin(); it != made_folders.rend(); ++it) fs::remove(*it, ignored);  // only if empty
  };
  try {
    for (const auto& [path, bytes] : files_) {
      if (create_folders_) {
        std::vector<fs::path> missing;
        std::error_code ec;
        for (fs::path p = fs::path(path).parent_path(); !p.empty() && !fs::exists(p, ec); p = p.parent_path())
          missing.push_back(p);
        for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
          if (!fs::create_directory(*it, ec) && ec)
            throw std::runtime_error(it->string() + ": cannot make the folder (" + ec.message() + "): nothing was written");
          made_folders.push_back(*it);
        }
      }
      temporaries.push_back(WriteTemporaryBeside(path, bytes));
    }
    for (size_t i = 0; i < files_.size(); ++i) {
      std::error_code ec;
      fs::rename(temporaries[i], files_[i].first, ec);
      if (ec) throw std::runtime_error(files_[i].first + ": cannot be written (" + ec.message() + ")");
      temporaries[i].clear();
    }
  } catch (...) {
    discard();
    throw;
  }
}

void WriteWholeFile(const std::string& path, std::string_view bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) ThrowWriteError(path, errno);
  if (const int error = WriteAndClose(fd, bytes); error != 0) {
    std::error_code ignored;
    fs::remove(path, ignored);
    ThrowWriteError(path, error);
  }
}

void WriteOutputFile(const std::string& path, const std::string& text, bool force) {
  OutputFiles(force).Add(path, text).Write();
}

}  // namespace motive
