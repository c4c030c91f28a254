# Libraries from Debian's packages. scripts/setup installs them; here a
# missing one stops the configuration, naming the package to install.

function(require_found found name package)
  if(NOT ${found})
    message(FATAL_ERROR "${name} not found: run scripts/setup (or apt-get install ${package})")
  endif()
endfunction()

find_package(CLI11 CONFIG QUIET)
require_found(CLI11_FOUND CLI11 libcli11-dev)
find_package(GTest QUIET)
require_found(GTest_FOUND GoogleTest libgtest-dev)
find_package(assimp CONFIG QUIET)
require_found(assimp_FOUND Assimp libassimp-dev)
find_package(ZLIB QUIET)
require_found(ZLIB_FOUND zlib zlib1g-dev)
find_package(nlohmann_json CONFIG QUIET)
require_found(nlohmann_json_FOUND nlohmann-json nlohmann-json3-dev)
find_path(STB_INCLUDE_DIR stb/stb_image_write.h)
require_found(STB_INCLUDE_DIR stb libstb-dev)
find_path(TINYOBJLOADER_INCLUDE_DIR tiny_obj_loader.h)
require_found(TINYOBJLOADER_INCLUDE_DIR tinyobjloader libtinyobjloader-dev)
