# The command line: motionstyle (clip commands, no LibTorch) and motionstyle-model (the model
# commands, which motionstyle starts in its place), sharing the argument scanner and io's JSON writer.
add_library(ms_cli STATIC cli_common.cpp)
target_link_libraries(ms_cli PUBLIC ms_io PRIVATE ms_warnings) # ms_io: the JSON writer

add_executable(motionstyle motionstyle_main.cpp cli_info.cpp cli_convert.cpp)
target_link_libraries(motionstyle PRIVATE ms_cli ms_io ms_warnings)
# --version: the one version is the project's (CMakeLists.txt, project()).
target_compile_definitions(motionstyle PRIVATE MS_VERSION="${PROJECT_VERSION}" MS_HELPER_FROM_BIN="${MS_HELPER_FROM_BIN}")

# The style map's PNG is written with zlib, not Qt: LibTorch brings Qt 5 into this process.
find_package(ZLIB REQUIRED)
add_executable(motionstyle-model motionstyle_model_main.cpp cli_train.cpp cli_evaluate.cpp
  cli_evaluate_stylizer.cpp cli_stylize.cpp cli_stylize_batch.cpp stylize_clip.cpp cli_retarget.cpp cli_bench.cpp cli_map.cpp png_canvas.cpp)
target_link_libraries(motionstyle-model PRIVATE ms_cli ms_io ms_model ms_warnings ZLIB::ZLIB)
add_dependencies(motionstyle motionstyle-model) # building motionstyle gives every command

# The Qt 6 + VTK studio (VTK arrives through ms_render, privately).
if(MS_BUILD_STUDIO)
  add_executable(motionstyle-studio studio_main.cpp)
  target_link_libraries(motionstyle-studio PRIVATE ms_widgets ms_render ms_io ms_warnings)
  target_compile_definitions(motionstyle-studio PRIVATE MS_VERSION="${PROJECT_VERSION}")
endif()

install(TARGETS motionstyle RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS motionstyle-model RUNTIME DESTINATION ${MS_INSTALL_HELPER_DIR})
if(MS_BUILD_STUDIO)
  install(TARGETS motionstyle-studio RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# --- Man pages -------------------------------------------------------------------------------------
# help2man writes them from the programs' own --help, and app/man/help_sections.cmake adds every
# command's --help and the models' licence (resources/licence-models.txt), so they never drift from
# the programs. app/man/*.h2m hold the few hand-written sections. Needs help2man (and gzip).
find_program(MS_HELP2MAN help2man)
find_program(MS_GZIP gzip)
if(MS_HELP2MAN AND MS_GZIP)
  include(GNUInstallDirs)
  file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/man)
  # A reproducible date: the packager's SOURCE_DATE_EPOCH, else the last commit's, else today.
  set(ms_man_epoch "$ENV{SOURCE_DATE_EPOCH}")
  if(NOT ms_man_epoch)
    execute_process(COMMAND git log -1 --format=%ct WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                    OUTPUT_VARIABLE ms_man_epoch OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  endif()
  set(ms_man_env ${CMAKE_COMMAND} -E env)
  if(ms_man_epoch MATCHES "^[0-9]+$")
    list(APPEND ms_man_env SOURCE_DATE_EPOCH=${ms_man_epoch})
  endif()
  set(ms_man_pages motionstyle "restyle, retarget and convert human motion clips from the command line")
  if(MS_BUILD_STUDIO)
    list(APPEND ms_man_pages motionstyle-studio "the MotionStyle studio: restyle human motion in 3D viewports")
  endif()
  set(ms_man_files "")
  while(ms_man_pages)
    list(POP_FRONT ms_man_pages program name)
    set(page ${PROJECT_BINARY_DIR}/man/${program}.1)
    set(sections ${CMAKE_CURRENT_BINARY_DIR}/${program}.sections.h2m)
    set(extra "")
    set(programs ${program})
    if(program STREQUAL "motionstyle")
      set(extra -DCOMMANDS=ON)
      list(APPEND programs motionstyle-model) # the model commands' --help
    endif()
    add_custom_command(OUTPUT ${page} ${page}.gz
      COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:${program}> ${extra}
              -DLICENCE=${PROJECT_SOURCE_DIR}/resources/licence-models.txt -DOUT=${sections}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/man/help_sections.cmake
      COMMAND ${ms_man_env} ${MS_HELP2MAN} --no-info --name=${name} --version-string=${PROJECT_VERSION}
              --source=MotionStyle --include=${CMAKE_CURRENT_SOURCE_DIR}/man/${program}.h2m
              --include=${sections} --output=${page} $<TARGET_FILE:${program}>
      COMMAND ${MS_GZIP} -9nkf ${page}
      DEPENDS ${programs}
              man/help_sections.cmake man/${program}.h2m ${PROJECT_SOURCE_DIR}/resources/licence-models.txt
      COMMENT "Man page ${program}.1 (help2man)" VERBATIM)
    list(APPEND ms_man_files ${page} ${page}.gz)
    install(FILES ${page}.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
  endwhile()
  add_custom_target(man ALL DEPENDS ${ms_man_files})
else()
  message(STATUS "motionstyle: help2man or gzip not found, the man pages are not built")
endif()
