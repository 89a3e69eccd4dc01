# bonepose: build of libbonepose, the programs, the tests and the docs.
#
# The version is set here and nowhere else: version.h (BP_VERSION, so
# every program's --version and provenance), bonepose.pc and the man pages
# are generated from it.
cmake_minimum_required(VERSION 3.18)
project(bonepose VERSION 0.1.0 LANGUAGES C)

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)

option(BONEPOSE_WERROR "Turn warnings into errors" OFF)
option(BONEPOSE_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(BONEPOSE_BUILD_TESTS "Build the tests" ON)
# BUILD_SHARED_LIBS (CMake's own switch, OFF by default) makes libbonepose
# a shared library, libbonepose.so.VERSION with the soname below.
option(BUILD_SHARED_LIBS "Build libbonepose as a shared library" OFF)
# The soname's version: the library's ABI, not the release.  Raise it
# whenever an installed header changes in a way that breaks programs
# linked against an earlier libbonepose.
set(BONEPOSE_SOVERSION 0)

# Strict C11: no GNU extensions, so no floating-point contraction (FMA) that
# would change results between machines and optimisation levels.
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off)
add_compile_definitions(_POSIX_C_SOURCE=200809L)
if(BONEPOSE_WERROR)
  add_compile_options(-Werror)
endif()
set(BP_SANITIZE_FLAGS "")
if(BONEPOSE_SANITIZE)
  set(BP_SANITIZE_FLAGS -fsanitize=address,undefined)
  # The code under test is the optimised code (the build type's -O2).
  # LeakSanitizer checks the runs that do not end through bp_fatal*():
  # those leave what they hold to exit() (src/prog/diag.c), and an
  # optimiser need not keep a pointer alive across a call that does not
  # return.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
find_package(LAPACK REQUIRED)

# ---- layout -------------------------------------------------------------
# The build tree mirrors an installed tree, so that the programs find their
# data the same way in both (datafile.c): programs in BUILD/bin, the data
# files in BUILD/share/bonepose (a link to data/), the man pages in
# BUILD/share/man.  An installed program looks for its data at the same
# relative place from its own directory, so an installed tree can move.
file(RELATIVE_PATH BP_DATADIR_REL "${CMAKE_INSTALL_FULL_BINDIR}"
     "${CMAKE_INSTALL_FULL_DATADIR}/bonepose")
set(BP_BUILD_BINDIR "${PROJECT_BINARY_DIR}/bin")
get_filename_component(BP_BUILD_DATADIR "${BP_BUILD_BINDIR}/${BP_DATADIR_REL}"
                       ABSOLUTE)
string(FIND "${BP_BUILD_DATADIR}/" "${PROJECT_BINARY_DIR}/" bp_inside)
if(NOT bp_inside EQUAL 0)
  message(FATAL_ERROR "the data directory ${CMAKE_INSTALL_FULL_DATADIR}/bonepose "
    "is too far from the program directory ${CMAKE_INSTALL_FULL_BINDIR} "
    "for the build tree to mirror it (${BP_DATADIR_REL})")
endif()
get_filename_component(bp_parent "${BP_BUILD_DATADIR}" DIRECTORY)
file(MAKE_DIRECTORY "${bp_parent}")
if(NOT EXISTS "${BP_BUILD_DATADIR}")
  file(CREATE_LINK "${PROJECT_SOURCE_DIR}/data" "${BP_BUILD_DATADIR}"
       SYMBOLIC COPY_ON_ERROR)
endif()
set(BP_BUILD_MANDIR "${PROJECT_BINARY_DIR}/share/man")

# ---- generated files: version.h, man pages ------------------------------
configure_file(include/bonepose/version.h.in
               "${PROJECT_BINARY_DIR}/include/bonepose/version.h" @ONLY)
file(GLOB BP_MAN_PAGES CONFIGURE_DEPENDS RELATIVE "${PROJECT_SOURCE_DIR}/man"
     "${PROJECT_SOURCE_DIR}/man/man[1-9]/*.[1-9]")
foreach(page ${BP_MAN_PAGES})
  configure_file(man/${page} "${BP_BUILD_MANDIR}/${page}" @ONLY)
endforeach()

