# Run by ctest after the suite's discovered tests are defined (tests/CMakeLists.txt: TEST_INCLUDE_FILES): every
# name of the stream tier (tests/stream_tests.cmake) must be a test the suite has, else ctest stops here, naming it
# (a renamed or removed test would otherwise leave its tier, and the sanitizer build would run it unnoticed).
include(${CMAKE_CURRENT_LIST_DIR}/stream_tests.cmake)
if(DEFINED dedstream_stream_tests)  # (not yet when dedstream_tests is not built)
  set(missing "")
  foreach(name IN LISTS DEDSTREAM_STREAM_TESTS)
    list(FIND dedstream_stream_tests "${name}" at)
    if(at EQUAL -1)
      list(APPEND missing ${name})
    endif()
  endforeach()
  if(missing)
    list(JOIN missing ", " missing)
    message(FATAL_ERROR "tests/stream_tests.cmake names tests that dedstream_tests does not have: ${missing} "
                        "(renamed or removed? correct the list)")
  endif()
endif()
# The long validations among them (tests/stream_tests.cmake) carry the label `validation` too: the release preset
# leaves them out, the validation preset runs them.
if(DEFINED dedstream_stream_tests)
  foreach(name IN LISTS DEDSTREAM_VALIDATION_TESTS)
    list(FIND DEDSTREAM_STREAM_TESTS "${name}" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "tests/stream_tests.cmake: validation test ${name} is not in the stream tier")
    endif()
    set_tests_properties(${name} PROPERTIES LABELS "stream;validation")
  endforeach()
endif()
