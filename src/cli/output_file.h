#pragma once
// Output files are written whole or not at all.

#include <string>

namespace kdtrace {

// Writes data to path + ".part" and renames it to path; on failure removes
// the temporary file and throws std::runtime_error naming the path.
void writeFileAtomically(const std::string& path, const std::string& data);

}  // namespace kdtrace
