# The role graph on the real tree, and the checker shown to catch a violation (a fixture learner file that includes a
# coordinator header).
add_test(NAME Architecture.IncludesFollowTheRoleGraph
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.cmake)
add_test(NAME Architecture.CheckerReportsAnIncludeAcrossRoles
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/violation_fixture
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.cmake)
# Passes only if the checker names the fixture's one bad include (line 5) and fails the run because of it.
set_tests_properties(Architecture.CheckerReportsAnIncludeAcrossRoles PROPERTIES
  PASS_REGULAR_EXPRESSION "reaches_into_coordinator.cc:5 includes coordinator/archive.h: learner may include only[^\n]*\n.*1 include\\(s\\) cross the role graph")
