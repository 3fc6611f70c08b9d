#include "cdik/core/resource_path.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace cdik::core {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> splitPath(const char* value) {
  std::vector<std::string> parts;
  if (value == nullptr) return parts;
  std::stringstream stream(value);
  std::string part;
  while (std::getline(stream, part, ':')) {
    if (!part.empty()) parts.push_back(part);
  }
  return parts;
}

/// The installed share folder beside this library (<prefix>/<libdir>/../share), whatever the prefix it was installed
/// to; empty when there is none (the build tree).
std::string shareDirBesideLibrary() {
#ifdef CDIK_LIB_TO_SHARE_DIR
  Dl_info info{};
  // Any function of this library tells dladdr which file it was loaded from.
  if (dladdr(reinterpret_cast<void*>(&splitPath), &info) == 0 || info.dli_fname == nullptr) return "";
  std::error_code error;
  const fs::path library = fs::canonical(info.dli_fname, error);
  if (error) return "";
  const fs::path share = (library.parent_path() / CDIK_LIB_TO_SHARE_DIR).lexically_normal();
  if (fs::is_directory(share / "cdik_description", error)) return share.string();
#endif
  return "";
}

}  // namespace

std::vector<std::string> packageSearchPath() {
  std::vector<std::string> folders = splitPath(std::getenv("CDIK_PACKAGE_PATH"));
  for (const std::string& prefix : splitPath(std::getenv("AMENT_PREFIX_PATH"))) folders.push_back(prefix + "/share");
  // An install first: an installed library must not pick up a build tree that happens to exist on the machine.
  if (const std::string installed = shareDirBesideLibrary(); !installed.empty()) folders.push_back(installed);
#ifdef CDIK_BUILD_SHARE_DIR
  folders.push_back(CDIK_BUILD_SHARE_DIR);
#endif
#ifdef CDIK_INSTALL_SHARE_DIR
  folders.push_back(CDIK_INSTALL_SHARE_DIR);
#endif
  return folders;
}

std::string resolveResourceUri(const std::string& uri, const std::string& base_dir) {
  const std::string package_scheme = "package://";
  const std::string file_scheme = "file://";
  if (uri.rfind(package_scheme, 0) == 0) {
    const std::string rest = uri.substr(package_scheme.size());
    const std::size_t slash = rest.find('/');
    if (slash == std::string::npos || slash == 0) {
      throw std::runtime_error("resource URI '" + uri + "' has no package name and path");
    }
    const std::string package = rest.substr(0, slash);
    const std::string relative = rest.substr(slash + 1);
    std::string searched;
    for (const std::string& folder : packageSearchPath()) {
      for (const fs::path& candidate : {fs::path(folder) / package / relative, fs::path(folder) / relative}) {
        // The second form accepts a folder that is the package itself (its name ends in the package).
        if (candidate == fs::path(folder) / relative && fs::path(folder).filename() != package) continue;
        if (fs::is_regular_file(candidate)) return candidate.string();
      }
      searched += "\n  " + folder;
    }
    throw std::runtime_error("cannot find '" + uri + "': package '" + package +
                             "' is not in any folder of the search path (CDIK_PACKAGE_PATH, AMENT_PREFIX_PATH/share, "
                             "cdik's share):" +
                             (searched.empty() ? std::string("\n  (empty)") : searched));
  }
  std::string path = uri;
  if (path.rfind(file_scheme, 0) == 0) path = path.substr(file_scheme.size());
  fs::path resolved(path);
  if (resolved.is_relative()) resolved = fs::path(base_dir) / resolved;
  if (!fs::is_regular_file(resolved)) {
    throw std::runtime_error("cannot find '" + uri + "' (looked for " + resolved.string() + ")");
  }
  return resolved.string();
}

}  // namespace cdik::core
