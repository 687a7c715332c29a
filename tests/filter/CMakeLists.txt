# tests/filter/: one folder per filter component.
semsafe_add_subdirectories()
