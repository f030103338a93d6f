# One test binary per module folder; tests whose suite name ends in Long / Stress get those labels.
include(GoogleTest)
function(vibrobed_test_binary name dir libs)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cpp)
  if(NOT srcs)
    return()
  endif()
  file(GLOB support CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
  add_executable(${name} ${srcs} ${support})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${libs} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE VIBROBED_BINARY="$<TARGET_FILE:vibrobed>")
  # the timed tests of the default suite (the PIV rates of the issue, the intruder list's speed-up)
  # run alone: beside another test on the 2 cores the same code measured 30 % fewer PIV windows per
  # CPU-second (session 23: 15,700 against 23,700 alone), and the intruder list's 0.4 s of interleaved
  # timing read 1.15 of the plain species' rate against 1.7-2.0 alone
  set(timed "Piv.SpeedWindowsPerSecond:Piv.CameraSizedPairTakesAboutASecondOnTwoThreads:Intruder.OwnListKeepsTheBedFast")
  gtest_discover_tests(${name} TEST_FILTER "-*Long.*:*Stress.*:${timed}" DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 900)
  gtest_discover_tests(${name} TEST_FILTER "${timed}" DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
  gtest_discover_tests(${name} TEST_FILTER "*Long.*-*Long.Sandwich*:*Long.Convection*:*Long.GasVibro*:*Long.CollapseDepth*" TEST_PREFIX "long." DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS long TIMEOUT 7200)
  # S4 and S5 at thesis size: 10 s of a 30,000-particle bed (2 h 8 min on 2 quiet cores in session 9,
  # 3-3.5 h at the 0.00081-0.00095 simulated s per wall s of sessions 21-22) after a 21 min μ = 0 point, four
  # 4-7 s runs of a 21,500-particle bed (~1 h); S6: four 9 s runs of 19,500 beads (68-93 min each by hand, two at a time: ~2 h 45 min);
  # S7: three 0.35 s runs (0.2 s of it settling) of 79,000 beads, one thread each on the 2 cores (1 h 40 min under ctest, session 20).
  # 6 h: S4 at the slower pace needs ~3 h 50 min, too close to 4 h
  gtest_discover_tests(${name} TEST_FILTER "*Long.Sandwich*:*Long.Convection*:*Long.GasVibro*:*Long.CollapseDepth*" TEST_PREFIX "long." DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS long TIMEOUT 21600)
  gtest_discover_tests(${name} TEST_FILTER "*Stress.*" TEST_PREFIX "stress." DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS stress TIMEOUT 3600)
endfunction()
vibrobed_test_binary(sim_tests sim vibrobed_sim)
vibrobed_test_binary(render_tests render vibrobed_render)
vibrobed_test_binary(app_tests app vibrobed_app)
