include(GoogleTest)
add_subdirectory(engine)
add_subdirectory(analysis)
add_subdirectory(study)
