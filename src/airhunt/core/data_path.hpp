#pragma once
/// @file
/// Where the project's data files (prompts, the simulated VLM's affinity table) are found at run
/// time, so that an installed `airhunt` keeps working once its source tree is moved away
/// (issue 23). In this order:
///  1. the directory given to SetDataDirectory() (the CLI's --data-dir flag or the AIRHUNT_DATA
///     environment variable; the library itself reads no environment);
///  2. `<directory of the running executable>/../share/airhunt`, the layout `cmake --install`
///     makes, when it exists;
///  3. the source tree's data/ (a build run from the tree: build/bin/airhunt, the tests), when it
///     exists;
///  4. otherwise the path of step 2, so that a missing file's error names where it was looked for.

#include <string>
#include <string_view>

namespace airhunt {

/// Overrides the data directory for the rest of the process ("" restores the search). Meant to
/// be called once by main() before any work starts: the one process-wide setting of the library,
/// since the data files are read deep inside the episode (the affinity table) and the CLI is the
/// only place that knows the user's choice. Thread-safe.
void SetDataDirectory(std::string directory);

/// The data directory by the rules above (without a trailing slash).
[[nodiscard]] std::string DataDirectory();

/// DataDirectory() + "/" + relative, e.g. DataFilePath("affinity/affinity.yaml").
[[nodiscard]] std::string DataFilePath(std::string_view relative);

}  // namespace airhunt
