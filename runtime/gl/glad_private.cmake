# Renames the generated glad loader's global symbols (glad_gl*, GLAD_GL_*, gladLoadGL*) with a
# gridshadow_ prefix, in its header and its source alike. The library's loader is then private:
# an application that links its own glad (or any loader defining glad_gl* symbols) next to
# gridshadow gets no duplicate symbols, and the two tables never overwrite each other. Run with
# -DGLAD_DIR=<glad output directory>.
foreach(file include/glad/gl.h src/gl.c)
  file(READ ${GLAD_DIR}/${file} text)
  string(REGEX REPLACE "([^A-Za-z0-9_])glad_gl" "\\1gridshadow_glad_gl" text "${text}")
  string(REGEX REPLACE "([^A-Za-z0-9_])GLAD_GL_" "\\1GRIDSHADOW_GLAD_GL_" text "${text}")
  string(REGEX REPLACE "([^A-Za-z0-9_])gladLoadGL" "\\1gridshadow_gladLoadGL" text "${text}")
  file(WRITE ${GLAD_DIR}/${file} "${text}")
endforeach()
