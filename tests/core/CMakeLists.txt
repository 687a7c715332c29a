# tests/core/: output folders and files (no command deletes or overwrites what it did not create),
# and the key checks every loader shares.
semsafe_gtest(core_tests SOURCES output_dir_test.cpp key_check_test.cpp DEPS semsafe_core)
