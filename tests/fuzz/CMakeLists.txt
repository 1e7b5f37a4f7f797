# libFuzzer harnesses (clang only; configure with -DQUATVK_FUZZ=ON, CXX=clang++): every quatvk
# target of such a build is instrumented for coverage, ASan and UBSan (top-level CMakeLists.txt);
# the harnesses link libFuzzer's main. Run them with tests/fuzz/run.sh BUILD RUNS.
find_package(CLI11 REQUIRED)

function(quatvk_fuzzer name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE quatvk::quatvk)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

quatvk_fuzzer(fuzz_gltf fuzz_gltf.cpp)
quatvk_fuzzer(fuzz_qvk fuzz_qvk.cpp)
# The CLI's parsing: the tool's text and math sources, without its main.
quatvk_fuzzer(fuzz_numbers fuzz_numbers.cpp ${PROJECT_SOURCE_DIR}/src/tools/text.cpp
              ${PROJECT_SOURCE_DIR}/src/tools/csv.cpp ${PROJECT_SOURCE_DIR}/src/tools/rotation_io.cpp)
target_link_libraries(fuzz_numbers PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)
# The assimp importer's conversion (QUATVK_ASSIMP) on aiScenes built from the bytes, not on files:
# assimp's own parsers are not what is fuzzed (libassimp is Debian's, not instrumented).
if(TARGET quatvk_assimp)
  quatvk_fuzzer(fuzz_assimp fuzz_assimp.cpp)
  # libtinygltf before libassimp (and the libdraco it links): see quatvk_assimp in CMakeLists.txt.
  target_link_libraries(fuzz_assimp PRIVATE TinyGLTF::TinyGLTF quatvk::assimp)
endif()
