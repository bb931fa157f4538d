# Scene files (TOML) for the flexmech command. A library of its own so that users
# of the Simbody parts do not need a TOML parser. Installed and exported as
# flexmech::scene; SceneReader.h includes toml.hpp, so toml11 is a public dependency
# (found for consumers by flexmechConfig.cmake).
find_package(toml11 3 REQUIRED)
add_library(flexmech_scene SceneReader.cpp SceneSchema.cpp SceneSchemaWalk.cpp SceneSchemaMarkdown.cpp SceneModel.cpp SceneLoads.cpp
            SceneStaticLoads.cpp SceneBodies.cpp SceneShaftAxis.cpp)
add_library(flexmech::scene ALIAS flexmech_scene)
target_link_libraries(flexmech_scene PUBLIC flexmech toml11::toml11)
target_compile_options(flexmech_scene PRIVATE -Wall -Wextra)
set_target_properties(flexmech_scene PROPERTIES EXPORT_NAME scene POSITION_INDEPENDENT_CODE ON)
