# The tutorial's programs (examples/tutorial/*.md); tests/test_tutorial.py runs them.
add_executable(tutorial_shaft_modes shaft_modes.cpp)
target_link_libraries(tutorial_shaft_modes PRIVATE flexmech_element)
target_compile_options(tutorial_shaft_modes PRIVATE -Wall -Wextra)
add_executable(tutorial_sliding_joint sliding_joint.cpp)
target_link_libraries(tutorial_sliding_joint PRIVATE flexmech_scene)
target_compile_options(tutorial_sliding_joint PRIVATE -Wall -Wextra)
