# cmake -DIN=file -DOUT=file.inc -DNAME=symbol -P embed_text.cmake
# Writes `constexpr char NAME[] = R"lnss(<contents>)lnss";` so a project file can be compiled in.
file(READ ${IN} _text)
file(WRITE ${OUT} "constexpr char ${NAME}[] = R\"lnss(${_text})lnss\";\n")
