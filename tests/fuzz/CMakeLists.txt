# Fuzz targets (docs/fuzzing.md): one tests/fuzz/fuzz_<name>.c per parser.
# In every build each is linked with replay_main.c as fuzz_<name>_replay and
# registered in ctest to replay its stored corpus, tests/fuzz/corpus/<name>/;
# with BTW_FUZZ=ON (clang) each is also a libFuzzer binary fuzz_<name>
# (tools/fuzz.sh runs it).
set(fuzz_dir ${CMAKE_CURRENT_SOURCE_DIR})
# target name -> the libraries it needs
set(fuzz_libs_study btw)
set(fuzz_libs_modal btw_bridge)
set(fuzz_libs_import btw_bridge)
set(fuzz_libs_vtype btw_vehicle btw_wind)
set(fuzz_libs_comfort_csv btw_comfort)
set(fuzz_libs_prescribed btw)
set(fuzz_extra_prescribed ${CMAKE_SOURCE_DIR}/src/app/run_prescribed.c)
foreach(t study modal import vtype comfort_csv prescribed)
  set(srcs ${fuzz_dir}/fuzz_${t}.c ${fuzz_dir}/fuzz_util.c ${fuzz_extra_${t}})
  add_executable(fuzz_${t}_replay ${srcs} ${fuzz_dir}/replay_main.c)
  if(BTW_FUZZ)
    add_executable(fuzz_${t} ${srcs})
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    set(exes fuzz_${t}_replay fuzz_${t})
  else()
    set(exes fuzz_${t}_replay)
  endif()
  foreach(e ${exes})
    target_include_directories(${e} PRIVATE ${fuzz_dir} ${CMAKE_SOURCE_DIR}/src/app
                                            ${CMAKE_SOURCE_DIR}/src/comfort)
    target_link_libraries(${e} PRIVATE ${fuzz_libs_${t}})
  endforeach()
  add_test(NAME fuzz_${t} COMMAND fuzz_${t}_replay ${fuzz_dir}/corpus/${t}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(fuzz_${t} PROPERTIES LABELS fuzz TIMEOUT 600)
endforeach()
