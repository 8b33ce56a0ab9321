cmake_minimum_required(VERSION 3.25)
project(hvi VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
add_compile_options(-Wall -Wextra -Wpedantic)

# Dependencies: Debian packages only (../shared/NOTES.md says how each one is found).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(GTest REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)

# The ground floor: utilities every library and command may use (escaping, atomic writes, the
# parallel loop, tables, where configs and reference data live, the one JSON document reader and
# the bad-input error). It depends on nothing of ours.
file(GLOB HVI_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/common/*.cpp)
add_library(hvi_common STATIC ${HVI_COMMON_SOURCES})
target_include_directories(hvi_common PUBLIC ${CMAKE_SOURCE_DIR}/common)
target_link_libraries(hvi_common PUBLIC nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(hvi_common PUBLIC
  HVI_CONFIG_DIR="${CMAKE_SOURCE_DIR}/configs"
  HVI_REFERENCE_DIR="${CMAKE_SOURCE_DIR}/reference")

# The solver library: one concept per file under solver/.
file(GLOB HVI_SOLVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/solver/*.cpp)
# The solver build's fingerprint (solver/solver_build.hpp): a digest of every solver source,
# regenerated when any of them changes, so the store never reuses a run another solver made.
file(GLOB HVI_SOLVER_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/solver/*.cpp ${CMAKE_SOURCE_DIR}/solver/*.hpp)
string(REPLACE ";" "|" HVI_SOLVER_FILES_ARG "${HVI_SOLVER_FILES}")
set(HVI_FINGERPRINT_HEADER ${CMAKE_BINARY_DIR}/generated/solver_fingerprint.hpp)
add_custom_command(
  OUTPUT ${HVI_FINGERPRINT_HEADER}
  COMMAND ${CMAKE_COMMAND} "-DSOURCES=${HVI_SOLVER_FILES_ARG}" "-DOUTPUT=${HVI_FINGERPRINT_HEADER}"
          -P ${CMAKE_SOURCE_DIR}/cmake/solver_fingerprint.cmake
  DEPENDS ${HVI_SOLVER_FILES} ${CMAKE_SOURCE_DIR}/cmake/solver_fingerprint.cmake
  COMMENT "Fingerprinting the solver sources"
  VERBATIM)
add_library(hvi_solver STATIC ${HVI_SOLVER_SOURCES} ${HVI_FINGERPRINT_HEADER})
target_include_directories(hvi_solver PUBLIC ${CMAKE_SOURCE_DIR}/solver PRIVATE ${CMAKE_BINARY_DIR}/generated)
# OpenMP (GCC's libgomp) threads the element and node loops (issue 15; State::threads).
find_package(OpenMP REQUIRED)
target_link_libraries(hvi_solver PUBLIC hvi_common Eigen3::Eigen nlohmann_json::nlohmann_json hdf5::hdf5 Threads::Threads
                                        OpenMP::OpenMP_CXX)
target_compile_definitions(hvi_solver PUBLIC HVI_VERSION="${PROJECT_VERSION}")

# The campaign library: empirical ballistic limit equations, the critical-diameter search, and the
# campaign runner over the store (SPEC §6).
file(GLOB HVI_CAMPAIGN_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/campaign/*.cpp)
add_library(hvi_campaign STATIC ${HVI_CAMPAIGN_SOURCES})
target_include_directories(hvi_campaign PUBLIC ${CMAKE_SOURCE_DIR}/campaign)
target_link_libraries(hvi_campaign PUBLIC hvi_solver hvi_db)

# The store: campaigns, runs and the work queue in one SQLite file (SPEC §6, §7). It knows no
# solver: runs come keyed by the campaign layer (campaign/run_key.hpp).
file(GLOB HVI_DB_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/db/*.cpp)
add_library(hvi_db STATIC ${HVI_DB_SOURCES})
target_include_directories(hvi_db PUBLIC ${CMAKE_SOURCE_DIR}/db)
target_link_libraries(hvi_db PUBLIC hvi_common nlohmann_json::nlohmann_json SQLite::SQLite3)

# Studies: mesh convergence with Richardson estimates, parametric sweeps, the stability cases and
# the report that collects them (issue 6); also the Piekutowski reference rows and their validation
# series (`hvi validate piekutowski`).
file(GLOB HVI_STUDY_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/study/*.cpp)
add_library(hvi_study STATIC ${HVI_STUDY_SOURCES})
target_include_directories(hvi_study PUBLIC ${CMAKE_SOURCE_DIR}/study)
target_link_libraries(hvi_study PUBLIC hvi_solver hvi_campaign hvi_db)

# The HTTP service: the API, workers over the store's queue, the page (SPEC §7; docs/http-api.md).
file(GLOB HVI_SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/server/*.cpp)
add_library(hvi_server STATIC ${HVI_SERVER_SOURCES})
target_include_directories(hvi_server PUBLIC ${CMAKE_SOURCE_DIR}/server)
target_link_libraries(hvi_server PUBLIC hvi_campaign hvi_db PRIVATE PkgConfig::HTTPLIB)

# The one binary.
file(GLOB HVI_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/app/*.cpp)
add_executable(hvi ${HVI_APP_SOURCES})
target_link_libraries(hvi PRIVATE hvi_solver hvi_campaign hvi_db hvi_study hvi_server)

# Tests: every tests/test_*.cpp is one GoogleTest executable; each TEST is one ctest case. Each
# executable belongs to one tier (ctest -L TIER, STYLE.md §6):
#   unit         pure functions and small analytic or conservation cases, seconds in all;
#   integration  the solver end to end on small scenes, the store, campaigns, the server, studies;
#   validation   against experiment (the Piekutowski reference rows, whose targets are not met
#                yet: the README's test command leaves them out; ctest -L validation runs them);
#   slow         the extreme stability cases, each bounded in wall time (also labelled stability).
set(HVI_UNIT_TESTS test_sph test_material_point test_ble_equations test_bisection test_mesher test_config
                   test_penalty_contact test_section_svg test_measurements test_outcome
                   test_failure_regularisation test_json_document test_hexahedron test_failure_transition
                   test_time_step_control)
set(HVI_SLOW_TESTS test_stability)
enable_testing()
include(GoogleTest)
file(GLOB HVI_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/test_*.cpp)
foreach(test_source ${HVI_TEST_SOURCES})
  get_filename_component(test_name ${test_source} NAME_WE)
  add_executable(${test_name} ${test_source})
  target_link_libraries(${test_name} PRIVATE hvi_solver hvi_campaign hvi_db hvi_study GTest::gtest_main)
  target_compile_definitions(${test_name} PRIVATE HVI_BINARY="$<TARGET_FILE:hvi>"
                                                  HVI_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(${test_name} hvi)
  if(test_name IN_LIST HVI_UNIT_TESTS)
    set(tier unit)
  elseif(test_name IN_LIST HVI_SLOW_TESTS)
    set(tier "slow;stability")
  else()
    set(tier integration)
  endif()
  if(test_name STREQUAL "test_validate")
    # The Piekutowski reference rows assert the issue's accuracy targets against experiment.
    gtest_discover_tests(${test_name} TEST_FILTER "-PiekutowskiReference.*"
                         DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS "${tier}")
    gtest_discover_tests(${test_name} TEST_FILTER "PiekutowskiReference.*"
                         DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS "validation")
  elseif(test_name IN_LIST HVI_SLOW_TESTS)
    # Extreme cases (issue 6, item 3): each case bounds its own wall time; the ctest timeout is the
    # backstop.
    gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS "${tier}")
  else()
    gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS "${tier}")
  endif()
endforeach()

# The structure issue 11 asks for: no include cycle, db/ includes nothing from solver/.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME Structure.IncludeGraphHasNoCycleAndDbKnowsNoSolver
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/include_graph.py)
  set_tests_properties(Structure.IncludeGraphHasNoCycleAndDbKnowsNoSolver PROPERTIES LABELS unit)
endif()

# Campaigns through a real one-node Slurm cluster started on this machine (issue 16): the same
# curve as the local pool, a manager killed with kill -9, a cancel, a lost node, failed and timed-out
# jobs. It skips (77, saying why) only where Slurm cannot start.
add_test(NAME Slurm.CampaignThroughAOneNodeCluster
         COMMAND ${CMAKE_SOURCE_DIR}/tests/slurm_campaign_test.sh $<TARGET_FILE:hvi> ${CMAKE_SOURCE_DIR})
set_tests_properties(Slurm.CampaignThroughAOneNodeCluster
                     PROPERTIES LABELS "integration;slurm" SKIP_RETURN_CODE 77 TIMEOUT 900
                                COST 1000)  # started first: it mostly waits on the scheduler

# The server tests also talk HTTP themselves and read Chromium's PNG screenshots (zlib); the
# hardening tests check the server's pieces (framing, origins, limits) directly too.
target_link_libraries(test_server PRIVATE hvi_server PkgConfig::HTTPLIB ZLIB::ZLIB)
target_link_libraries(test_http_hardening PRIVATE hvi_server PkgConfig::HTTPLIB)
# The cost tests call the server's request validation (the budget's 422).
target_link_libraries(test_run_cost PRIVATE hvi_server)

# Benchmarks print figures; they are not tests.
file(GLOB HVI_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/*.cpp)
foreach(bench_source ${HVI_BENCH_SOURCES})
  get_filename_component(bench_name ${bench_source} NAME_WE)
  add_executable(${bench_name} ${bench_source})
  target_link_libraries(${bench_name} PRIVATE hvi_solver)
endforeach()
