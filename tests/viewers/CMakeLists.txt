# The viewers, tested with the real programs on files talus writes in the test: ParaView opens a run's XDMF
# (paraview_xdmf.sh), LAMMPS and ASE read `talus export` (lammps_dump.sh, ase_xyz.sh), `make movie` draws a
# collapse (movie.sh). setup.sh installs them first where it can; a test whose program is missing skips
# (exit 77) and says why.
add_test(NAME viewers_setup COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/setup.sh)
set_tests_properties(viewers_setup PROPERTIES FIXTURES_SETUP viewers SKIP_RETURN_CODE 77 TIMEOUT 1000)
add_test(NAME viewers_paraview_xdmf
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/paraview_xdmf.sh $<TARGET_FILE:talus> ${CMAKE_CURRENT_BINARY_DIR}/paraview)
set_tests_properties(viewers_paraview_xdmf PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 FIXTURES_REQUIRED viewers)
add_test(NAME viewers_movie
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/movie.sh $<TARGET_FILE:talus> ${CMAKE_CURRENT_BINARY_DIR}/movie)
set_tests_properties(viewers_movie PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED viewers)
# The exports, read by LAMMPS (read_dump) and ASE (ase.io.read), on files talus writes in the test.
foreach(name lammps_dump ase_xyz)
  add_test(NAME viewers_${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/${name}.sh $<TARGET_FILE:talus> ${CMAKE_CURRENT_BINARY_DIR}/${name})
  set_tests_properties(viewers_${name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 FIXTURES_REQUIRED viewers)
endforeach()
