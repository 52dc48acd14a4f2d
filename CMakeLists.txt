cmake_minimum_required(VERSION 3.24)
project(icedem VERSION 0.1.0 LANGUAGES C CXX)

# icedem: discrete element solver for level ice crushing against monopiles.
# Dependencies come from Debian packages here and from modules on clusters.

option(ICEDEM_CUDA "Build the CUDA backend" OFF)
option(ICEDEM_WERROR "Treat warnings in icedem's own code as errors" ON)
option(ICEDEM_TESTS "Build the tests" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# No -march=native: binaries built here run on the GPU machine too, and one
# instruction set keeps the floating-point results the same everywhere.
# No FMA contraction on the host: results equal across builds and ranks.
# -fno-math-errno: sqrt is one instruction with no errno fallback, and an
# unused one is dropped; -fno-trapping-math: floating-point operations may be
# computed ahead of a branch (no program here traps on them). Neither changes
# a result (errno is never read; IEEE operations round the same wherever
# they run); -ffast-math's value-changing parts stay off.
set(ICEDEM_HOST_FP_FLAGS -ffp-contract=off -fno-math-errno -fno-trapping-math)

find_package(MPI REQUIRED COMPONENTS CXX)
set(HDF5_PREFER_PARALLEL ON)
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT HDF5_IS_PARALLEL)
  message(FATAL_ERROR "icedem needs the parallel (MPI) build of HDF5; on Debian: libhdf5-openmpi-dev")
endif()
find_package(toml11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)  # icedem info --json
find_package(OpenMP COMPONENTS CXX)
# Eigen3: the small dense eigenproblems of the damped stability bound
# (src/damped_stability.cpp). METIS is found and reported; the slab
# decomposition does not need it (it is for an unstructured decomposition).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_path(METIS_INCLUDE_DIR metis.h)
find_library(METIS_LIBRARY metis)
message(STATUS "icedem: Eigen3 ${Eigen3_FOUND}, METIS ${METIS_LIBRARY}, parallel HDF5 ${HDF5_VERSION}, MPI ${MPI_CXX_VERSION}")

set(ICEDEM_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wno-unknown-pragmas)
if(ICEDEM_WERROR)
  list(APPEND ICEDEM_WARNINGS -Werror)
endif()

if(ICEDEM_CUDA)
  # Hopper (sm_90) unless told otherwise: -DCMAKE_CUDA_ARCHITECTURES="80;90"
  # for a cluster with A100s and H100s (docs/gpu.md).
  if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
    set(CMAKE_CUDA_ARCHITECTURES 90)
  endif()
  # nvcc is often not on PATH (/usr/local/cuda/bin): take it from
  # -DCMAKE_CUDA_COMPILER, $CUDACXX, PATH or the usual places, in that order.
  if(NOT CMAKE_CUDA_COMPILER AND NOT DEFINED ENV{CUDACXX})
    find_program(ICEDEM_NVCC nvcc HINTS /usr/local/cuda/bin /opt/cuda/bin)
    if(ICEDEM_NVCC)
      set(CMAKE_CUDA_COMPILER ${ICEDEM_NVCC})
    endif()
  endif()
  # nvcc compiles the host half of .cu files with the project's C++ compiler.
  if(NOT CMAKE_CUDA_HOST_COMPILER AND NOT DEFINED ENV{CUDAHOSTCXX})
    set(CMAKE_CUDA_HOST_COMPILER ${CMAKE_CXX_COMPILER})
  endif()
  set(CMAKE_CUDA_RUNTIME_LIBRARY Static)
  enable_language(CUDA)
  set(CMAKE_CUDA_STANDARD 17)
  set(CMAKE_CUDA_STANDARD_REQUIRED ON)
  set(CMAKE_CUDA_EXTENSIONS OFF)
  find_package(CUDAToolkit REQUIRED)
endif()

# Core library: host orchestration, CPU backend, comm (MPI), io (HDF5).
file(GLOB_RECURSE ICEDEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM ICEDEM_SOURCES ${CMAKE_SOURCE_DIR}/src/main.cpp
     ${CMAKE_SOURCE_DIR}/src/cpu/fused_sweep_avx2.cpp)
