#pragma once
// Resolution of the resource URIs found in URDF and scene files.

#include <string>
#include <vector>

namespace cdik::core {

/// Folders searched for `package://<pkg>/...`, in order: every entry of CDIK_PACKAGE_PATH (colon-separated;
/// a folder that contains <pkg>/ or is itself <pkg>), then <each AMENT_PREFIX_PATH entry>/share, then cdik's
/// own share folders, which hold the embedded cdik_description: the one beside the installed libcdik_core.so
/// (any prefix), the build tree's, the configured install prefix's.
std::vector<std::string> packageSearchPath();

/// Turns `package://pkg/rel`, `file:///abs`, an absolute path or a path relative to `base_dir` into an
/// existing file's path. Throws std::runtime_error naming the URI and every place searched when not found.
std::string resolveResourceUri(const std::string& uri, const std::string& base_dir);

}  // namespace cdik::core
