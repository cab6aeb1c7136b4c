# cmake -DIN=FILE -DOUT=FILE.cpp -DNAME=kName -P embed_text.cmake: FILE as the C++ string constant
# rendeq::cli::NAME, a raw string literal (run at build time: CMakeLists.txt, the report's page).
file(READ "${IN}" text)
string(FIND "${text}" ")rendeq_text\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${IN} holds the raw string's delimiter )rendeq_text\"")
endif()
file(WRITE "${OUT}.tmp" "// Generated from ${IN} by embed_text.cmake: do not edit.\n"
  "namespace rendeq::cli { extern const char* const ${NAME};\n"
  "const char* const ${NAME} = R\"rendeq_text(${text})rendeq_text\"; }\n")
file(COPY_FILE "${OUT}.tmp" "${OUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUT}.tmp")
