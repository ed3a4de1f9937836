# Writes a help2man include file (OUT) of the sections that --help alone does not give:
#   COMMANDS (with -DCOMMANDS=ON): every command's own `PROGRAM COMMAND --help`, the commands
#     read from the "commands:" section of `PROGRAM --help`, so that the page never drifts from the
#     program; a command's help that names `PROGRAM COMMAND SUB --help` brings that help too.
#   MODEL WEIGHTS LICENCE: the text of LICENCE (resources/licence-models.txt).
# Usage: cmake -DPROGRAM=bin/motionstyle [-DCOMMANDS=ON] -DLICENCE=FILE -DOUT=FILE -P help_sections.cmake

foreach(var PROGRAM LICENCE OUT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "help_sections.cmake: -D${var}=... is required")
  endif()
endforeach()
get_filename_component(name "${PROGRAM}" NAME)

# Plain text as roff: backslashes, minus signs and quotes stay what they are (options copy and
# paste), and no line may start with a control character ('.' or ') or with what help2man reads
# as the start of an include section ('[') or pattern ('/').
function(roff_escape text out)
  string(REPLACE "\\" "\\e" text "${text}")
  string(REPLACE "-" "\\-" text "${text}")
  string(REPLACE "'" "\\(aq" text "${text}")
  string(REPLACE "`" "\\(ga" text "${text}")
  string(REGEX REPLACE "^([.[/])" "\\\\&\\1" text "${text}")
  foreach(c "." "[" "/")
    string(REPLACE "\n${c}" "\n\\&${c}" text "${text}")
  endforeach()
  set(${out} "${text}" PARENT_SCOPE)
endfunction()

function(run_help out)
  execute_process(COMMAND "${PROGRAM}" ${ARGN} --help RESULT_VARIABLE rc OUTPUT_VARIABLE text
                  ERROR_VARIABLE err)
  string(STRIP "${text}" text)
  if(NOT rc EQUAL 0 OR text STREQUAL "")
    string(REPLACE ";" " " args "${ARGN}")
    message(FATAL_ERROR "'${name} ${args} --help' failed (exit ${rc}): ${err}")
  endif()
  set(${out} "${text}" PARENT_SCOPE)
endfunction()

# One command's help (`help`), preformatted: its columns are laid out by hand.
function(command_block out help)
  roff_escape("${help}" text)
  string(REPLACE ";" " " title "${name} ${ARGN}")
  set(${out} ".SS \"${title}\"\n.nf\n${text}\n.fi\n" PARENT_SCOPE)
endfunction()

set(include "")
if(COMMANDS)
  run_help(main)
  string(FIND "${main}" "\ncommands:\n" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "'${name} --help' has no \"commands:\" section")
  endif()
  math(EXPR at "${at} + 10")  # keep the newline before the first command
  string(SUBSTRING "${main}" ${at} -1 list)
  string(FIND "${list}" "\n\n" end)
  string(SUBSTRING "${list}" 0 ${end} list)
  string(REGEX MATCHALL "\n  [a-z][a-z0-9-]*" commands "${list}")
  if(NOT commands)
    message(FATAL_ERROR "'${name} --help' lists no commands")
  endif()
  string(APPEND include "[COMMANDS]\n")
  foreach(command IN LISTS commands)
    string(STRIP "${command}" command)
    run_help(help ${command})
    command_block(block "${help}" ${command})
    string(APPEND include "${block}")
    string(REGEX MATCHALL "${name} ${command} [a-z][a-z0-9-]* --help" subs "${help}")
    list(REMOVE_DUPLICATES subs)
    foreach(sub IN LISTS subs)
      string(REGEX REPLACE "^${name} ${command} ([a-z0-9-]+) --help$" "\\1" sub "${sub}")
      run_help(subhelp ${command} ${sub})
      command_block(block "${subhelp}" ${command} ${sub})
      string(APPEND include "${block}")
    endforeach()
  endforeach()
endif()

# The licence's paragraphs, filled by the man reader.
file(READ "${LICENCE}" licence)
string(STRIP "${licence}" licence)
roff_escape("${licence}" licence)
string(REGEX REPLACE "\n\n+" "\n.PP\n" licence "${licence}")
string(APPEND include "[MODEL WEIGHTS LICENCE]\n${licence}\n")

file(WRITE "${OUT}" "${include}")
