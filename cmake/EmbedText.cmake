# Turns a text file into a C++ header holding it as a raw string literal.
file(READ ${INPUT} text)
get_filename_component(dir ${OUTPUT} DIRECTORY)
file(MAKE_DIRECTORY ${dir})
file(WRITE ${OUTPUT} "// Generated from ${INPUT}; do not edit.\n#pragma once\nnamespace bearingsim::app {\ninline constexpr const char* kEmbeddedDefaultScene = R\"bearingsim_scene(${text})bearingsim_scene\";\n}\n")
