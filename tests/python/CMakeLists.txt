# The Python side (python/talus, analysis/plots) on stores and run files that the talus binary writes in the
# test (TALUS_BIN: test_talus_files, test_doc_commands, test_figures.FromTalusRun) and on fixture stores the
# tests make, run with Debian's
# /usr/bin/python3 (which sees python3-h5py, -numpy, -scipy, -matplotlib, -pandas); one ctest per test class.
find_program(TALUS_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(TALUS_SYSTEM_PYTHON)
  foreach(spec reader:test_reader talus_files:test_talus_files doc_commands:test_doc_commands fits:test_fits
          paper:test_figures.Paper tracked_files:test_figures.TrackedFiles
          speed_accuracy:test_figures.SpeedAccuracy figures_talus_run:test_figures.FromTalusRun
          models:test_models bench_scaling:test_figures.BenchScaling)
    string(REPLACE ":" ";" parts ${spec})
    list(GET parts 0 name)
    list(GET parts 1 target)
    add_test(NAME python_${name} COMMAND ${TALUS_SYSTEM_PYTHON} -m unittest -v ${target}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    set_tests_properties(python_${name} PROPERTIES LABELS python TIMEOUT 600
                         ENVIRONMENT "MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1;TALUS_BIN=$<TARGET_FILE:talus>")
  endforeach()
endif()
