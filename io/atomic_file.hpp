// Write-then-rename helpers: nothing already written is ever half-written.
//
//   io::write_text_atomic("out/summary.json", json.dump(2));
//
// Every failure (disk full, file too large, permission denied, missing
// folder) throws io::WriteError naming the final path and the system's
// reason, and leaves no temporary file behind. A file written into the run's
// output folder is listed in its manifest first (io/output_folder.hpp).
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace io {

// A failed write of an output file; what() names the file and the reason.
struct WriteError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// A temporary name in the same folder as `path` (so rename is atomic).
std::string temporary_path_for(const std::string& path);

// Atomically replaces `path` by `tmp` (fsync, then rename); throws WriteError
// on failure.
void commit_file(const std::string& tmp, const std::string& path);

// Writes `size` bytes to a temporary file beside `path` with POSIX calls
// (so errno is the reason reported), fsyncs and renames it to `path`.
// Throws WriteError("<path>: <what failed>: <strerror>"); the temporary is
// removed on every failure.
void write_bytes_atomic(const std::string& path, const void* data, std::size_t size);

void write_text_atomic(const std::string& path, const std::string& text);

} // namespace io
