# Tests: Check unit tests (tests/unit/check_*.c), one executable each, and
# end-to-end scripts (tests/cli/*.sh), all registered with ctest.  Every
# test reads only the tree: the samples it needs are in tests/data/.
#
# Check is for the unit tests only: building, installing and make paper
# do not need it.  Without it the unit tests are off, configure says so,
# and one test stands in for them and fails, so that ctest never passes
# without them; make check installs Check first (tools/install-deps
# --test), and the next configure of the same build finds it (a module
# not found is looked for again).
pkg_check_modules(CHECK IMPORTED_TARGET check)
file(GLOB BP_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/check_*.c)
if(NOT CHECK_FOUND)
  set(bp_why "the Check library (Debian package: check) was not found by pkg-config")
  message(STATUS "bonepose: the unit tests are off: ${bp_why}; "
    "make check installs it (as root; tools/install-deps --test names it otherwise)")
  add_test(NAME unit.check-missing COMMAND sh -c
    "echo 'bonepose: the unit tests are off: ${bp_why} when this build was configured; install it (tools/install-deps --test) and run make check again' >&2; exit 1")
  set(BP_UNIT_TESTS "")
endif()
foreach(src ${BP_UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE bonepose_core PkgConfig::CHECK)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src/lib)
  # The tests (never installed) read the source tree's data and samples.
  target_compile_definitions(${name} PRIVATE
    BP_SRCDATADIR="${PROJECT_SOURCE_DIR}/data"
    BP_TESTDATADIR="${PROJECT_SOURCE_DIR}/tests/data"
    BP_BUILD_DATADIR="${BP_BUILD_DATADIR}")
  add_test(NAME unit.${name} COMMAND ${name})
  # check_meta fails allocations of the library's objects on purpose.
  if(name STREQUAL "check_meta")
    target_link_options(${name} PRIVATE
      "LINKER:--wrap=malloc,--wrap=realloc,--wrap=strdup")
  endif()
  set_tests_properties(unit.${name} PROPERTIES
    ENVIRONMENT "BP_SRC=${PROJECT_SOURCE_DIR}")
endforeach()

# The end-to-end tests' time limit: ten times their normal run, for
# make check-valgrind, where every program runs under memcheck (5 to 20
# times slower); a hang still ends in a failure.
set(BP_CLI_TIMEOUT 1500)

# BP_BIN: the programs (BUILD/bin); BP_BUILD: the build tree (the install
# test installs it).  Every test here has its data in the tree; the tests
# of recordings that cannot be (tests/external) run in make check-external.
file(GLOB BP_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
list(FILTER BP_CLI_TESTS EXCLUDE REGEX "/lib\\.sh$")
# The bad-input catalogue runs as BP_BADINPUT_SHARDS tests of every
# N-th case (cli.badinput.K), so that they share the cores and each stays
# well inside the time limit under valgrind (make check-valgrind).
list(FILTER BP_CLI_TESTS EXCLUDE REGEX "/badinput\\.sh$")
set(BP_BADINPUT_SHARDS 4)
math(EXPR bp_last_shard "${BP_BADINPUT_SHARDS} - 1")
foreach(k RANGE ${bp_last_shard})
  add_test(NAME cli.badinput.${k} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/badinput.sh)
  set_tests_properties(cli.badinput.${k} PROPERTIES
    ENVIRONMENT "BP_BADINPUT_SHARD=${k}/${BP_BADINPUT_SHARDS};BP_BIN=${BP_BUILD_BINDIR};BP_BUILD=${PROJECT_BINARY_DIR};BP_SRC=${PROJECT_SOURCE_DIR};LC_ALL=C"
    SKIP_RETURN_CODE 77
    TIMEOUT ${BP_CLI_TIMEOUT})
endforeach()
foreach(script ${BP_CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli.${name} COMMAND bash ${script})
  set_tests_properties(cli.${name} PROPERTIES
    ENVIRONMENT "BP_BIN=${BP_BUILD_BINDIR};BP_BUILD=${PROJECT_BINARY_DIR};BP_SRC=${PROJECT_SOURCE_DIR};LC_ALL=C"
    SKIP_RETURN_CODE 77
    TIMEOUT ${BP_CLI_TIMEOUT})
endforeach()

# Test tools (not installed): bpcat passes any stream through the core
# reader and writer (tests/cli/readback.sh).
add_executable(bpcat tools/bpcat.c)
target_link_libraries(bpcat PRIVATE bonepose)

# Micro-benchmarks (tools/bench runs them; not ctest tests).
add_subdirectory(bench)

# The long exactness run of the number parser and printer: 10^7 numbers
# each (about 10-20 s; the default unit.check_num runs 10^5).
if(TARGET check_num)
  add_test(NAME unit.check_num.long COMMAND check_num 10000000)
  set_tests_properties(unit.check_num.long PROPERTIES TIMEOUT 1500)
endif()

# The install test again on a second build of bonepose as a shared
# library (BUILD_SHARED_LIBS=ON; about 20 s of compiling on 2 cores).
add_test(NAME cli.install-shared COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/install.sh)
set_tests_properties(cli.install-shared PROPERTIES
  ENVIRONMENT "BP_SHARED_TEST=1;BP_BIN=${BP_BUILD_BINDIR};BP_BUILD=${PROJECT_BINARY_DIR};BP_SRC=${PROJECT_SOURCE_DIR};LC_ALL=C"
  SKIP_RETURN_CODE 77
  TIMEOUT ${BP_CLI_TIMEOUT})
