cmake_minimum_required(VERSION 3.25)
# C is enabled because VTK's FindMPI chain needs the C component.
project(motionstyle VERSION 0.1.0 LANGUAGES C CXX)

option(MS_BUILD_STUDIO "Build the Qt 6 + VTK studio (motionstyle-studio)" ON)
option(MS_BUILD_TESTS "Build the Qt Test suites" ON)
option(MS_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(MS_STRICT_BUILD "Treat warnings as errors" OFF)
option(MS_HARDENING "Build with Debian's hardening flags (fortify, stack protector, bind now)" OFF)
set(MS_SANITIZER "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin) # motionstyle, motionstyle-studio, tests
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# Warnings for our own targets only (third-party headers come in as SYSTEM includes).
add_library(ms_warnings INTERFACE)
target_compile_options(ms_warnings INTERFACE -Wall -Wextra -Wnon-virtual-dtor
                       $<$<CXX_COMPILER_ID:GNU>:-Wshadow=local> $<$<BOOL:${MS_STRICT_BUILD}>:-Werror>)
if(MS_HARDENING) # what dpkg-buildflags gives a Debian package (relro and PIE are gcc's defaults there)
  add_compile_options(-D_FORTIFY_SOURCE=2 -fstack-protector-strong)
  add_link_options(-Wl,-z,now)
endif()
if(MS_SANITIZER)
  add_compile_options(-fsanitize=${MS_SANITIZER} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${MS_SANITIZER})
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(assimp 5.2 REQUIRED)
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Concurrent Gui Widgets OpenGL OpenGLWidgets Test)
qt_standard_project_setup()

if(MS_BUILD_STUDIO)
  find_package(MPI REQUIRED COMPONENTS C)   # before VTK, whose config looks for MPI's C part
  # Only VTK's non-Qt modules: Debian builds VTK's Qt support against Qt 5, which cannot share a
  # process with Qt 6.
  find_package(VTK 9.1 REQUIRED COMPONENTS
    CommonCore CommonColor CommonDataModel CommonExecutionModel CommonTransforms
    FiltersCore FiltersSources FiltersGeneral
    RenderingCore RenderingOpenGL2 RenderingFreeType InteractionStyle IOImage)
endif()

# The installed layout (FHS). The programs find what they need relative to their own folder (bin/), so
# an installed tree and the build tree work alike: the build tree gets share/motionstyle/models as a
# link to the source's resources/models.
include(GNUInstallDirs)
set(MS_INSTALL_MODELS_DIR "${CMAKE_INSTALL_DATADIR}/motionstyle/models")
set(MS_INSTALL_HELPER_DIR "${CMAKE_INSTALL_LIBEXECDIR}/motionstyle") # motionstyle-model: not on the PATH
file(RELATIVE_PATH MS_MODELS_FROM_BIN "/${CMAKE_INSTALL_BINDIR}" "/${MS_INSTALL_MODELS_DIR}")
file(RELATIVE_PATH MS_HELPER_FROM_BIN "/${CMAKE_INSTALL_BINDIR}" "/${MS_INSTALL_HELPER_DIR}")
file(RELATIVE_PATH MS_MODELS_FROM_HELPER "/${MS_INSTALL_HELPER_DIR}" "/${MS_INSTALL_MODELS_DIR}")
file(MAKE_DIRECTORY "${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_DATADIR}/motionstyle")
file(CREATE_LINK "${PROJECT_SOURCE_DIR}/resources/models" "${PROJECT_BINARY_DIR}/${MS_INSTALL_MODELS_DIR}" SYMBOLIC)

# Dependencies point one way: io <- model, io <- render <- widgets <- app.
add_subdirectory(io)
add_subdirectory(model)
if(MS_BUILD_STUDIO)
  add_subdirectory(render)
  add_subdirectory(widgets)
endif()
add_subdirectory(app)
add_subdirectory(resources) # installed data, desktop integration and the Debian package

if(MS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

message(STATUS "motionstyle: studio=${MS_BUILD_STUDIO} tests=${MS_BUILD_TESTS} fuzzers=${MS_BUILD_FUZZERS} "
               "strict=${MS_STRICT_BUILD} sanitizer='${MS_SANITIZER}' build type=${CMAKE_BUILD_TYPE}")
