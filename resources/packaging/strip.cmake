# CPack pre-build script: strips the packaged programs as Debian's dh_strip does (symbols, and the
# .comment and .note sections), in the staging folder just before the .deb is made.
file(GLOB ms_programs "${CPACK_TEMPORARY_DIRECTORY}/usr/bin/*" "${CPACK_TEMPORARY_DIRECTORY}/usr/libexec/*/*")
foreach(program IN LISTS ms_programs)
  execute_process(COMMAND strip --remove-section=.comment --remove-section=.note --strip-unneeded "${program}"
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "strip failed on ${program}")
  endif()
endforeach()
