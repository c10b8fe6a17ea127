// facexfer — whole-file reads and atomic (temp file + rename) writes.
#pragma once

#include <string>
#include <string_view>

namespace fx {

//! Reads a whole file into memory. Throws IoError naming the file when it cannot be read.
std::string read_file_bytes(const std::string& path);

//! Writes `data` to `path` atomically: the bytes go to a temporary file in the same folder, which
//! is flushed and then renamed over `path`. A crash or an error leaves either the old file or
//! none, never a partial one — also after `kill -9`. `durable` adds an fsync before the rename so
//! the content also survives a power loss (slower: one disk flush per file). Throws IoError.
void write_file_atomic(const std::string& path, std::string_view data, bool durable = false);

}  // namespace fx
