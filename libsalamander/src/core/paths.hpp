#pragma once
// File-system helpers shared by the plugin and config lookup (private to the library).
#include <dlfcn.h>
#include <sys/stat.h>

#include <climits>
#include <cstdlib>
#include <string>

namespace salamander::internal {

inline bool IsFile(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

inline std::string Dirname(const std::string& p) {
  auto s = p.rfind('/');
  return s == std::string::npos ? "." : p.substr(0, s);
}

// The file this library was loaded from (libsalamander.so, or the executable it is linked into).
inline std::string ThisLibrary() {
  Dl_info info;
  if (dladdr(reinterpret_cast<void*>(&ThisLibrary), &info) && info.dli_fname) {
    char buf[PATH_MAX];
    if (realpath(info.dli_fname, buf)) return buf;
    return info.dli_fname;
  }
  return "";
}

}  // namespace salamander::internal
