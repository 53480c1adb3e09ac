# find_package(quadsag) from an installed tree works for a downstream project.
add_test(NAME package_consumer
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_package_test.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(package_consumer PROPERTIES LABELS integration TIMEOUT 300
                     PASS_REGULAR_EXPRESSION "consumer: robot mass")
