#include "io/durable_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <system_error>

namespace icedem::app {

namespace fs = std::filesystem;

void syncPath(const fs::path& p) {
  const int fd = ::open(p.c_str(), O_RDONLY);
  if (fd < 0 || ::fsync(fd) != 0) {
    const std::string err = std::strerror(errno);
    if (fd >= 0) ::close(fd);
    throw std::runtime_error("cannot fsync " + p.string() + ": " + err);
  }
  ::close(fd);
}

void copyFileDurably(const fs::path& from, const fs::path& to) {
  fs::path tmp = to;
  tmp += ".tmp";
  std::error_code ec;
  fs::copy_file(from, tmp, fs::copy_options::overwrite_existing, ec);
  if (ec) {
    throw std::runtime_error("cannot copy " + from.string() + " to " + tmp.string() + ": " +
                             ec.message());
  }
  syncPath(tmp);
  fs::rename(tmp, to, ec);
  if (ec) {
    throw std::runtime_error("cannot rename " + tmp.string() + " to " + to.string() + ": " +
                             ec.message());
  }
  syncPath(to.parent_path().empty() ? fs::path(".") : to.parent_path());
}

}  // namespace icedem::app
