#pragma once
/// @file files.hpp  The files a run reads and writes: up-front checks (nothing the user has is
/// overwritten by accident) and atomic writes of the small output files.
#include <string>
#include <vector>

namespace salamander {

/// One file of a run, named by the option that gave it ("--config", "--log", ...).
struct RunFile {
  std::string option;
  std::string path;
  bool in_place = false;  ///< an output written in place (a log), not through a temporary file
};

/// Checks, before a run starts, that
///  - no two outputs name the same file and no output names an input: existing files are
///    compared by device and inode, files not yet there by normalised absolute path;
///    character devices (/dev/null, /dev/full) are exempt;
///  - every output can be written: it is not a directory, and its directory exists, is a
///    directory and is writable (an existing file written in place must itself be writable).
/// @throws std::invalid_argument naming the options, the paths and the reason.
void CheckRunFiles(const std::vector<RunFile>& inputs, const std::vector<RunFile>& outputs);

/// Writes `bytes` to `path` through a temporary file in the same directory and rename(), so a
/// reader never sees a half-written file and a failed write leaves the old file. An existing
/// path that is not a regular file (a character device such as /dev/null, a FIFO) is written in
/// place. Every write, flush and close error is reported; `what` names the output in the
/// message (e.g. "--summary-json"). @throws std::runtime_error "cannot write WHAT 'PATH': reason".
void WriteFileAtomically(const std::string& path, const std::string& bytes, const std::string& what);

}  // namespace salamander
