# cmake -DVERSION=x.y.z -DOUT=file -P write-cmake-version.cmake
include(CMakePackageConfigHelpers)
# 0.x releases break compatibility at each minor version.
write_basic_package_version_file("${OUT}" VERSION "${VERSION}" COMPATIBILITY SameMinorVersion)
