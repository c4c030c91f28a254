#include "cli/output_file.h"

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace kdtrace {

void writeFileAtomically(const std::string& path, const std::string& data) {
  std::string temporary = path + ".part";
  std::ofstream out(temporary, std::ios::binary);
  out.write(data.data(), static_cast<std::streamsize>(data.size()));
  out.close();
  if (!out || std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    throw std::runtime_error(path + ": cannot write the file");
  }
}

}  // namespace kdtrace
