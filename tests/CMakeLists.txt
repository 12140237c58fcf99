# One test program per module folder (tests/<folder>/*.cpp), sharing one Catch2 main. (tests/allocation
# is one on purpose: it replaces the global operator new, which must not reach the other programs.)
# tests/fuzz holds the libFuzzer targets (PAINTSPH_FUZZ, scripts/fuzz.sh), not a Catch2 program.
# Test cases are registered with ctest one by one, so `ctest -j` runs them in parallel.
find_package(Catch2 2 REQUIRED)
include(Catch)

# The main is Catch2's own: Debian's catch2 package ships it prebuilt (Catch2::Catch2WithMain), which saves
# compiling Catch2's implementation (the most expensive file of the tests) in every build; without it,
# catch_main.cpp compiles it once. fe_traps.cpp switches on the floating-point traps before main().
add_library(paintsph_test_main OBJECT fe_traps.cpp)
if(TARGET Catch2::Catch2WithMain)
  target_link_libraries(paintsph_test_main PUBLIC Catch2::Catch2WithMain)
else()
  target_sources(paintsph_test_main PRIVATE catch_main.cpp)
endif()
target_link_libraries(paintsph_test_main PUBLIC Catch2::Catch2 paintsph_shared)
if(PAINTSPH_TSAN)
  # Under ThreadSanitizer every test runs its parallel loops on a std::thread pool (tsan_tasks.cpp): TSan does not
  # see the synchronisation inside Debian's uninstrumented libtbb, so oneTBB's hand-overs would read as races.
  target_sources(paintsph_test_main PRIVATE tsan_tasks.cpp)
  target_compile_definitions(paintsph_test_main PUBLIC PAINTSPH_TEST_TSAN=1)
endif()
paintsph_configure_program(paintsph_test_main)

# counting_new.cpp replaces the global operator new: in a unity build it stays a translation unit of its own,
# as before, so the test code around it is compiled without the replacement's definition in view.
set_source_files_properties(allocation/counting_new.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

file(GLOB _test_dirs LIST_DIRECTORIES true RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}" CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*")
foreach(_dir IN LISTS _test_dirs)
  if(NOT IS_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/${_dir}" OR _dir STREQUAL "consumer" OR _dir STREQUAL "fuzz")
    continue()
  endif()
  file(GLOB_RECURSE _srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${_dir}/*.cpp")
  if(PAINTSPH_TSAN)
    # The ThreadSanitizer pass builds only the files with [threads] test cases (and runs only those cases).
    set(_threaded)
    foreach(_src IN LISTS _srcs)
      file(STRINGS "${_src}" _tagged REGEX "\\[threads\\]")
      if(_tagged)
        list(APPEND _threaded "${_src}")
      endif()
    endforeach()
    set(_srcs ${_threaded})
  endif()
  if(NOT _srcs)
    continue()
  endif()
  set(_exe test_${_dir})
  add_executable(${_exe} ${_srcs})
  target_link_libraries(${_exe} PRIVATE paintsph_test_main paintsph_shared Catch2::Catch2)
  target_include_directories(${_exe} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  paintsph_configure_program(${_exe})
  if(PAINTSPH_UNITY_BUILD)
    # Up to 8 files per translation unit: every folder is one today (the largest has 6 files).
    set_target_properties(${_exe} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  endif()
  # ctest -j starts the tests with the highest COST first. A clean build has no timing history, so without
  # this the slowest folders (registered last, alphabetically) would start last and leave one core idle at the
  # end of the sanitizer pass while a minutes-long validation case runs alone.
  set(_cost 0)
  if(_dir STREQUAL "validation")
    set(_cost 100)
  elseif(_dir STREQUAL "scenes" OR _dir STREQUAL "forces" OR _dir STREQUAL "simulation" OR _dir STREQUAL "pressure"
         OR _dir STREQUAL "allocation")
    set(_cost 50)
  endif()
  set(_spec)
  if(PAINTSPH_TSAN)
    set(_spec TEST_SPEC "[threads]")
  elseif(PAINTSPH_SANITIZE)
    # The [long] cases (physics validations and a drift check of thousands of sub-steps each: 36-171 s apiece
    # under ASan, where measured) run in the Release pass only; the sanitizer pass runs every other case, and
    # those cover the same code.
    set(_spec TEST_SPEC "~[long]~[.]")  # ~[.]: an explicit spec would otherwise take in the hidden cases
  endif()
  catch_discover_tests(${_exe} TEST_PREFIX "${_dir}: " DISCOVERY_TIMEOUT 60 ${_spec}
    PROPERTIES ENVIRONMENT "PAINTSPH_SOURCE_DIR=${PROJECT_SOURCE_DIR}" COST ${_cost})
endforeach()

if(NOT PAINTSPH_TSAN)
  add_subdirectory(consumer)
endif()
