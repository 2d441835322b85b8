cmake_minimum_required(VERSION 3.25)
project(wetgran VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Portable by default: x86-64-v2 runs on any x86-64 machine of the last decade. WETGRAN_NATIVE=ON
# tunes for the build machine (local benchmarks only, never CI artifacts).
option(WETGRAN_NATIVE "Compile with -march=native" OFF)
option(WETGRAN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(WETGRAN_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ON)

add_compile_options(-Wall -Wextra)
# The contact law is vectorised by the compiler only if sqrt need not set errno (a branch to libm
# for a negative argument) and comparisons may be if-converted (no trapping FP): the code never
# reads errno nor unmasks FP exceptions. Neither flag changes a single result bit (no
# reassociation, unlike -ffast-math). docs/performance.md.
add_compile_options(-fno-math-errno -fno-trapping-math)
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-O3)
  if(WETGRAN_NATIVE)
    add_compile_options(-march=native)
  elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    add_compile_options(-march=x86-64-v2)
  endif()
endif()
if(WETGRAN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenMP REQUIRED)

add_subdirectory(src)

include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(WETGRAN_BENCHMARKS)
  add_subdirectory(bench)
endif()

install(TARGETS wetgran RUNTIME DESTINATION bin)
# The sweep and analysis tools (`wetgran sweep`, `wetgran analyze` exec /usr/bin/python3 on them).
install(DIRECTORY python/ DESTINATION share/wetgran/python
        PATTERN "__pycache__" EXCLUDE PATTERN "*.pyc" EXCLUDE)
install(DIRECTORY workflow/ DESTINATION share/wetgran/workflow)
