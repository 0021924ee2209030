# cmake -DSOURCE_DIR=... -DINPUT=version.h.in -DOUTPUT=version.h -DPROJECT_VERSION=... -P
# Writes OUTPUT from INPUT with the source tree's git revision (`git describe
# --always --dirty`; "unknown" outside a git checkout). configure_file leaves
# OUTPUT untouched when its content would not change, so nothing recompiles.
execute_process(COMMAND git -C ${SOURCE_DIR} describe --always --dirty
                OUTPUT_VARIABLE RAILOPT_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT RAILOPT_GIT_REVISION)
  set(RAILOPT_GIT_REVISION "unknown")
endif()
configure_file(${INPUT} ${OUTPUT} @ONLY)
