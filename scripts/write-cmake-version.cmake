# cmake -DVERSION=x.y.z -DOUT=file -P write-cmake-version.cmake
include(CMakePackageConfigHelpers)
# The C ABI only grows within an ABI version (docs/c-abi.md, "Versions"): a 0.x package serves
# every request for an earlier 0.y. A new ABI version starts a new major version.
write_basic_package_version_file("${OUT}" VERSION "${VERSION}" COMPATIBILITY SameMajorVersion)
