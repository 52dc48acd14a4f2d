find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests: each law against an analytic value (label unit).
file(GLOB ICEDEM_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(unit_tests ${ICEDEM_UNIT_TESTS})
target_link_libraries(unit_tests PRIVATE icedem_core GTest::gtest GTest::gtest_main)
target_compile_options(unit_tests PRIVATE ${ICEDEM_WARNINGS} ${ICEDEM_HOST_FP_FLAGS})
# Tests read the shipped inputs and docs: ICEDEM_SOURCE_DIR "/inputs/...".
target_compile_definitions(unit_tests PRIVATE ICEDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_include_directories(unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # test_support.hpp, store_compare.hpp
gtest_discover_tests(unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# Analysis tools (Python, Debian's numpy/scipy/matplotlib/h5py). ICEDEM_BINARY:
# test_icedem_histories.py runs a short case with the binary under test.
add_test(NAME analysis_tools
         COMMAND ${ICEDEM_PYTHON} -m unittest discover -s ${CMAKE_SOURCE_DIR}/tests/analysis)
set_tests_properties(analysis_tools PROPERTIES LABELS unit
                     ENVIRONMENT "ICEDEM_BINARY=$<TARGET_FILE:icedem>;OMP_NUM_THREADS=1")

# icedem info --json: JSON whatever the case name holds (a quote, a backslash).
add_test(NAME info_json COMMAND ${ICEDEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/app/info_json.py
                                $<TARGET_FILE:icedem> ${CMAKE_CURRENT_SOURCE_DIR}/cases/tiny.toml)
set_tests_properties(info_json PROPERTIES LABELS unit)

# MPI tests: one binary registered at 1, 2 and 3 ranks.
set(ICEDEM_MPIRUN ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG})
set(ICEDEM_MPIFLAGS --allow-run-as-root --oversubscribe --bind-to none)
add_executable(mpi_tests mpi/mpi_main.cpp mpi/test_slab_exchange.cpp mpi/test_sheet_at_rest.cpp
                         mpi/test_energy_conservation.cpp mpi/test_rebuild_schedule.cpp
                         mpi/test_fused_forces.cpp)
target_link_libraries(mpi_tests PRIVATE icedem_core GTest::gtest)
target_include_directories(mpi_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # store_compare.hpp
target_compile_options(mpi_tests PRIVATE ${ICEDEM_WARNINGS} ${ICEDEM_HOST_FP_FLAGS})
target_compile_definitions(mpi_tests PRIVATE ICEDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
foreach(np 1 2 3)
  add_test(NAME mpi_slab_exchange_np${np}
           COMMAND ${ICEDEM_MPIRUN} ${np} ${ICEDEM_MPIFLAGS} $<TARGET_FILE:mpi_tests>)
  set_tests_properties(mpi_slab_exchange_np${np} PROPERTIES LABELS mpi PROCESSORS ${np}
                       ENVIRONMENT OMP_NUM_THREADS=1)
endforeach()

# Whole-history equality across rank counts, bit for bit (h5diff, no tolerance).
add_test(NAME mpi_history_equality
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/history_equality.sh $<TARGET_FILE:icedem>
                 ${CMAKE_CURRENT_SOURCE_DIR}/cases/mpi_small.toml ${CMAKE_CURRENT_BINARY_DIR}/history_equality)
set_tests_properties(mpi_history_equality PROPERTIES LABELS "mpi;regression" PROCESSORS 2
                     ENVIRONMENT OMP_NUM_THREADS=1)
# The same on the demo's sheet, laws and pile (2 layers, 1,620 elements),
# shortened: the pile 2 mm ahead instead of one D and a 0.01 s ramp bring the
# first contact from 0.115 s to ~0.01 s, so 0.05 s (5,350 steps instead of
# 21,400 to 0.2 s) holds ~0.04 s of crushing: ~50 bond failures, ~6
# rebuilds, ~40 particles changing rank at 2 ranks, the cuts re-placed at
# every rebuild after 200 steps. The script fails the test if the compared
# runs have no failure, no pile contact, no rebuild or no migration.
add_test(NAME mpi_history_equality_demo
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/history_equality.sh $<TARGET_FILE:icedem>
                 ${CMAKE_SOURCE_DIR}/inputs/demo.toml ${CMAKE_CURRENT_BINARY_DIR}/history_equality_demo
                 --end-time 0.05 --set pile.gap=0.002 --set ice.ramp_time=0.01
                 --set neighbor.rebalance_interval=200 --set output.snapshot_interval=0)
set_tests_properties(mpi_history_equality_demo PROPERTIES LABELS "mpi;regression" PROCESSORS 2
                     ENVIRONMENT OMP_NUM_THREADS=1)

# neighbor.adaptive_skin: the same history with and without it, fewer rebuilds.
add_test(NAME mpi_adaptive_skin_equality
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/adaptive_skin_equality.sh $<TARGET_FILE:icedem>
                 ${CMAKE_CURRENT_SOURCE_DIR}/cases/tiny.toml ${CMAKE_CURRENT_BINARY_DIR}/adaptive_skin)
set_tests_properties(mpi_adaptive_skin_equality PROPERTIES LABELS "mpi;regression" PROCESSORS 2
                     ENVIRONMENT OMP_NUM_THREADS=1)

# The demo, shortened: first contact, rising load, the pile moving in +x, bonds failing.
add_test(NAME regression_demo
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/regression/demo_short.sh $<TARGET_FILE:icedem>
                 ${CMAKE_SOURCE_DIR}/inputs/demo.toml ${CMAKE_CURRENT_BINARY_DIR}/regression_demo ${ICEDEM_PYTHON})
set_tests_properties(regression_demo PROPERTIES LABELS regression PROCESSORS 2
                     ENVIRONMENT OMP_NUM_THREADS=1)

# issue 15: `icedem lab` / `icedem calibrate` on the command line (JSON, HDF5, PNG, bad input).
add_test(NAME regression_lab_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/regression/lab_cli.sh $<TARGET_FILE:icedem>
                 ${CMAKE_SOURCE_DIR}/inputs/demo.toml ${CMAKE_CURRENT_BINARY_DIR}/lab_cli ${ICEDEM_PYTHON})
set_tests_properties(regression_lab_cli PROPERTIES LABELS regression ENVIRONMENT OMP_NUM_THREADS=1)

# issue 14: the default step is stable in the stiffest state for every legal
# damping input (0 failures of unbreakable bonds, no element above 2 m/s), and
# the run-time guard stops a run with one line and exit 1, history kept.
add_test(NAME regression_confined_block
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/regression/confined_block.sh $<TARGET_FILE:icedem>
                 ${CMAKE_CURRENT_SOURCE_DIR}/cases/confined_block.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/confined_block ${ICEDEM_PYTHON})
set_tests_properties(regression_confined_block PROPERTIES LABELS regression PROCESSORS 2
                     ENVIRONMENT OMP_NUM_THREADS=1)

# An error on one rank ends every rank; bad input is one line on every rank count.
add_test(NAME mpi_error_ends_all_ranks
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/error_ends_all_ranks.sh $<TARGET_FILE:icedem>
                 ${CMAKE_CURRENT_SOURCE_DIR}/cases/mpi_small.toml)
set_tests_properties(mpi_error_ends_all_ranks PROPERTIES LABELS mpi PROCESSORS 2)

# --- Checkpoints, restart, signals, snapshots (issue 4) ----------------------
# checkpoint_tests: every state field round-trips bit for bit, restore in
# process, keep/cleanup, hash normalisation (gtest, 1/2/3 ranks).
# checkpoint_restart.py: whole runs of tests/cases/tiny.toml (h5py, h5diff).
add_executable(checkpoint_tests mpi/mpi_main.cpp mpi/test_checkpoint_io.cpp)
target_link_libraries(checkpoint_tests PRIVATE icedem_core GTest::gtest)
target_compile_options(checkpoint_tests PRIVATE ${ICEDEM_WARNINGS} ${ICEDEM_HOST_FP_FLAGS})
target_compile_definitions(checkpoint_tests PRIVATE ICEDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                           ICEDEM_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/checkpoint_io")
foreach(np 1 2 3)
  add_test(NAME mpi_checkpoint_io_np${np}
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} --allow-run-as-root
                   --oversubscribe --bind-to none $<TARGET_FILE:checkpoint_tests>)
  set_tests_properties(mpi_checkpoint_io_np${np} PROPERTIES LABELS mpi PROCESSORS ${np}
                       ENVIRONMENT OMP_NUM_THREADS=1 TIMEOUT 300)
endforeach()
set(ICEDEM_CKPT_DRIVER ${ICEDEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/mpi/checkpoint_restart.py
    --icedem $<TARGET_FILE:icedem> --case ${CMAKE_CURRENT_SOURCE_DIR}/cases/tiny.toml
    --work ${CMAKE_CURRENT_BINARY_DIR}/checkpoint_restart
    --mpiexec=${MPIEXEC_EXECUTABLE} --np-flag=${MPIEXEC_NUMPROC_FLAG})
# The checkpoint one step before, on and after a history sample.
foreach(pair "1;1;run;-1" "1;2;run;-1" "2;1;restart;0" "3;1;restart;1")
  list(GET pair 0 np1)
  list(GET pair 1 np2)
  list(GET pair 2 how)
  list(GET pair 3 offset)
  set(np_max ${np1})
  if(np2 GREATER np1)
    set(np_max ${np2})
  endif()
  add_test(NAME mpi_restart_${np1}to${np2}
           COMMAND ${ICEDEM_CKPT_DRIVER} restart ${np1} ${np2} ${how} ${offset})
  set_tests_properties(mpi_restart_${np1}to${np2} PROPERTIES LABELS "mpi;regression" PROCESSORS ${np_max})
endforeach()
add_test(NAME mpi_checkpoint_sigkill COMMAND ${ICEDEM_CKPT_DRIVER} sigkill)
add_test(NAME mpi_restart_sigterm_np1 COMMAND ${ICEDEM_CKPT_DRIVER} signal 1 TERM)
add_test(NAME mpi_restart_sigusr1_np2 COMMAND ${ICEDEM_CKPT_DRIVER} signal 2 USR1)
add_test(NAME mpi_checkpoint_refusals_np1 COMMAND ${ICEDEM_CKPT_DRIVER} refusals 1)
add_test(NAME mpi_checkpoint_refusals_np2 COMMAND ${ICEDEM_CKPT_DRIVER} refusals 2)
add_test(NAME mpi_no_final_checkpoint COMMAND ${ICEDEM_CKPT_DRIVER} no_final_checkpoint)
set_tests_properties(mpi_no_final_checkpoint PROPERTIES LABELS "mpi;regression" PROCESSORS 1 TIMEOUT 300)
add_test(NAME mpi_snapshot_np1 COMMAND ${ICEDEM_CKPT_DRIVER} snapshots 1)
add_test(NAME mpi_snapshot_np2 COMMAND ${ICEDEM_CKPT_DRIVER} snapshots 2)
set_tests_properties(mpi_checkpoint_sigkill mpi_restart_sigterm_np1 mpi_snapshot_np1
                     PROPERTIES LABELS "mpi;regression" PROCESSORS 1)
set_tests_properties(mpi_restart_sigusr1_np2 mpi_snapshot_np2
                     PROPERTIES LABELS "mpi;regression" PROCESSORS 2)
set_tests_properties(mpi_checkpoint_refusals_np1 PROPERTIES LABELS mpi PROCESSORS 1)
set_tests_properties(mpi_checkpoint_refusals_np2 PROPERTIES LABELS mpi PROCESSORS 2)
set_tests_properties(mpi_restart_1to1 mpi_restart_1to2 mpi_restart_2to1 mpi_restart_3to1
                     mpi_checkpoint_sigkill mpi_restart_sigterm_np1 mpi_restart_sigusr1_np2
                     mpi_checkpoint_refusals_np1 mpi_checkpoint_refusals_np2 mpi_snapshot_np1
                     mpi_snapshot_np2 PROPERTIES TIMEOUT 300)
# Endless ice (ice.feed, docs/physics.md section 10): tests/mpi/feed_runs.py on
# tests/cases/feed_strip.toml.
set(ICEDEM_FEED_DRIVER ${ICEDEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/mpi/feed_runs.py
    --icedem $<TARGET_FILE:icedem> --case ${CMAKE_CURRENT_SOURCE_DIR}/cases/feed_strip.toml
    --work ${CMAKE_CURRENT_BINARY_DIR}/feed_runs
    --mpiexec=${MPIEXEC_EXECUTABLE} --np-flag=${MPIEXEC_NUMPROC_FLAG})
add_test(NAME mpi_feed_history_equality COMMAND ${ICEDEM_FEED_DRIVER} ranks)
add_test(NAME mpi_feed_restart_1to3 COMMAND ${ICEDEM_FEED_DRIVER} restart 1 3)
add_test(NAME feed_bounded COMMAND ${ICEDEM_FEED_DRIVER} bounded)
add_test(NAME feed_vs_plain COMMAND ${ICEDEM_FEED_DRIVER} plain)
set_tests_properties(mpi_feed_history_equality mpi_feed_restart_1to3
                     PROPERTIES LABELS "mpi;regression" PROCESSORS 2 TIMEOUT 600)
set_tests_properties(feed_bounded feed_vs_plain PROPERTIES LABELS regression PROCESSORS 1
                     TIMEOUT 600)
# --- end of issue 4 block ------------------------------------------------------

# --- Fault injection (issue 19): label faults --------------------------------
# A full disk (tmpfs; skipped where mount is not permitted), corrupt
# checkpoints, refused restarts and inputs, signals, unreadable files: exit
# codes, one line of error, and what survives (docs/output-format.md).
set(ICEDEM_FAULTS ${ICEDEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/faults/faults.py
    --icedem $<TARGET_FILE:icedem> --case ${CMAKE_CURRENT_SOURCE_DIR}/cases/tiny.toml
    --work ${CMAKE_CURRENT_BINARY_DIR}/faults
    --mpiexec=${MPIEXEC_EXECUTABLE} --np-flag=${MPIEXEC_NUMPROC_FLAG})
foreach(s disk_full_history disk_full_checkpoint corrupt_checkpoint restart_refusals inputs signals
          files)
  add_test(NAME faults_${s} COMMAND ${ICEDEM_FAULTS} ${s})
  set_tests_properties(faults_${s} PROPERTIES LABELS faults PROCESSORS 1 TIMEOUT 300
                       SKIP_RETURN_CODE 77)
endforeach()
set_tests_properties(faults_signals PROPERTIES PROCESSORS 2)
# --- end of fault injection block --------------------------------------------

# --- GPU tests (issue 5): only with the CUDA backend; label gpu ----------------
# Every test skips (reported as skipped) where cudaGetDeviceCount finds no
# device, except the one that checks the error given then. On the GPU
# machine, tools/gpu-check.sh runs the same binaries from a bundle.
if(ICEDEM_CUDA)
  add_executable(gpu_tests mpi/mpi_main.cpp gpu/test_gpu_backend.cpp)
  target_link_libraries(gpu_tests PRIVATE icedem_core GTest::gtest)
  target_include_directories(gpu_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # store_compare.hpp
  target_compile_options(gpu_tests PRIVATE ${ICEDEM_WARNINGS} ${ICEDEM_HOST_FP_FLAGS})
  target_compile_definitions(gpu_tests PRIVATE ICEDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(gpu_tests TEST_PREFIX gpu. PROPERTIES LABELS gpu DISCOVERY_TIMEOUT 60
                       SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
  # Two ranks sharing one GPU: ghosts packed and unpacked on the device.
  add_test(NAME gpu_tests_np2 COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2
                                      --allow-run-as-root --oversubscribe --bind-to none
                                      $<TARGET_FILE:gpu_tests>)
  set_tests_properties(gpu_tests_np2 PROPERTIES LABELS gpu PROCESSORS 2 ENVIRONMENT OMP_NUM_THREADS=1)
  # The CPU-against-GPU tests with a force-kernel variant (the GPU knobs of
  # docs/gpu.md), which must give the CPU's bits too: NAME BINARY LABEL
  # [FILTER gtest-filter] KNOB=VALUE... (the filter CpuVsGpu.* by default).
  function(icedem_force_variant_test name binary label)
    cmake_parse_arguments(V "" "FILTER" "" ${ARGN})
    if(NOT V_FILTER)
      set(V_FILTER "CpuVsGpu.*")
    endif()
    list(JOIN V_UNPARSED_ARGUMENTS ";" knobs)
    add_test(NAME ${name} COMMAND ${binary} --gtest_filter=${V_FILTER})
    set_tests_properties(${name} PROPERTIES LABELS ${label}
                         ENVIRONMENT "OMP_NUM_THREADS=1;${knobs}")
    if(label STREQUAL "gpu")
      set_tests_properties(${name} PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\] CpuVsGpu")
    endif()
  endfunction()
  # The force body as two kernels (ICEDEM_GPU_FORCE_SPLIT).
  icedem_force_variant_test(gpu_tests_split gpu_tests gpu ICEDEM_GPU_FORCE_SPLIT=1)
  # The read-only loads (ICEDEM_GPU_FORCE_READONLY, cuda/read_only_loads.cuh).
  icedem_force_variant_test(gpu_tests_readonly gpu_tests gpu ICEDEM_GPU_FORCE_READONLY=1)
  # ... and with the next bond's lines prefetched: partner and state into
  # L1 (kind 1), its state alone into L2 (kind 4); kinds 2 and 3 differ from
  # them in the PTX instruction only (tools/gpu-check.sh tests all four).
  icedem_force_variant_test(gpu_tests_prefetch gpu_tests gpu ICEDEM_GPU_FORCE_READONLY=1
                            ICEDEM_GPU_FORCE_PREFETCH=1)
  icedem_force_variant_test(gpu_tests_prefetch_state gpu_tests gpu ICEDEM_GPU_FORCE_READONLY=1
                            ICEDEM_GPU_FORCE_PREFETCH=4)
  # Each bond's two copies shared as a double buffer (kernels/bond_copies.hpp),
  # through fracture, rebuilds and feed events, on the fastest shape's body.
  set(ICEDEM_BOND_ONCE_FILTER "CpuVsGpu.*:GpuBackend.Rebuilds*:GpuBackend.Feed*")
  icedem_force_variant_test(gpu_tests_bond_once gpu_tests gpu FILTER ${ICEDEM_BOND_ONCE_FILTER}
                            ICEDEM_GPU_FORCE_READONLY=1 ICEDEM_GPU_FORCE_PREFETCH=3
                            ICEDEM_GPU_FORCE_BOND_ONCE=1)
  # 1 rank and 2 ranks on one GPU write the same history, bit for bit.
  add_test(NAME gpu_history_ranks
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gpu/history_ranks.sh $<TARGET_FILE:icedem>
                   ${CMAKE_CURRENT_SOURCE_DIR}/cases/tiny.toml ${CMAKE_CURRENT_BINARY_DIR}/gpu_history_ranks)
  set_tests_properties(gpu_history_ranks PROPERTIES LABELS gpu PROCESSORS 2 SKIP_RETURN_CODE 77
                       ENVIRONMENT OMP_NUM_THREADS=1)
  # The same tests without a GPU: cuda/*.cu compiled by the host compiler
  # against an emulated CUDA runtime and CUB (tests/gpu/fake_cuda), so the
  # backend's glue (mirrors, syncs, sort, ghost staging) is tested in CI.
  # The emulated objects come first on the link line and define every
  # symbol of icedem_cuda, whose members are then never pulled in.
  add_executable(gpu_tests_emulated gpu/fake_cuda/fake_particle_system_gpu.cpp
                 gpu/fake_cuda/fake_physics_exact.cpp gpu/fake_cuda/fake_physics_fma.cpp
                 mpi/mpi_main.cpp gpu/test_gpu_backend.cpp)
  target_include_directories(gpu_tests_emulated BEFORE PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/gpu/fake_cuda)
  target_include_directories(gpu_tests_emulated PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # store_compare.hpp
  target_link_libraries(gpu_tests_emulated PRIVATE icedem_core GTest::gtest)
  target_compile_options(gpu_tests_emulated PRIVATE ${ICEDEM_WARNINGS} ${ICEDEM_HOST_FP_FLAGS})
  target_compile_definitions(gpu_tests_emulated PRIVATE ICEDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(gpu_tests_emulated TEST_PREFIX gpu_emulated. PROPERTIES LABELS unit
                       DISCOVERY_TIMEOUT 60 SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
  add_test(NAME gpu_emulated_np2 COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2
                                         --allow-run-as-root --oversubscribe --bind-to none
                                         $<TARGET_FILE:gpu_tests_emulated>)
  set_tests_properties(gpu_emulated_np2 PROPERTIES LABELS mpi PROCESSORS 2 ENVIRONMENT OMP_NUM_THREADS=1)
  icedem_force_variant_test(gpu_emulated_split gpu_tests_emulated unit ICEDEM_GPU_FORCE_SPLIT=1)
  # The read-only bodies' plumbing (on the host their loads are plain ones).
  icedem_force_variant_test(gpu_emulated_readonly gpu_tests_emulated unit
                            ICEDEM_GPU_FORCE_READONLY=1)
  # The prefetching bond loop (status and partner two slots ahead) on the
  # host, where the prefetch itself is nothing: its order of slots must give
  # the same bits.
  icedem_force_variant_test(gpu_emulated_prefetch gpu_tests_emulated unit
                            ICEDEM_GPU_FORCE_READONLY=1 ICEDEM_GPU_FORCE_PREFETCH=1)
  # The shared bond copies: settled before every download, migration, feed
  # event and partner refresh; at 2 ranks bonds split between ranks (96
  # migrants) keep both copies.
  icedem_force_variant_test(gpu_emulated_bond_once gpu_tests_emulated unit
                            FILTER ${ICEDEM_BOND_ONCE_FILTER} ICEDEM_GPU_FORCE_BOND_ONCE=1)
  add_test(NAME gpu_emulated_bond_once_np2
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --allow-run-as-root --oversubscribe
                   --bind-to none $<TARGET_FILE:gpu_tests_emulated>
                   --gtest_filter=${ICEDEM_BOND_ONCE_FILTER})
  set_tests_properties(gpu_emulated_bond_once_np2 PROPERTIES LABELS mpi PROCESSORS 2
                       ENVIRONMENT "OMP_NUM_THREADS=1;ICEDEM_GPU_FORCE_BOND_ONCE=1")
  # Device memory bandwidth (copy kernel): the ceiling for docs/benchmarks.md.
  add_executable(gpu_bandwidth gpu/bandwidth.cu)
  target_compile_options(gpu_bandwidth PRIVATE -Xcompiler=-Wall,-Wextra $<$<BOOL:${ICEDEM_WERROR}>:-Werror=all-warnings>)
  target_link_libraries(gpu_bandwidth PRIVATE CUDA::cudart_static)
endif()
# --- end of GPU tests block ----------------------------------------------------

# The jobs/ templates on a real one-node SLURM (munged, slurmctld, slurmd of
# the test's own): USR1 + requeue bit for bit, a hard kill, an array, the
# smoke job; every job must end COMPLETED. Skipped (77) only where the
# daemons cannot start (not root, slurm-wlm missing).
add_test(NAME slurm_jobs
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_jobs.sh ${CMAKE_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/slurm_jobs ${ICEDEM_PYTHON})
set_tests_properties(slurm_jobs PROPERTIES LABELS slurm PROCESSORS 2 SKIP_RETURN_CODE 77 TIMEOUT 900
                     ENVIRONMENT OMP_NUM_THREADS=1)

# tools/validation-runs.sh start|wait (the detached batch of the GPU
# machine) on the CPU backend: the run outlives the shell that started it
# and its whole history is collected after its end.
add_test(NAME tools_validation_batch
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/validation_batch.sh ${CMAKE_SOURCE_DIR}
                 $<TARGET_FILE:icedem> ${CMAKE_CURRENT_BINARY_DIR}/validation_batch)
set_tests_properties(tools_validation_batch PROPERTIES LABELS tools PROCESSORS 1 TIMEOUT 300)

# tools/icedem-render on a tiny run: the matplotlib path always, the ParaView
# path where pvpython and Xvfb are installed (skipped, 77, otherwise).
foreach(backend matplotlib paraview)
  add_test(NAME render_${backend}
           COMMAND ${ICEDEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/render/render_check.py
                   --icedem $<TARGET_FILE:icedem> --case ${CMAKE_CURRENT_SOURCE_DIR}/cases/tiny.toml
                   --work ${CMAKE_CURRENT_BINARY_DIR}/render_${backend} --python ${ICEDEM_PYTHON}
                   --backend ${backend})
  set_tests_properties(render_${backend} PROPERTIES LABELS regression SKIP_RETURN_CODE 77 TIMEOUT 600)
endforeach()

# The AVX2 sweep's object defines its entry point and nothing global or
# weak (src/cpu/fused_sweep_avx2.cpp: why).
if(ICEDEM_AVX2_SWEEP)
  add_test(NAME cpu_avx2_sweep_symbols
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/build/avx2_sweep_symbols.sh ${CMAKE_NM}
                   $<TARGET_OBJECTS:icedem_cpu_avx2>)
  set_tests_properties(cpu_avx2_sweep_symbols PROPERTIES LABELS unit)
endif()

# Formatting: the tracked C++/CUDA sources follow .clang-format.
find_program(ICEDEM_CLANG_FORMAT clang-format)
if(ICEDEM_CLANG_FORMAT)
  add_test(NAME format_check
           COMMAND bash -c "git ls-files '*.cpp' '*.hpp' '*.cu' '*.cuh' | xargs ${ICEDEM_CLANG_FORMAT} --dry-run -Werror"
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(format_check PROPERTIES LABELS unit)
endif()

# Open MPI ranks busy-poll while they wait for a message unless the node is
# oversubscribed. On a loaded 2-core machine (CI, other jobs, ctest -j 2) a
# spinning rank holds the core its partner needs: a 2-rank test ran 3-8x
# slower than the same test at 1 or 3 ranks (mpi_snapshot_np2 67-229 s
# spinning, 26 s yielding, same load). Yielding only hands the core back to
# the scheduler while a rank waits; results are unchanged (bit for bit).
get_property(ICEDEM_ALL_TESTS DIRECTORY PROPERTY TESTS)
set_property(TEST ${ICEDEM_ALL_TESTS} APPEND PROPERTY ENVIRONMENT OMPI_MCA_mpi_yield_when_idle=1)
