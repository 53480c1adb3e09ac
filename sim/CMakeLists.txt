# The simulator: scenario files (sim/scenario), the ODE world (sim/world) and the process (sim/app).
quadsag_add_subdirectories()
