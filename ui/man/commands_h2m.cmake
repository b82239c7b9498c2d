# Writes the help2man include file of the man page: the [COMMANDS] section, one subsection per
# subcommand holding its own `shearlab COMMAND --help` verbatim, then the static sections of
# shearlab.h2m. Fails if a subcommand does not answer --help with exit code 0.
#   cmake -DSHEARLAB=path/to/shearlab -DSTATIC=ui/man/shearlab.h2m -DOUT=file.h2m -P this
foreach(var SHEARLAB STATIC OUT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "commands_h2m.cmake needs -D${var}=...")
  endif()
endforeach()
unset(ENV{DISPLAY})  # `shearlab gui --help` needs no display
unset(ENV{WAYLAND_DISPLAY})

set(text "[COMMANDS]\nEvery command answers \\fB\\-\\-help\\fR (or \\fBshearlab help COMMAND\\fR) with the text below.\n")
foreach(command run estimate analyse replay render gui sweep plot figures schema version)
  execute_process(COMMAND ${SHEARLAB} ${command} --help
                  OUTPUT_VARIABLE help ERROR_VARIABLE err RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "`shearlab ${command} --help` exited with ${rc}: ${err}")
  endif()
  # roff: a backslash is \e, - is \-; a line starting with . or ' would be a request.
  string(REPLACE "\\" "\\e" help "${help}")
  string(REPLACE "-" "\\-" help "${help}")  # a minus sign, as typed, not a hyphen
  if(NOT help MATCHES "\n$")
    string(APPEND help "\n")
  endif()
  string(PREPEND help "\n")
  string(REPLACE "\n." "\n\\&." help "${help}")
  string(REPLACE "\n'" "\n\\&'" help "${help}")
  string(SUBSTRING "${help}" 1 -1 help)
  string(APPEND text ".SS \"shearlab ${command}\"\n.nf\n${help}.fi\n")
endforeach()
file(READ ${STATIC} static)
file(WRITE ${OUT} "${text}\n${static}")
