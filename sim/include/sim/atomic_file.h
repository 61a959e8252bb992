#pragma once

#include <string>

namespace armsim::sim {

/// Writes `content` to `path` so that a reader never sees a partial file: the bytes go to a
/// temporary file in the same folder, are flushed to disk, and the temporary is renamed over
/// `path`. On any failure the temporary is removed and std::runtime_error names the path and the
/// reason (e.g. "No space left on device"); an existing `path` is then left untouched.
void WriteFileAtomic(const std::string& path, const std::string& content);

/// Shortest text that reads back as exactly `v` ("nan"/"inf" for non-finite values).
std::string FormatDouble(double v);

}  // namespace armsim::sim
