# The CLI as a user meets it: help, and one-line errors with a non-zero exit for bad input.
add_test(NAME cli.bad_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_input_test.sh $<TARGET_FILE:semsafe>)
set_tests_properties(cli.bad_input PROPERTIES ENVIRONMENT "SEMSAFE_DATA_DIR=${PROJECT_SOURCE_DIR}" TIMEOUT 120)
# Data safety: no writing command deletes or overwrites a user's files; one process per output folder.
add_test(NAME cli.output_safety COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_output_safety_test.sh $<TARGET_FILE:semsafe>)
set_tests_properties(cli.output_safety PROPERTIES ENVIRONMENT "SEMSAFE_DATA_DIR=${PROJECT_SOURCE_DIR}" TIMEOUT 300)
# `semsafe synth` with scene labels holding commas, braces and quotes (--object, --objects-file).
add_test(NAME cli.synth_labels COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_synth_labels_test.sh $<TARGET_FILE:semsafe>)
set_tests_properties(cli.synth_labels PROPERTIES ENVIRONMENT "SEMSAFE_DATA_DIR=${PROJECT_SOURCE_DIR}" TIMEOUT 60)
