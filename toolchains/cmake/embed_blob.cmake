# cmake -DIN=FILE -DOUT=FILE.cpp -DSYMBOL=name -P embed_blob.cmake
# Writes FILE's bytes as a C++ array (the same bytes `hpe blob cpp` emits), so
# a blob can be linked into the firmware:
#   extern const unsigned char name[];  extern const unsigned long name_size;
file(READ "${IN}" hex HEX)
string(LENGTH "${hex}" n)
math(EXPR bytes "${n} / 2")
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," body "${hex}")
string(REGEX REPLACE "((0x..,){16})" "\\1\n" body "${body}")
get_filename_component(name "${IN}" NAME)
file(WRITE "${OUT}.tmp"
  "// Generated from ${name} by toolchains/cmake/embed_blob.cmake: do not edit.\n"
  "#include <cstddef>\n#include <cstdint>\n"
  "extern const uint8_t ${SYMBOL}[];\nextern const size_t ${SYMBOL}_size;\n"
  "alignas(8) const uint8_t ${SYMBOL}[] = {\n${body}\n};\n"
  "const size_t ${SYMBOL}_size = ${bytes};\n")
file(RENAME "${OUT}.tmp" "${OUT}")
