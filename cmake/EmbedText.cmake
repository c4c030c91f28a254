# Writes a C++ source defining `extern const char* const SYMBOL` as the
# contents of INPUT (a text file), for data the binaries carry built in.
file(READ ${INPUT} CONTENT)
file(WRITE ${OUTPUT}
  "// Generated from ${INPUT} by cmake/EmbedText.cmake; do not edit.\n"
  "namespace kdtrace {\n"
  "extern const char* const ${SYMBOL};\n"
  "const char* const ${SYMBOL} = R\"EMBEDDED(${CONTENT})EMBEDDED\";\n"
  "}  // namespace kdtrace\n")
