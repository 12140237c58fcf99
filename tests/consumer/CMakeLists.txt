# Consumer projects are added by the packaging work (find_package and add_subdirectory).
