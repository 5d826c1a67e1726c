cmake_minimum_required(VERSION 3.25)
project(bodyspace VERSION 0.1.0 LANGUAGES CXX)
# Position-independent code throughout: the SQLite extension is a module made of the same
# static libraries as the program.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# Release unless the caller asks otherwise: the registration and the readers are only
# usable optimised, and the tests exercise the same build a user runs.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(BODYSPACE_BUILD_TESTS "Build the Catch2 tests" ON)
option(BODYSPACE_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(BODYSPACE_BUILD_FUZZ "Build libFuzzer targets (needs clang; implies BODYSPACE_SANITIZE)" OFF)
option(BODYSPACE_SANITIZE "Instrument everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(BODYSPACE_WERROR "Treat warnings as errors" OFF)
option(BODYSPACE_TEST_SLURM "Test fitting on a real one-node Slurm cluster (needs slurm-wlm, munge, sqlite3)" ON)

# Where the MakeHuman assets are expected by default (../shared/data/makehuman beside
# the checkout); the library also looks at --data and BODYSPACE_MAKEHUMAN_DATA first.
set(BODYSPACE_DEFAULT_MAKEHUMAN_DATA "${CMAKE_SOURCE_DIR}/../shared/data/makehuman"
    CACHE PATH "Default location of the MakeHuman data folder")
# Where `./run` fetches them on a machine that has none (scripts/fetch-makehuman), looked in next.
set(BODYSPACE_FETCHED_MAKEHUMAN_DATA "${CMAKE_SOURCE_DIR}/.data/makehuman")

if(BODYSPACE_BUILD_FUZZ OR BODYSPACE_SANITIZE)
  # Any undefined behaviour stops the program (no recovering and carrying on), so a test
  # or a fuzz run fails on it rather than printing a line nobody reads.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
set(BODYSPACE_FUZZ_COVERAGE "full" CACHE STRING
    "full: libFuzzer's own instrumentation (edges and comparisons); light: edge counters only")
if(BODYSPACE_BUILD_FUZZ)
  # The whole library carries coverage, so that libFuzzer sees inside the readers; the
  # tests and the CLI of the same build link without libFuzzer's main. "light" leaves out
  # the comparison tracing, which slows numerical code (a callback on every compare) several
  # times over: the build that also runs the test suite uses it.
  if(BODYSPACE_FUZZ_COVERAGE STREQUAL "light")
    add_compile_options(-fsanitize-coverage=inline-8bit-counters,pc-table)
  else()
    add_compile_options(-fsanitize=fuzzer-no-link)
  endif()
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMesh REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(embree 3 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(draco REQUIRED)
find_package(BLAS REQUIRED)
# Spectra (header-only) has a CMake package in Debian 12's libspectra-dev.
find_package(Spectra REQUIRED)
# CHOLMOD (SuiteSparse) has no CMake package in Debian 12; find the library and headers.
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
# libedit (BSD licence) gives the query shell line editing and history; no CMake package.
find_library(EDIT_LIBRARY edit REQUIRED)
find_path(EDIT_INCLUDE_DIR editline/readline.h REQUIRED)
# tinygltf (Debian's libtinygltf-dev: a shared library with a CMake package) writes .glb.
find_package(TinyGLTF REQUIRED)
# Ceres Solver (Debian's libceres-dev): the articulated body's nonlinear least squares.
find_package(Ceres 2 REQUIRED)
# Boost.Math (header-only): Student's t quantiles for ISO 20685-1's intervals.
find_package(Boost 1.74 REQUIRED)

# -Wno-restrict: GCC 12 reports false positives inside std::string concatenation (GCC bug 105329).
set(BODYSPACE_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND BODYSPACE_WARNINGS -Wno-restrict)
endif()
if(BODYSPACE_WERROR)
  list(APPEND BODYSPACE_WARNINGS -Werror)
endif()

# Project data compiled into the library (the landmark set and its derivation rules), so
# that the program never depends on the working directory to find its own files.
function(bodyspace_embed_text out_cpp symbol file)
  file(READ "${file}" content)
  set(BODYSPACE_EMBED_SYMBOL "${symbol}")
  set(BODYSPACE_EMBED_CONTENT "${content}")
  configure_file("${CMAKE_SOURCE_DIR}/src/common/embedded.cpp.in" "${out_cpp}" @ONLY)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${file}")
endfunction()
bodyspace_embed_text("${CMAKE_BINARY_DIR}/generated/landmarks_csv.cpp" landmarks_csv
                     "${CMAKE_SOURCE_DIR}/data/landmarks.csv")
bodyspace_embed_text("${CMAKE_BINARY_DIR}/generated/landmark_rules_csv.cpp" landmark_rules_csv
                     "${CMAKE_SOURCE_DIR}/data/landmark_rules.csv")
bodyspace_embed_text("${CMAKE_BINARY_DIR}/generated/joint_regressor_csv.cpp" joint_regressor_csv
                     "${CMAKE_SOURCE_DIR}/data/joint_regressor.csv")
bodyspace_embed_text("${CMAKE_BINARY_DIR}/generated/measurements_json.cpp" measurements_json
                     "${CMAKE_SOURCE_DIR}/data/measurements.json")

# The database migrations, compiled in (in name order) so that a binary always carries the
# schema it writes.
file(GLOB BODYSPACE_MIGRATIONS CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/migrations/*.sql")
list(SORT BODYSPACE_MIGRATIONS)
set(BODYSPACE_MIGRATION_ENTRIES "")
foreach(f ${BODYSPACE_MIGRATIONS})
  get_filename_component(name "${f}" NAME)
  file(READ "${f}" content)
  string(APPEND BODYSPACE_MIGRATION_ENTRIES "      {\"${name}\", R\"bodyspace_sql(${content})bodyspace_sql\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${f}")
endforeach()
configure_file("${CMAKE_SOURCE_DIR}/src/store/migrations.cpp.in" "${CMAKE_BINARY_DIR}/generated/migrations.cpp" @ONLY)

# One library a module, in the layer order of ARCHITECTURE.md: a module may use those before
# it in this list, never those after. The order is enforced at compile time: each module sees
# the headers of its own folder and of the modules before it only, through a folder of links
# in the build tree (build/layers/<module>/), not the whole of src/. An include against the
# order is "No such file" (tests/layers/ checks that it is).
set(BODYSPACE_LAYERS common mesh spatial body store scan fit model transfer anthropometry match app query render)
# What each module links: the modules it uses and the packages behind it.
set(BODYSPACE_LINK_common PRIVATE PNG::PNG)
set(BODYSPACE_LINK_mesh PUBLIC bodyspace_common PRIVATE OpenMeshCore OpenMeshTools draco::draco)
set(BODYSPACE_LINK_spatial PUBLIC bodyspace_mesh PRIVATE embree)
set(BODYSPACE_LINK_body PUBLIC bodyspace_mesh PRIVATE nlohmann_json::nlohmann_json)
set(BODYSPACE_LINK_scan PUBLIC bodyspace_body bodyspace_spatial PRIVATE nlohmann_json::nlohmann_json)
set(BODYSPACE_LINK_fit PUBLIC bodyspace_scan PRIVATE nlohmann_json::nlohmann_json ${CHOLMOD_LIBRARY} ${BLAS_LIBRARIES})
set(BODYSPACE_LINK_model PUBLIC bodyspace_body PRIVATE Spectra::Spectra ${BLAS_LIBRARIES})
set(BODYSPACE_LINK_transfer PUBLIC bodyspace_scan PRIVATE TinyGLTF::TinyGLTF)
set(BODYSPACE_LINK_anthropometry PUBLIC bodyspace_transfer PRIVATE nlohmann_json::nlohmann_json Boost::headers)
set(BODYSPACE_LINK_match PUBLIC bodyspace_fit bodyspace_model bodyspace_transfer PRIVATE Ceres::ceres nlohmann_json::nlohmann_json)
set(BODYSPACE_LINK_store PUBLIC bodyspace_body PRIVATE nlohmann_json::nlohmann_json SQLite::SQLite3 draco::draco ZLIB::ZLIB)
set(BODYSPACE_LINK_app PUBLIC bodyspace_store bodyspace_match bodyspace_anthropometry PRIVATE nlohmann_json::nlohmann_json)
set(BODYSPACE_LINK_query PUBLIC bodyspace_app PRIVATE nlohmann_json::nlohmann_json SQLite::SQLite3 ${EDIT_LIBRARY})
set(BODYSPACE_LINK_render PUBLIC bodyspace_app PRIVATE PNG::PNG)
# Sources generated into the build tree, by module.
set(BODYSPACE_GENERATED_body "${CMAKE_BINARY_DIR}/generated/landmarks_csv.cpp" "${CMAKE_BINARY_DIR}/generated/landmark_rules_csv.cpp")
set(BODYSPACE_GENERATED_transfer "${CMAKE_BINARY_DIR}/generated/joint_regressor_csv.cpp")
set(BODYSPACE_GENERATED_anthropometry "${CMAKE_BINARY_DIR}/generated/measurements_json.cpp")
set(BODYSPACE_GENERATED_store "${CMAKE_BINARY_DIR}/generated/migrations.cpp")

set(below "")
foreach(layer ${BODYSPACE_LAYERS})
  list(APPEND below ${layer})
  set(view "${CMAKE_BINARY_DIR}/layers/${layer}")
  file(MAKE_DIRECTORY "${view}")
  foreach(visible ${below})
    if(NOT EXISTS "${view}/${visible}")
      file(CREATE_LINK "${CMAKE_SOURCE_DIR}/src/${visible}" "${view}/${visible}" SYMBOLIC)
    endif()
  endforeach()
  file(GLOB layer_sources CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/src/${layer}/*.cpp")
  add_library(bodyspace_${layer} STATIC ${layer_sources} ${BODYSPACE_GENERATED_${layer}})
  # Each module's own view; the modules above it add theirs (PUBLIC would hand this one's
  # view up, which is harmless, since a higher view holds every lower module anyway).
  target_include_directories(bodyspace_${layer} PRIVATE "${view}")
  target_include_directories(bodyspace_${layer} SYSTEM PRIVATE "${CHOLMOD_INCLUDE_DIR}" "${EDIT_INCLUDE_DIR}")
  target_compile_options(bodyspace_${layer} PRIVATE ${BODYSPACE_WARNINGS})
  target_compile_definitions(bodyspace_${layer} PRIVATE
    BODYSPACE_VERSION="${PROJECT_VERSION}"
    BODYSPACE_DEFAULT_MAKEHUMAN_DATA="${BODYSPACE_DEFAULT_MAKEHUMAN_DATA}"
    BODYSPACE_FETCHED_MAKEHUMAN_DATA="${BODYSPACE_FETCHED_MAKEHUMAN_DATA}"
    _USE_MATH_DEFINES)
  target_link_libraries(bodyspace_${layer} PUBLIC Eigen3::Eigen Threads::Threads ${BODYSPACE_LINK_${layer}})
endforeach()
target_link_libraries(bodyspace_common PRIVATE ${CMAKE_DL_LIBS})

# Everything, for the program, the tests, the benchmarks and the fuzz targets: the whole of
# src/ is theirs to include.
add_library(bodyspace_core INTERFACE)
target_include_directories(bodyspace_core INTERFACE "${CMAKE_SOURCE_DIR}/src")
target_link_libraries(bodyspace_core INTERFACE bodyspace_render bodyspace_query bodyspace_transfer)

file(GLOB BODYSPACE_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/cli/*.cpp")
add_executable(bodyspace ${BODYSPACE_CLI_SOURCES})
target_compile_options(bodyspace PRIVATE ${BODYSPACE_WARNINGS})
target_link_libraries(bodyspace PRIVATE bodyspace_core CLI11::CLI11 nlohmann_json::nlohmann_json)

# The SQLite loadable extension (docs/sqlite.md): `.load build/libbodyspace_sqlite` in the
# sqlite3 shell. SQLite derives the entry point from the file's name (its letters:
# sqlite3_bodyspacesqlite_init) unless told one; both that and sqlite3_bodyspace_init are
# exported, and nothing else (the static libraries' symbols stay inside).
add_library(bodyspace_sqlite MODULE sqlite/extension.cpp)
target_compile_options(bodyspace_sqlite PRIVATE ${BODYSPACE_WARNINGS})
target_link_libraries(bodyspace_sqlite PRIVATE bodyspace_core)
target_link_options(bodyspace_sqlite PRIVATE "LINKER:--exclude-libs,ALL")
set_target_properties(bodyspace_sqlite PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

# The Python module (docs/python.md): `import bodyspace`, built with pybind11 against Debian's
# python3 and numpy into build/python/ (PYTHONPATH=build/python, or copied into an environment).
option(BODYSPACE_BUILD_PYTHON "Build the Python module (pybind11-dev, python3-dev, python3-numpy)" ON)
if(BODYSPACE_BUILD_PYTHON)
  if(EXISTS /usr/bin/python3 AND NOT Python3_EXECUTABLE)
    set(Python3_EXECUTABLE /usr/bin/python3)  # Debian's, whose numpy the module is for
  endif()
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG REQUIRED)
  # NO_EXTRAS: no link-time optimisation (the static libraries are not built for it) and no strip.
  pybind11_add_module(bodyspace_python MODULE NO_EXTRAS python/bodyspace_module.cpp)
  set_target_properties(bodyspace_python PROPERTIES OUTPUT_NAME bodyspace LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/python")
  target_compile_options(bodyspace_python PRIVATE ${BODYSPACE_WARNINGS})
  target_compile_definitions(bodyspace_python PRIVATE BODYSPACE_PY_VERSION="${PROJECT_VERSION}")
  target_link_libraries(bodyspace_python PRIVATE bodyspace_core nlohmann_json::nlohmann_json)
  target_link_options(bodyspace_python PRIVATE "LINKER:--exclude-libs,ALL")
endif()

if(BODYSPACE_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
  include(CTest)
  include(Catch)
  file(GLOB_RECURSE BODYSPACE_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/tests/*.cpp")
  add_executable(bodyspace_tests ${BODYSPACE_TEST_SOURCES})
  target_compile_options(bodyspace_tests PRIVATE ${BODYSPACE_WARNINGS})
  target_compile_definitions(bodyspace_tests PRIVATE
    BODYSPACE_CLI_PATH="$<TARGET_FILE:bodyspace>"
    BODYSPACE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    BODYSPACE_BINARY_DIR="${CMAKE_BINARY_DIR}")
  target_include_directories(bodyspace_tests PRIVATE "${CMAKE_SOURCE_DIR}/tests")
  # The runner defines Catch's main before including it: never merged with other files in
  # a unity build (the sanitizer build uses one).
  set_source_files_properties("${CMAKE_SOURCE_DIR}/tests/main.cpp" PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
  target_link_libraries(bodyspace_tests PRIVATE bodyspace_core Catch2::Catch2 nlohmann_json::nlohmann_json)
  add_dependencies(bodyspace_tests bodyspace)
  catch_discover_tests(bodyspace_tests)

  # The layer order, tested: compiled with store/'s view of the headers, an include of fit/
  # (an algorithm module, after store/) does not build, and one of body/ (before it) does. The
  # probes are built by the tests, not by default; one at a time (two builds in one folder would race).
  foreach(probe store_includes_fit store_includes_body)
    add_library(layer_probe_${probe} OBJECT EXCLUDE_FROM_ALL "${CMAKE_SOURCE_DIR}/tests/layers/${probe}.cpp")
    target_include_directories(layer_probe_${probe} PRIVATE "${CMAKE_BINARY_DIR}/layers/store")
    target_link_libraries(layer_probe_${probe} PRIVATE Eigen3::Eigen)
  endforeach()
  add_test(NAME "layers: store/ including a header of fit/ fails to build"
           COMMAND ${CMAKE_COMMAND} --build "${CMAKE_BINARY_DIR}" --target layer_probe_store_includes_fit)
  set_tests_properties("layers: store/ including a header of fit/ fails to build" PROPERTIES
    PASS_REGULAR_EXPRESSION "fit/registration\\.h'?:? ?(No such file|file not found)" RESOURCE_LOCK build_tree)
  add_test(NAME "layers: store/ including a header of body/ builds"
           COMMAND ${CMAKE_COMMAND} --build "${CMAKE_BINARY_DIR}" --target layer_probe_store_includes_body)
  set_tests_properties("layers: store/ including a header of body/ builds" PROPERTIES RESOURCE_LOCK build_tree)

  string(REPLACE ";" "," BODYSPACE_LAYERS_TEXT "${BODYSPACE_LAYERS}")
  add_test(NAME "layers: docs/architecture.md's table lists the build's modules in the build's order"
           COMMAND /usr/bin/python3 "${CMAKE_SOURCE_DIR}/tests/layers/architecture_table.py" "${CMAKE_SOURCE_DIR}/docs/architecture.md"
                   "${CMAKE_SOURCE_DIR}/src" "${BODYSPACE_LAYERS_TEXT}")

  # The SQLite extension in Debian's sqlite3 shell and python3.
  add_test(NAME "sqlite extension: the sqlite3 shell and python3 load it and answer as bodyspace query does, with clear errors"
           COMMAND bash "${CMAKE_SOURCE_DIR}/tests/sqlite/extension_test.sh" "$<TARGET_FILE:bodyspace>" "$<TARGET_FILE:bodyspace_sqlite>")
  add_test(NAME "sqlite extension: the query files' plain-SQL records pass in the sqlite3 shell"
           COMMAND /usr/bin/python3 "${CMAKE_SOURCE_DIR}/tests/sqlite/query_files_in_shell.py" "$<TARGET_FILE:bodyspace>"
                   "$<TARGET_FILE:bodyspace_sqlite>" "${CMAKE_SOURCE_DIR}")
  set_tests_properties("sqlite extension: the query files' plain-SQL records pass in the sqlite3 shell" PROPERTIES COST 400)

  # The Python module in Debian's python3, with pytest; and docs/python.md's example, run.
  if(BODYSPACE_BUILD_PYTHON)
    add_test(NAME "python: import bodyspace reads bodies, models, templates and measurements as numpy arrays, errors as bodyspace.Error"
             COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider "${CMAKE_SOURCE_DIR}/tests/python")
    set_tests_properties("python: import bodyspace reads bodies, models, templates and measurements as numpy arrays, errors as bodyspace.Error"
                         PROPERTIES ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;BODYSPACE_CLI=$<TARGET_FILE:bodyspace>;BODYSPACE_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
  endif()

  # Real clients of the files bodyspace writes, Debian's Blender and Open3D: a large install,
  # so labelled `interop`, run by `./run interop` (which installs them) and by `./run test`.
  add_test(NAME "interop: Blender imports convert's and export's .glb, mesh, UVs, skin, skeleton and texture, and a turned bone moves the arm"
           COMMAND bash "${CMAKE_SOURCE_DIR}/tests/interop/blender_test.sh" "$<TARGET_FILE:bodyspace>"
                   "${BODYSPACE_DEFAULT_MAKEHUMAN_DATA}" "${BODYSPACE_FETCHED_MAKEHUMAN_DATA}")
  add_test(NAME "interop: Open3D reads a scan's PLY with colours and confidence, and a fit's"
           COMMAND /usr/bin/python3 "${CMAKE_SOURCE_DIR}/tests/interop/open3d_test.py" "$<TARGET_FILE:bodyspace>")
  set_tests_properties("interop: Blender imports convert's and export's .glb, mesh, UVs, skin, skeleton and texture, and a turned bone moves the arm"
                       "interop: Open3D reads a scan's PLY with colours and confidence, and a fit's" PROPERTIES LABELS interop)

  # The data fetch against a local git mirror the test makes from the data folder (no network).
  add_test(NAME "data: fetch-makehuman installs the manifest's files from a mirror, refuses a changed or missing file by name, installs nothing then"
           COMMAND bash "${CMAKE_SOURCE_DIR}/tests/data/fetch_makehuman_test.sh" "$<TARGET_FILE:bodyspace>"
                   "${BODYSPACE_DEFAULT_MAKEHUMAN_DATA}" "${BODYSPACE_FETCHED_MAKEHUMAN_DATA}")
  set_tests_properties("data: fetch-makehuman installs the manifest's files from a mirror, refuses a changed or missing file by name, installs nothing then"
                       PROPERTIES COST 500)

  # A real one-node Slurm, started by the test from Debian's slurm-wlm and munge: it fails,
  # never skips, when the cluster cannot start.
  if(BODYSPACE_TEST_SLURM)
    add_test(NAME "slurm: a 4-task array fits 8 scans, merged equal to one machine's import; a cancelled task resumes without duplicates"
             COMMAND bash "${CMAKE_SOURCE_DIR}/tests/slurm/slurm_import_test.sh" "$<TARGET_FILE:bodyspace>")
    # Started first (a fresh build has no timings yet), so that its minute overlaps the rest.
    set_tests_properties("slurm: a 4-task array fits 8 scans, merged equal to one machine's import; a cancelled task resumes without duplicates"
                         PROPERTIES COST 1000)
  endif()
endif()

if(BODYSPACE_BUILD_BENCH)
  file(GLOB BODYSPACE_BENCH_SOURCES CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/bench/*.cpp")
  foreach(src ${BODYSPACE_BENCH_SOURCES})
    get_filename_component(name "${src}" NAME_WE)
    add_executable(${name} "${src}")
    target_compile_options(${name} PRIVATE ${BODYSPACE_WARNINGS})
    target_link_libraries(${name} PRIVATE bodyspace_core ZLIB::ZLIB)
  endforeach()
endif()

if(BODYSPACE_BUILD_FUZZ)
  file(GLOB BODYSPACE_FUZZ_SOURCES CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/fuzz/*.cpp")
  foreach(src ${BODYSPACE_FUZZ_SOURCES})
    get_filename_component(name "${src}" NAME_WE)
    add_executable(${name} "${src}")
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(${name} PRIVATE bodyspace_core ZLIB::ZLIB)
  endforeach()
  # Writes valid fit blobs as fuzz_body_codec's seeds (not a fuzz target: no fuzz_ prefix).
  add_executable(make_body_codec_seeds fuzz/tools/make_body_codec_seeds.cpp)
  target_include_directories(make_body_codec_seeds PRIVATE fuzz)
  target_link_libraries(make_body_codec_seeds PRIVATE bodyspace_core)
endif()
