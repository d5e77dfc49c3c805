# SPDX-License-Identifier: BSD-3-Clause
# The runnable C examples (examples/c/*.c), each a ctest fed the demo's
# correspondences (`epipolar demo` writes epipolar-demo.txt); the Python
# examples are ctests of bindings/python.
file(GLOB _epi_c_examples CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/c/*.c)
if(TARGET epipolar_cli)
  add_test(NAME example_demo_data COMMAND epipolar_cli demo --quiet WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(example_demo_data PROPERTIES FIXTURES_SETUP epi_demo_data LABELS examples)
endif()
foreach(_src ${_epi_c_examples})
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(example_c_${_name} ${_src})
  target_link_libraries(example_c_${_name} PRIVATE epipolar)
  if(TARGET epipolar_cli)
    add_test(NAME example_c_${_name}
      COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:example_c_${_name}>
              -DINPUT=${CMAKE_CURRENT_BINARY_DIR}/epipolar-demo.txt -P ${CMAKE_CURRENT_SOURCE_DIR}/run_stdin.cmake)
    set_tests_properties(example_c_${_name} PROPERTIES FIXTURES_REQUIRED epi_demo_data LABELS examples)
  endif()
endforeach()
