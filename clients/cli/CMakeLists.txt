# `liqsph`: the command-line front end (run, validate).
add_executable(liqsph main.cpp progress_printer.cpp)
target_link_libraries(liqsph PRIVATE liqsph_api liqsph_io liqsph_core)
install(TARGETS liqsph RUNTIME DESTINATION bin)
