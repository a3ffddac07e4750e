// Write-then-rename helpers: nothing already written is ever half-written.
//
//   io::write_text_atomic("out/summary.json", json.dump(2));
#pragma once

#include <string>

namespace io {

// A temporary name in the same folder as `path` (so rename is atomic).
std::string temporary_path_for(const std::string& path);

// Atomically replaces `path` by `tmp` (std::filesystem::rename); throws on failure.
void commit_file(const std::string& tmp, const std::string& path);

void write_text_atomic(const std::string& path, const std::string& text);

} // namespace io
