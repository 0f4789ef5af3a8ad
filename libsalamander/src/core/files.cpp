#include "salamander/files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace salamander {
namespace {

std::string Quoted(const RunFile& f) { return f.option + " '" + f.path + "'"; }

struct Identity {
  bool exists = false;
  bool char_device = false;
  dev_t dev = 0;
  ino_t ino = 0;
  std::string absolute;  // normalised absolute path (symlinks of existing parents resolved)
};

Identity Identify(const std::string& path) {
  Identity id;
  struct stat st;
  if (::stat(path.c_str(), &st) == 0) {
    id.exists = true;
    id.char_device = S_ISCHR(st.st_mode);
    id.dev = st.st_dev;
    id.ino = st.st_ino;
  }
  std::error_code ec;
  std::filesystem::path p = std::filesystem::absolute(path, ec);
  if (!ec) p = std::filesystem::weakly_canonical(p, ec);
  id.absolute = ec ? path : p.lexically_normal().string();
  return id;
}

bool Same(const Identity& a, const Identity& b) {
  if (a.char_device || b.char_device) return false;
  if (a.exists && b.exists) return a.dev == b.dev && a.ino == b.ino;
  return a.absolute == b.absolute;
}

std::string DirOf(const std::string& path) {
  const auto s = path.rfind('/');
  if (s == std::string::npos) return ".";
  if (s == 0) return "/";
  return path.substr(0, s);
}

void CheckWritable(const RunFile& f) {
  if (f.path.empty()) throw std::invalid_argument(f.option + ": empty path");
  struct stat st;
  const bool exists = ::stat(f.path.c_str(), &st) == 0;
  if (exists && S_ISDIR(st.st_mode))
    throw std::invalid_argument(Quoted(f) + ": is a directory; expected a file to write");
  if (exists && !S_ISREG(st.st_mode)) {  // a device or FIFO: written in place
    if (::access(f.path.c_str(), W_OK) != 0) {
      const int err = errno;
      throw std::invalid_argument(Quoted(f) + ": cannot be written: " + std::strerror(err));
    }
    return;
  }
  if (exists && f.in_place) {
    if (::access(f.path.c_str(), W_OK) != 0) {
      const int err = errno;
      throw std::invalid_argument(Quoted(f) + ": cannot be written: " + std::strerror(err));
    }
    return;
  }
  const std::string dir = DirOf(f.path);
  struct stat ds;
  if (::stat(dir.c_str(), &ds) != 0) {
    const int err = errno;
    throw std::invalid_argument(Quoted(f) + ": directory '" + dir + "' " +
                                (err == ENOENT ? std::string("does not exist") : std::strerror(err)));
  }
  if (!S_ISDIR(ds.st_mode))
    throw std::invalid_argument(Quoted(f) + ": '" + dir + "' is not a directory");
  if (::access(dir.c_str(), W_OK | X_OK) != 0) {
    const int err = errno;
    throw std::invalid_argument(Quoted(f) + ": directory '" + dir + "' is not writable: " + std::strerror(err));
  }
}

[[noreturn]] void WriteError(const std::string& what, const std::string& path, int err) {
  throw std::runtime_error("cannot write " + what + " '" + path + "': " + std::strerror(err));
}

// Writes all bytes to fd; returns 0 or the errno of the first failure.
int WriteAll(int fd, const std::string& bytes) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return errno;
    if (n == 0) return EIO;
    done += static_cast<size_t>(n);
  }
  return 0;
}

}  // namespace

void CheckRunFiles(const std::vector<RunFile>& inputs, const std::vector<RunFile>& outputs) {
  std::vector<std::pair<const RunFile*, Identity>> outs, ins;
  for (const RunFile& f : outputs)
    if (!f.path.empty()) outs.emplace_back(&f, Identify(f.path));
  for (const RunFile& f : inputs)
    if (!f.path.empty()) ins.emplace_back(&f, Identify(f.path));
  for (size_t i = 0; i < outs.size(); ++i) {
    for (size_t j = 0; j < i; ++j)
      if (Same(outs[i].second, outs[j].second))
        throw std::invalid_argument(Quoted(*outs[j].first) + " and " + Quoted(*outs[i].first) +
                                    " are the same file; give each output its own file");
    for (const auto& in : ins)
      if (Same(outs[i].second, in.second))
        throw std::invalid_argument("output " + Quoted(*outs[i].first) + " is the input " + Quoted(*in.first) +
                                    "; writing it would overwrite the input");
  }
  for (const auto& o : outs) CheckWritable(*o.first);
}

void WriteFileAtomically(const std::string& path, const std::string& bytes, const std::string& what) {
  struct stat st;
  const bool exists = ::stat(path.c_str(), &st) == 0;
  if (exists && S_ISDIR(st.st_mode)) WriteError(what, path, EISDIR);
  if (exists && !S_ISREG(st.st_mode)) {
    // A character device or FIFO: there is nothing to replace; write in place.
    const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
    if (fd < 0) WriteError(what, path, errno);
    const int err = WriteAll(fd, bytes);
    const int close_err = ::close(fd) != 0 ? errno : 0;
    if (err || close_err) WriteError(what, path, err ? err : close_err);
    return;
  }
  // Replace the target of a symlink, not the link.
  std::string target = path;
  if (exists) {
    char buf[PATH_MAX];
    if (::realpath(path.c_str(), buf)) target = buf;
  }
  const std::string dir = DirOf(target);
  const std::string base = target.substr(target.rfind('/') == std::string::npos ? 0 : target.rfind('/') + 1);
  std::string tmp = dir + "/." + base + ".tmp.XXXXXX";
  const int fd = ::mkstemp(&tmp[0]);
  if (fd < 0) WriteError(what, path, errno);
  mode_t mode;
  if (exists) {
    mode = st.st_mode & 07777;
  } else {
    const mode_t mask = ::umask(0);
    ::umask(mask);
    mode = 0666 & ~mask;
  }
  int err = ::fchmod(fd, mode) != 0 ? errno : 0;
  if (!err) err = WriteAll(fd, bytes);
  if (!err && ::fsync(fd) != 0 && errno != EINVAL && errno != EROFS) err = errno;
  if (::close(fd) != 0 && !err) err = errno;
  if (!err && ::rename(tmp.c_str(), target.c_str()) != 0) err = errno;
  if (err) {
    ::unlink(tmp.c_str());
    WriteError(what, path, err);
  }
}

}  // namespace salamander
