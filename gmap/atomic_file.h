// Output files appear whole or not at all (docs/cli.md): each is
// written to a new temporary file beside its target (mkstemp: created
// exclusively, never through a planted link), then renamed over the
// target. A symbolic link is followed and its target replaced, the link
// kept. A special file (a device, a FIFO), and "-" (standard output), is
// written directly, once the whole output is computed. A temporary file is removed on every error and
// on SIGINT, SIGTERM and SIGHUP; a file-size limit (SIGXFSZ) is a write
// error, not a kill. An input of the run is never overwritten.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace faisceau {

struct OutputFile {
  std::string path;
  std::function<void(std::ostream&)> write;
};

// Writes every file, then renames them in order (so the last appears last:
// a scene file after its meshes). If a `write` throws or a write fails,
// no file is left: the temporary ones removed, the ones renamed already
// removed too. Errors: InputError (exit 2) for a target that cannot be one
// (a folder, an input of this run, a missing folder), OutputError (exit 1)
// naming the target when writing fails (no permission, disk full, EFBIG).
void write_files_atomically(const std::vector<OutputFile>& files);

inline void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  write_files_atomically({{path, write}});
}

}  // namespace faisceau
