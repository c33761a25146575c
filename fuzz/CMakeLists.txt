# libFuzzer target for the case-file reader (clang only): `make fuzz`, or
#   cmake --preset fuzz && cmake --build --preset fuzz --target fuzz_case_reader
#   build/fuzz/fuzz/fuzz_case_reader -dict=fuzz/case.dict build/fuzz/corpus build/fuzz/fuzz/seeds fuzz/corpus
# Only the reader's sources are built, instrumented, with AddressSanitizer and UBSan.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "DELTAPLUS_FUZZ needs clang (libFuzzer): configure with the 'fuzz' preset")
endif()

file(GLOB FUZZ_READER_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/deltaplus/case/case_*.cpp)
# The reader knows the built-in cases: its own copy of the embedded sources (a custom command's
# output in the parent folder cannot be used here).
set(FUZZ_EMBED_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_cases.cpp)
add_custom_command(
  OUTPUT ${FUZZ_EMBED_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${FUZZ_EMBED_CPP} -DCASES_DIR=${CMAKE_SOURCE_DIR}/cases
          -DTOOLS_DIR=${CMAKE_SOURCE_DIR}/tools -P ${CMAKE_SOURCE_DIR}/cmake/embed.cmake
  DEPENDS ${DELTAPLUS_CASE_FILES} ${CMAKE_SOURCE_DIR}/cmake/embed.cmake ${CMAKE_SOURCE_DIR}/tools/snapshot.py)
add_executable(fuzz_case_reader fuzz_case_reader.cpp ${FUZZ_READER_SOURCES} ${FUZZ_EMBED_CPP})
target_include_directories(fuzz_case_reader PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(fuzz_case_reader PRIVATE fmt::fmt PkgConfig::TOMLPP)
target_compile_definitions(fuzz_case_reader PRIVATE DELTAPLUS_VERSION="${PROJECT_VERSION}")
set(FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
target_compile_options(fuzz_case_reader PRIVATE ${FUZZ_FLAGS} -g -O1)
target_link_options(fuzz_case_reader PRIVATE ${FUZZ_FLAGS})

# Seeds: every shipped case and every bad case, copied at build time (the committed
# fuzz/corpus/ holds a few small extra ones).
file(GLOB FUZZ_SEEDS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cases/*.toml ${CMAKE_SOURCE_DIR}/tests/bad_cases/*.toml)
set(FUZZ_SEED_DIR ${CMAKE_CURRENT_BINARY_DIR}/seeds)
add_custom_command(TARGET fuzz_case_reader POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E make_directory ${FUZZ_SEED_DIR} ${CMAKE_BINARY_DIR}/corpus
  COMMAND ${CMAKE_COMMAND} -E copy ${FUZZ_SEEDS} ${FUZZ_SEED_DIR}
  COMMENT "Copying the fuzz seeds")
