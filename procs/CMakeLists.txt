# procs
