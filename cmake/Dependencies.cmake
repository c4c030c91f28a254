# Libraries from Debian's packages. scripts/setup installs them; here a
# missing one stops the configuration with the package to install.

find_package(CLI11 CONFIG QUIET)
if(NOT CLI11_FOUND)
  message(FATAL_ERROR "CLI11 not found: run scripts/setup (or apt-get install libcli11-dev)")
endif()

find_path(STB_INCLUDE_DIR stb/stb_image_write.h)
if(NOT STB_INCLUDE_DIR)
  message(FATAL_ERROR "stb not found: run scripts/setup (or apt-get install libstb-dev)")
endif()

find_package(GTest QUIET)
if(NOT GTest_FOUND)
  message(FATAL_ERROR "GoogleTest not found: run scripts/setup (or apt-get install libgtest-dev)")
endif()

find_package(assimp CONFIG QUIET)
if(NOT assimp_FOUND)
  message(FATAL_ERROR "Assimp not found: run scripts/setup (or apt-get install libassimp-dev)")
endif()

find_package(ZLIB QUIET)
if(NOT ZLIB_FOUND)
  message(FATAL_ERROR "zlib not found: run scripts/setup (or apt-get install zlib1g-dev)")
endif()

find_package(nlohmann_json CONFIG QUIET)
if(NOT nlohmann_json_FOUND)
  message(FATAL_ERROR "nlohmann-json not found: run scripts/setup (or apt-get install nlohmann-json3-dev)")
endif()

find_path(TINYOBJLOADER_INCLUDE_DIR tiny_obj_loader.h)
if(NOT TINYOBJLOADER_INCLUDE_DIR)
  message(FATAL_ERROR "tinyobjloader not found: run scripts/setup (or apt-get install libtinyobjloader-dev)")
endif()