add_library(icedem_core STATIC ${ICEDEM_SOURCES})
# The fused sweep once more, built for AVX2 (bonds four at a time in 256-bit
# packed doubles; src/cpu/fused_sweep_avx2.cpp says why -fno-weak), chosen
# at run time where the processor has AVX2: the rest of the binary stays
# x86-64 baseline. No -mfma: no contraction, the same bits.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag("-mavx2 -mno-fma -fno-weak" ICEDEM_CXX_HAS_AVX2)
if(ICEDEM_CXX_HAS_AVX2 AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  add_library(icedem_cpu_avx2 OBJECT ${CMAKE_SOURCE_DIR}/src/cpu/fused_sweep_avx2.cpp)
  target_include_directories(icedem_cpu_avx2 PRIVATE ${CMAKE_SOURCE_DIR}/include)
  target_compile_options(icedem_cpu_avx2 PRIVATE ${ICEDEM_WARNINGS} ${ICEDEM_HOST_FP_FLAGS}
                         -mavx2 -mno-fma -fno-weak)
  target_sources(icedem_core PRIVATE $<TARGET_OBJECTS:icedem_cpu_avx2>)
  target_compile_definitions(icedem_core PRIVATE ICEDEM_HAVE_AVX2_SWEEP=1)
  set(ICEDEM_AVX2_SWEEP ON)
else()
  set(ICEDEM_AVX2_SWEEP OFF)
endif()
message(STATUS "icedem: AVX2 build of the CPU sweep ${ICEDEM_AVX2_SWEEP}")
target_include_directories(icedem_core PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_include_directories(icedem_core SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(icedem_core PUBLIC MPI::MPI_CXX ${HDF5_C_LIBRARIES} toml11::toml11)
target_link_libraries(icedem_core PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_options(icedem_core PRIVATE ${ICEDEM_WARNINGS} ${ICEDEM_HOST_FP_FLAGS})
target_compile_definitions(icedem_core PUBLIC ICEDEM_VERSION="${PROJECT_VERSION}")
if(OpenMP_CXX_FOUND)
  target_link_libraries(icedem_core PUBLIC OpenMP::OpenMP_CXX)
endif()

if(ICEDEM_CUDA)
  # CUDA backend: cuda/*.cu only (kernels, launchers, ParticleSystemGPU); no
  # host-heavy headers (toml11, CLI11, HDF5, MPI) reach nvcc.
  file(GLOB ICEDEM_CUDA_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cuda/*.cu)
  add_library(icedem_cuda STATIC ${ICEDEM_CUDA_SOURCES})
  target_include_directories(icedem_cuda PUBLIC ${CMAKE_SOURCE_DIR}/include ${CMAKE_SOURCE_DIR}/cuda)
  set(ICEDEM_CUDA_FLAGS --expt-relaxed-constexpr -lineinfo -Xcompiler=-Wall,-Wextra
                        -Xcompiler=-ffp-contract=off)
  if(ICEDEM_WERROR)
    list(APPEND ICEDEM_CUDA_FLAGS -Werror=all-warnings -Xcompiler=-Werror)
  endif()
  target_compile_options(icedem_cuda PRIVATE ${ICEDEM_CUDA_FLAGS})
  # The physics kernels twice: without FMA contraction (the CPU's arithmetic,
  # the default) and with it (ICEDEM_GPU_FMAD=1); docs/gpu.md.
  set_source_files_properties(${CMAKE_SOURCE_DIR}/cuda/physics_exact.cu PROPERTIES COMPILE_OPTIONS --fmad=false)
  set_source_files_properties(${CMAKE_SOURCE_DIR}/cuda/physics_fma.cu PROPERTIES COMPILE_OPTIONS --fmad=true)
  # ParticleSystemGPU derives from the CPU backend in icedem_core: a cycle of
  # static libraries, which CMake repeats on the link line.
  target_link_libraries(icedem_cuda PUBLIC CUDA::cudart_static $<LINK_ONLY:icedem_core>)
  target_compile_definitions(icedem_core PUBLIC ICEDEM_HAVE_CUDA=1)
  target_link_libraries(icedem_core PUBLIC icedem_cuda)
endif()

add_executable(icedem src/main.cpp)
target_link_libraries(icedem PRIVATE icedem_core CLI11::CLI11)
target_compile_options(icedem PRIVATE ${ICEDEM_WARNINGS} ${ICEDEM_HOST_FP_FLAGS})

# Python for the analysis tools: Debian's interpreter sees Debian's numpy,
# scipy, matplotlib and h5py; a python3 first on PATH may not.
if(EXISTS /usr/bin/python3)
  set(ICEDEM_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with numpy, scipy, matplotlib, h5py")
else()
  find_program(ICEDEM_PYTHON python3 REQUIRED)
endif()

# The GPU launch tuner's cache key names the commit (at configure time) with
# the version: a choice measured for one build is not reused by another.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE ICEDEM_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT ICEDEM_GIT_COMMIT)
  set(ICEDEM_GIT_COMMIT unknown)
endif()
set_property(SOURCE ${CMAKE_SOURCE_DIR}/src/launch_tuning.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             ICEDEM_GIT_COMMIT="${ICEDEM_GIT_COMMIT}")

# `icedem lab` draws its curves with this tool and interpreter (docs/calibration.md).
set_property(SOURCE ${CMAKE_SOURCE_DIR}/src/lab/lab_command.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             ICEDEM_LAB_PLOT="${CMAKE_SOURCE_DIR}/tools/icedem-lab-plot"
             ICEDEM_LAB_PYTHON="${ICEDEM_PYTHON}")

if(ICEDEM_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
