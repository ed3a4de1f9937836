# What `cmake --install` lays out besides the programs (FHS, under CMAKE_INSTALL_PREFIX), and the
# Debian package CPack makes of it (`cmake --build --preset release --target package`).

# The shipped models (the programs look for them at MS_INSTALL_MODELS_DIR, top-level CMakeLists.txt).
install(DIRECTORY models/ DESTINATION ${MS_INSTALL_MODELS_DIR} PATTERN README.md EXCLUDE)
install(FILES models/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} RENAME models.md) # the model card

# Slurm job scripts: the array job of `stylize --batch --shard` and `train --distributed` (README).
install(PROGRAMS slurm/stylize-array.sbatch slurm/train.sbatch DESTINATION ${CMAKE_INSTALL_DATADIR}/motionstyle/slurm)

# The Blender add-on, packed as the zip that Blender's Preferences > Add-ons > Install takes, and the
# import script that loads the add-on's import repairs from the zip beside it (README, "Blender").
# The build tree gets both in share/motionstyle/blender as well.
set(ms_blender_dir "${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_DATADIR}/motionstyle/blender")
set(ms_blender_files __init__.py bvh_axes.py fixes.py stylize.py transfer.py)
list(TRANSFORM ms_blender_files PREPEND motionstyle_blender/)
list(TRANSFORM ms_blender_files PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/blender/" OUTPUT_VARIABLE ms_blender_sources)
add_custom_command(OUTPUT "${ms_blender_dir}/motionstyle_blender.zip"
  COMMAND ${CMAKE_COMMAND} -E make_directory "${ms_blender_dir}"
  COMMAND ${CMAKE_COMMAND} -E tar cf "${ms_blender_dir}/motionstyle_blender.zip" --format=zip --mtime=2000-01-01
          ${ms_blender_files}
  WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/blender"
  DEPENDS ${ms_blender_sources} COMMENT "Packing the Blender add-on" VERBATIM)
add_custom_target(ms_blender_addon ALL DEPENDS "${ms_blender_dir}/motionstyle_blender.zip")
configure_file(blender/import_motionstyle.py "${ms_blender_dir}/import_motionstyle.py" COPYONLY)
install(FILES "${ms_blender_dir}/motionstyle_blender.zip" blender/import_motionstyle.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/motionstyle/blender)

# Desktop integration: a menu entry, the clip types a file manager opens with the studio, the icon.
install(FILES desktop/motionstyle-studio.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES desktop/motionstyle-mime.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/mime/packages RENAME motionstyle.xml)

if(MS_BUILD_STUDIO)
  # The icon is drawn by a small Qt program at build time, as PNGs in the hicolor sizes and an SVG.
  set(ms_icon_sizes 16 22 24 32 48 64 128 256 512)
  add_executable(draw_icon icon/draw_icon.cpp)
  target_link_libraries(draw_icon PRIVATE Qt6::Gui ms_warnings)
  set(ms_icon_dir "${CMAKE_CURRENT_BINARY_DIR}/icons")
  set(ms_icon_outputs "${ms_icon_dir}/hicolor/scalable/apps/motionstyle-studio.svg")
  foreach(size IN LISTS ms_icon_sizes)
    list(APPEND ms_icon_outputs "${ms_icon_dir}/hicolor/${size}x${size}/apps/motionstyle-studio.png")
  endforeach()
  add_custom_command(OUTPUT ${ms_icon_outputs}
    COMMAND draw_icon "${ms_icon_dir}" ${ms_icon_sizes}
    DEPENDS draw_icon COMMENT "Drawing the studio's icon" VERBATIM)
  add_custom_target(ms_icons ALL DEPENDS ${ms_icon_outputs})
  install(DIRECTORY "${ms_icon_dir}/hicolor" DESTINATION ${CMAKE_INSTALL_DATADIR}/icons)
endif()

# --- The Debian package ---------------------------------------------------------------------------

# The copyright file: the program's terms and the weights' non-commercial licence, whose one home is
# licence-models.txt (the studio's About box shows the same file). Continuation lines start with a
# space and an empty line is " ." (Debian's copyright format).
file(READ licence-models.txt ms_licence)
string(STRIP "${ms_licence}" ms_licence)
string(REGEX REPLACE "\n\n" "\n.\n" ms_licence "${ms_licence}")
string(REGEX REPLACE "\n" "\n " ms_licence "${ms_licence}")
set(MS_LICENCE_MODELS_INDENTED " ${ms_licence}")
configure_file(packaging/copyright.in "${CMAKE_CURRENT_BINARY_DIR}/copyright" @ONLY)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/copyright" DESTINATION ${CMAKE_INSTALL_DOCDIR})

# The changelog's newest entry must be this version (the package's version is project()'s).
file(STRINGS packaging/changelog ms_changelog_top LIMIT_COUNT 1)
if(NOT ms_changelog_top MATCHES "^motionstyle \\(${PROJECT_VERSION}\\) ")
  message(FATAL_ERROR "resources/packaging/changelog: its first entry is '${ms_changelog_top}', "
                      "expected version ${PROJECT_VERSION} (project() in CMakeLists.txt)")
endif()
set(ms_changelog_gz "${CMAKE_CURRENT_BINARY_DIR}/changelog.gz")
add_custom_command(OUTPUT "${ms_changelog_gz}"
  COMMAND gzip -9nc "${CMAKE_CURRENT_SOURCE_DIR}/packaging/changelog" > "${ms_changelog_gz}"
  DEPENDS packaging/changelog)
add_custom_target(ms_changelog ALL DEPENDS "${ms_changelog_gz}")
install(FILES "${ms_changelog_gz}" DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES packaging/lintian-overrides DESTINATION ${CMAKE_INSTALL_DATADIR}/lintian/overrides RENAME motionstyle)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME motionstyle)
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_PACKAGE_VENDOR "The MotionStyle developers")
set(CPACK_PACKAGE_CONTACT "MotionStyle developers <maintainers@motionstyle.invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "restyle human motion clips with a generative latent stylizer")
# The extended description, in lines of at most 80 columns (CPack indents them for the control file).
string(CONCAT CPACK_PACKAGE_DESCRIPTION
    "MotionStyle restyles motion capture clips of any humanoid skeleton (BVH, FBX,\n"
    "glTF) with a generative latent stylizer: from a reference clip, a style label\n"
    "or the style prior, several diverse results at once, on the clip's own rig.\n"
    "\n"
    "motionstyle-studio is the desktop application: clips as 3D skeletons on one\n"
    "timeline, results side by side, a map of style space, export to BVH, FBX and\n"
    "glTF. motionstyle is the command line for the same work, for scripts and\n"
    "pipelines.\n"
    "\n"
    "The trained models are included. They were trained on the Bandai-Namco\n"
    "Research Motion Datasets and are for non-commercial use only (CC BY-NC 4.0).")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_PRE_BUILD_SCRIPTS "${CMAKE_CURRENT_SOURCE_DIR}/packaging/strip.cmake") # strips like dh_strip
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT) # motionstyle_VERSION_ARCH.deb
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON) # Depends from the programs' shared libraries (dpkg-shlibdeps)
# What dpkg-shlibdeps cannot see: the studio's X11 platform plugin is loaded at run time, and without
# OpenBLAS LibTorch's batch-1 convolutions run about 3x slower.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "qt6-qpa-plugins")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libopenblas0-openmp")
set(CPACK_DEBIAN_COMPRESSION_TYPE gzip) # the float16 weights barely compress: xz would only be slower
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
