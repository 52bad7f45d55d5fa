// Output files appear whole or not at all (CONTRACT.md section 1): write to
// a temporary file beside the target, then rename it over the target.
#pragma once

#include <functional>
#include <ostream>
#include <string>

namespace faisceau {

// Calls `write` on a stream to a temporary file beside `path`; on success
// renames it to `path`. If `write` throws, or writing fails, the temporary
// file is removed, `path` is left as it was, and the error propagates
// (an InputError naming `path` when the file system refuses).
void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& write);

}  // namespace faisceau
