# tests/ mirrors the source tree; each area adds its GoogleTest executables.
semsafe_add_subdirectories()