# ---- the library, in two tiers ------------------------------------------
# The core (src/lib, headers include/bonepose): libbonepose, installed.
# The program-support tier (src/prog, header bpprog.h): a static library
# that only bonepose's own programs link, never installed.
file(GLOB BP_LIB_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/lib/*.c)
file(GLOB BP_PROG_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/prog/*.c)
# The core is compiled once (bonepose_objects) with its symbols hidden:
# only what an installed header declares, between its "#pragma GCC
# visibility push(default)" and "pop", is exported from a shared
# libbonepose (tests/cli/install.sh compares the two).  The programs, the
# unit tests and the benchmarks also call the core's internal functions
# (src/lib/*.h), so they link bonepose_core: the static libbonepose
# itself, or, in a shared build, a static archive of the same objects.
add_library(bonepose_objects OBJECT ${BP_LIB_SOURCES})
set_target_properties(bonepose_objects PROPERTIES
  C_VISIBILITY_PRESET hidden POSITION_INDEPENDENT_CODE ${BUILD_SHARED_LIBS})
target_include_directories(bonepose_objects PRIVATE ${PROJECT_SOURCE_DIR}/src/lib)
# Where datafile.c looks: the installed data directory, and the same place
# relative to the running program's directory.  The source tree's data/ is
# not compiled in: the build tree reaches it through BUILD/share/bonepose.
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/lib/datafile.c
  PROPERTIES COMPILE_DEFINITIONS
  "BP_DATADIR=\"${CMAKE_INSTALL_FULL_DATADIR}/bonepose\";BP_DATADIR_REL=\"${BP_DATADIR_REL}\"")
add_library(bonepose $<TARGET_OBJECTS:bonepose_objects>)
set_target_properties(bonepose PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${BONEPOSE_SOVERSION})
set(bp_core_targets bonepose_objects bonepose)
if(BUILD_SHARED_LIBS)
  add_library(bonepose_core STATIC $<TARGET_OBJECTS:bonepose_objects>)
  list(APPEND bp_core_targets bonepose_core)
else()
  add_library(bonepose_core ALIAS bonepose)
endif()
foreach(t ${bp_core_targets})
  target_include_directories(${t} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${t} PUBLIC PkgConfig::GSL PkgConfig::NLOPT
    ${LAPACK_LIBRARIES} m)
endforeach()

add_library(bonepose_prog STATIC ${BP_PROG_SOURCES})
target_include_directories(bonepose_prog PUBLIC ${PROJECT_SOURCE_DIR}/src/prog
  ${PROJECT_SOURCE_DIR}/src/lib)
target_link_libraries(bonepose_prog PUBLIC bonepose_core)

# One thin program per file in src/, built into BUILD/bin.
file(GLOB BP_PROGRAMS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.c)
set(BP_PROGRAM_NAMES "")
foreach(src ${BP_PROGRAMS})
  get_filename_component(prog ${src} NAME_WE)
  add_executable(${prog} ${src})
  target_link_libraries(${prog} PRIVATE bonepose_prog)
  set_target_properties(${prog} PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY "${BP_BUILD_BINDIR}")
  list(APPEND BP_PROGRAM_NAMES ${prog})
endforeach()

# ---- bonepose.pc --------------------------------------------------------
# A static libbonepose needs its dependencies on the link line of every
# program, so "pkg-config --libs bonepose" gives them (Requires, Libs); a
# shared one carries them itself (Requires.private, Libs.private).
set(BP_PC_LAPACK "")
foreach(lib ${LAPACK_LIBRARIES})
  if(lib MATCHES "^-")
    list(APPEND BP_PC_LAPACK "${lib}")
  else()
    get_filename_component(name "${lib}" NAME_WE)
    string(REGEX REPLACE "^lib" "" name "${name}")
    list(APPEND BP_PC_LAPACK "-l${name}")
  endif()
endforeach()
list(REMOVE_DUPLICATES BP_PC_LAPACK)
# (A sanitizer build's library needs the sanitizers' run-time libraries:
# its .pc says so, so that a program linked against it links.)
string(REPLACE ";" " " BP_PC_DEPLIBS "${BP_PC_LAPACK};-lm;${BP_SANITIZE_FLAGS}")
string(STRIP "${BP_PC_DEPLIBS}" BP_PC_DEPLIBS)
if(BUILD_SHARED_LIBS)
  set(BP_PC_REQUIRES "")
  set(BP_PC_REQUIRES_PRIVATE "gsl nlopt")
  set(BP_PC_LIBS "-L\${libdir} -lbonepose")
  set(BP_PC_LIBS_PRIVATE "${BP_PC_DEPLIBS}")
else()
  set(BP_PC_REQUIRES "gsl nlopt")
  set(BP_PC_REQUIRES_PRIVATE "")
  set(BP_PC_LIBS "-L\${libdir} -lbonepose ${BP_PC_DEPLIBS}")
  set(BP_PC_LIBS_PRIVATE "")
endif()
foreach(d LIBDIR INCLUDEDIR)
  if(IS_ABSOLUTE "${CMAKE_INSTALL_${d}}")
    set(BP_PC_${d} "${CMAKE_INSTALL_${d}}")
  else()
    set(BP_PC_${d} "\${prefix}/${CMAKE_INSTALL_${d}}")
  endif()
endforeach()
# The prefix is filled in at install time, so that
# "cmake --install BUILD --prefix DIR" installs a bonepose.pc of DIR.
set(prefix "@prefix@")
configure_file(bonepose.pc.in "${PROJECT_BINARY_DIR}/bonepose.pc.in" @ONLY)
unset(prefix)

# ---- install --------------------------------------------------------------
install(TARGETS ${BP_PROGRAM_NAMES} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS bonepose
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/bonepose DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.h")
install(FILES "${PROJECT_BINARY_DIR}/include/bonepose/version.h"
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/bonepose)
install(DIRECTORY "${BP_BUILD_MANDIR}/" DESTINATION ${CMAKE_INSTALL_MANDIR})
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/bonepose)
install(CODE "
  set(prefix \"\${CMAKE_INSTALL_PREFIX}\")
  configure_file(\"${PROJECT_BINARY_DIR}/bonepose.pc.in\"
                 \"${PROJECT_BINARY_DIR}/bonepose.pc\" @ONLY)")
install(FILES "${PROJECT_BINARY_DIR}/bonepose.pc"
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
# The user's tools, under names of their own (bonepose-sweep, ...); the
# helpers they run go to libexec, the ready grids beside the data.  A tool
# finds the programs, its helpers and the data relative to its own
# directory: its installed copy has the line "BP_LAYOUT=source" replaced
# by the relative places of this configuration, its installed name (for
# its messages and usage) and the version (--version).
file(RELATIVE_PATH bp_bin_to_libexec "${CMAKE_INSTALL_FULL_BINDIR}"
     "${CMAKE_INSTALL_FULL_LIBEXECDIR}/bonepose")
set(BP_LAYOUT_INSTALLED "BP_LAYOUT=installed BP_LIBEXEC_REL=${bp_bin_to_libexec} BP_DATA_REL=${BP_DATADIR_REL} BP_VERSION=${PROJECT_VERSION}")
foreach(tool sweep paper-study session)
  file(READ tools/${tool} bp_text)
  string(FIND "${bp_text}" "\nBP_LAYOUT=source\n" bp_at)
  if(bp_at EQUAL -1)
    message(FATAL_ERROR "tools/${tool} has no line BP_LAYOUT=source")
  endif()
  string(REPLACE "\nBP_LAYOUT=source\n" "\n${BP_LAYOUT_INSTALLED} BP_NAME=bonepose-${tool}\n" bp_text "${bp_text}")
  file(WRITE "${PROJECT_BINARY_DIR}/tools/bonepose-${tool}" "${bp_text}")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS tools/${tool})
  install(PROGRAMS "${PROJECT_BINARY_DIR}/tools/bonepose-${tool}"
    DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()
install(PROGRAMS tools/paper-report tools/paper-chain-report tools/paper-figures tools/plot-artifacts
  tools/synth-markers
  DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/bonepose)
install(FILES tools/paper-report.awk tools/paper-chain-rows.tsv tools/sta-wrong-table.awk
  DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/bonepose)
install(DIRECTORY tools/grids/ DESTINATION ${CMAKE_INSTALL_DATADIR}/bonepose/grids)
install(DIRECTORY doc/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

if(BONEPOSE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
