# Writes OUT: a header with the text of IN as a raw string constant NAME in namespace
# pillar::generated. Run at build time, so editing IN rebuilds what uses it.
file(READ ${IN} text)
file(WRITE ${OUT} "// Generated from ${IN} by cmake/embed_text.cmake. Do not edit.\n#pragma once\n"
                  "namespace pillar::generated {\ninline constexpr const char* ${NAME} = R\"text(${text})text\";\n}\n")
