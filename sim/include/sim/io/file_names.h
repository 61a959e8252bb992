#pragma once

#include <string>
#include <string_view>

/// File and folder names made from labels (a scenario's or a sweep's `name:`, a metric path): a
/// label is text from a file, never a path, so it can neither leave the folder it is put in nor
/// name a hidden or special entry.
namespace armsim::sim {

/// `label` with every byte outside [A-Za-z0-9._-] replaced by '_' (so no '/' and no control
/// character survives).
std::string FileSafe(std::string_view label);

/// A folder name for `label` inside a base folder: FileSafe(label), with "", "." and ".." (which
/// would be the base folder itself or its parent) and a leading '.' replaced by '_'. A label of
/// safe characters only ("paper_square", "smoke-1.2") is kept as it is.
std::string SafeFolderName(std::string_view label);

/// Whether a default output may go beside `input` (`<stem>_allan/`, `<stem>_cal.json`): only when
/// it is a regular file in a real folder — not a stream or device (a FIFO, /dev/stdin, which can
/// even lead to a regular file when the shell redirects one, /proc/self/fd/N). Otherwise the
/// command asks for -o.
bool CanPlaceOutputBeside(const std::string& input);

/// Why `path` is not a regular file to open ("not found", "not found (File name too long)", "is a
/// folder, not a file", "is a FIFO
/// (a named pipe), not a file", "is a device, not a file", ...), or empty when it is one. Follows
/// symlinks. A FIFO or a device is refused where a file is meant (a scenario, a model, a
/// calibration): opening a FIFO with no writer blocks for ever, and a device need never end.
std::string NotARegularFile(const std::string& path);

}  // namespace armsim::sim
