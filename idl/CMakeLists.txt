# DDS types: idlc generates C (acs.c / acs.h) into the build tree.
idlc_generate(TARGET acs_idl FILES acs.idl DEFAULT_EXTENSIBILITY final)
add_library(acs::idl ALIAS acs_idl)
