# Result files: HDF5 (+ XDMF sidecar for ParaView) written through the ResultSink interface.
add_library(liqsph_io STATIC
  hdf5_handles.cpp
  hdf5_primitives.cpp
  probe_recorder.cpp
  xdmf_writer.cpp
  snapshot_index.cpp
  hdf5_writer.cpp
  results_replay.cpp)
target_include_directories(liqsph_io PUBLIC ${PROJECT_SOURCE_DIR})
# checkpoint() and resume() go through the core's checkpoint files (core/sim/checkpoint.hpp).
target_link_libraries(liqsph_io PUBLIC liqsph_core)
if(TARGET HDF5::HDF5)
  target_link_libraries(liqsph_io PUBLIC HDF5::HDF5)
else()
  target_include_directories(liqsph_io SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
  target_link_libraries(liqsph_io PUBLIC ${HDF5_C_LIBRARIES})
  target_compile_definitions(liqsph_io PUBLIC ${HDF5_DEFINITIONS})
endif()
