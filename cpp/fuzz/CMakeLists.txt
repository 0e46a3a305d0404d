# The C++ entry points under a fuzzer: each fuzz_<name>.cpp defines LLVMFuzzerTestOneInput.
# With MEMNAV_FUZZ (clang) each builds as a libFuzzer executable, fuzz_<name>, that
# scripts/fuzz.sh --cpp runs. Otherwise, beside the tests, each builds as replay_<name>,
# which runs the committed inputs of tests/fuzz/corpus/cpp/<name> (every input that once
# failed among them) as a ctest, under any compiler and under the sanitizer build.
set(MEMNAV_FUZZ_TARGETS grid_integrate gpdf_fit controller_step)
foreach(name IN LISTS MEMNAV_FUZZ_TARGETS)
  if(MEMNAV_FUZZ)
    set(exe fuzz_${name})
    add_executable(${exe} fuzz_${name}.cpp fuzz_support.cpp)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  else()
    set(exe replay_${name})
    add_executable(${exe} fuzz_${name}.cpp fuzz_support.cpp replay_main.cpp)
    add_test(NAME fuzz_corpus.${name} COMMAND ${exe} ${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/cpp/${name})
  endif()
  target_link_libraries(${exe} PRIVATE memnav_core)
endforeach()
