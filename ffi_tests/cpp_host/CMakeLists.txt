# The C++ Embree host: builds the default cylinder scene in Embree 4 itself and shades every
# hit through libaniso's C ABI. Two programs from the same sources:
#   cpp_host         links libaniso (find_package(aniso)) and calls its functions;
#   cpp_host_plugin  links nothing of aniso: it dlopen()s libaniso.so and uses aniso_plugin().
cmake_minimum_required(VERSION 3.16)
project(aniso_cpp_host CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(ANISO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

find_package(aniso 0.3 REQUIRED)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)
# --env files: OpenEXR through the OpenEXR library (tiled and scan-line files alike; tinyexr
# 1.0.1 flips the tiles of the files `image` writes), Radiance .hdr through stb_image (Debian's
# libstb-dev: the headers and one library with their implementations).
find_package(OpenEXR 3 REQUIRED CONFIG)
find_path(STB_INCLUDE_DIR stb/stb_image.h REQUIRED)
find_library(STB_LIBRARY stb REQUIRED)

# Embree 4: a system CMake package when there is one, else EMBREE_DIR (the project's own
# provisioning, scripts/provision-embree.sh, passes it).
find_package(embree 4 QUIET CONFIG)
if(TARGET embree)
  set(ANISO_EMBREE embree)
else()
  find_path(EMBREE_INCLUDE_DIR embree4/rtcore.h HINTS "${EMBREE_DIR}/include" "$ENV{EMBREE_DIR}/include" REQUIRED)
  find_library(EMBREE_LIBRARY embree4 HINTS "${EMBREE_DIR}/lib" "$ENV{EMBREE_DIR}/lib" REQUIRED)
  add_library(embree4_imported SHARED IMPORTED)
  set_target_properties(embree4_imported PROPERTIES
    IMPORTED_LOCATION "${EMBREE_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${EMBREE_INCLUDE_DIR}")
  set(ANISO_EMBREE embree4_imported)
endif()

# The sources both programs share, compiled once; api.cpp is compiled per program (linked
# library or plugin table).
add_library(cpp_host_common OBJECT
  direct.cpp embree.cpp environment.cpp main.cpp options.cpp path.cpp png_output.cpp sampling.cpp scene.cpp
  tessellation.cpp tiles.cpp)
function(aniso_host_flags name)
  target_compile_options(${name} PRIVATE -Wall -Wextra -Werror)
  target_include_directories(${name} PRIVATE ${STB_INCLUDE_DIR} $<TARGET_PROPERTY:aniso::aniso,INTERFACE_INCLUDE_DIRECTORIES>)
  if(ANISO_SANITIZE)
    target_compile_options(${name} PRIVATE -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
    target_link_options(${name} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()
aniso_host_flags(cpp_host_common)
target_link_libraries(cpp_host_common PUBLIC ${ANISO_EMBREE} PNG::PNG OpenEXR::OpenEXR ${STB_LIBRARY} Threads::Threads)

function(aniso_host name)
  add_executable(${name} api.cpp)
  aniso_host_flags(${name})
  target_link_libraries(${name} PRIVATE cpp_host_common ${CMAKE_DL_LIBS})
endfunction()

aniso_host(cpp_host)
target_compile_definitions(cpp_host PRIVATE ANISO_HOST_LINKED=1)
target_link_libraries(cpp_host PRIVATE aniso::aniso)

aniso_host(cpp_host_plugin)
