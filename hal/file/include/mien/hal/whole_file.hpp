// Files are read and written whole. Output: the bytes go to PATH.partial,
// which is renamed to PATH once complete (a reader never sees half a file; a
// failed write leaves nothing behind). Input: the whole file into memory,
// with the reason where it cannot be read. Hosted only.
#pragma once
#include <string>
#include <string_view>

namespace mien::hal {

// false with why = "cannot write PATH" (and the reason where known).
bool write_file_whole(const std::string& path, std::string_view bytes, std::string& why);

enum class FileRead { ok, cannot_open, cannot_read };

// The file's bytes into out. Otherwise cannot_open (missing, unreadable or a
// directory) or cannot_read (an I/O error part way), with why = the reason
// ("No such file or directory", "is a directory", ...).
FileRead read_file_whole(const std::string& path, std::string& out, std::string& why);

}  // namespace mien::hal
