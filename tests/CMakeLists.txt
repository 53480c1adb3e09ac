# Integration tests: multi-process graphs, sim in the loop, log replay.
quadsag_add_subdirectories()
