# Every *.cpp under unit/, oracle/ and physics/ is a GoogleTest file; each directory is one
# executable so that ctest -R unit|oracle|physics selects a level.
include(GoogleTest)
foreach(level unit oracle physics)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${level}/*.cpp)
  if(sources)
    add_executable(test_${level} ${sources})
    target_link_libraries(test_${level} PRIVATE wetgran_io wetgran_progress GTest::gtest_main GTest::gmock)
    target_include_directories(test_${level} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    gtest_discover_tests(test_${level} TEST_PREFIX "${level}." DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS ${level})
  endif()
endforeach()

# End-to-end tests of the program itself.
add_test(NAME app.cli_resume COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/cli_resume_test.sh $<TARGET_FILE:wetgran>)
set_tests_properties(app.cli_resume PROPERTIES LABELS app TIMEOUT 900)  # ~2 min in Release, 5+ under the sanitizers
add_test(NAME app.keep_sweep COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/keep_sweep_test.sh ${PROJECT_SOURCE_DIR}/scripts/keep-sweep)
set_tests_properties(app.keep_sweep PROPERTIES LABELS app TIMEOUT 60)
add_test(NAME app.packing_from_run COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/packing_from_run_test.sh $<TARGET_FILE:wetgran>)
set_tests_properties(app.packing_from_run PROPERTIES LABELS app TIMEOUT 600)

# The Python sweep and analysis tools (python/wetgran_sweep): unittest with Debian's /usr/bin/python3
# (numpy, scipy, matplotlib; snakemake for the end-to-end sweep), one ctest entry per test file.
# WETGRAN_EXE is the program under test; ctest -L python selects them.
file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
foreach(file ${python_tests})
  get_filename_component(module ${file} NAME_WE)
  string(REPLACE "test_" "" name ${module})
  add_test(NAME python.${name}
           COMMAND /usr/bin/python3 -m unittest discover -v -s ${CMAKE_CURRENT_SOURCE_DIR}/python -p ${module}.py
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.${name} PROPERTIES LABELS python TIMEOUT 300
                       ENVIRONMENT "WETGRAN_EXE=$<TARGET_FILE:wetgran>;PYTHONDONTWRITEBYTECODE=1")
endforeach()
