find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per component, named after it; the label says which layer
# it exercises ("element": pure Eigen, "simbody": Simbody parts).
function(flexmech_add_labelled_test label name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE flexmech GTest::gtest_main ${ARGN})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label})
endfunction()
function(flexmech_add_test name)
  flexmech_add_labelled_test(element ${name} ${ARGN})
endfunction()
function(flexmech_add_simbody_test name)
  flexmech_add_labelled_test(simbody ${name} ${ARGN})
endfunction()

flexmech_add_test(test_Material)
flexmech_add_test(test_ShapeFunctions)
flexmech_add_test(test_TimoshenkoElement)
flexmech_add_test(test_NodeMass flexmech_validation_support)
flexmech_add_test(test_ModalSolver flexmech_analytic flexmech_validation_support)
flexmech_add_test(test_ModalBasis flexmech_validation_support)
flexmech_add_test(test_BeamModel flexmech_validation_support)
flexmech_add_test(test_ExactBeam flexmech_analytic)
flexmech_add_test(test_SpeedProfile)

# The installed CMake package works for a separate project.
add_test(NAME InstallConsumer.FindPackageBuildAndRun
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install_consumer
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer
                 -DSCENE=${PROJECT_SOURCE_DIR}/examples/scenes/paper_geared_rotor.toml
                 -DPYTHON=${FLEXMECH_PYTHON_EXECUTABLE}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer/run.cmake)
set_tests_properties(InstallConsumer.FindPackageBuildAndRun PROPERTIES LABELS "install;no-sanitize" TIMEOUT 600)
# The installed C++ examples (examples/motor_slider_crank.cpp, three_shaft_gearbox.cpp)
# built against the installed package and run: each asserts its energy balance.
if(FLEXMECH_BUILD_EXAMPLES)
  add_test(NAME InstalledExamples.BuildAgainstThePrefixAndRun
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/installed_examples
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install_examples.cmake)
  set_tests_properties(InstalledExamples.BuildAgainstThePrefixAndRun PROPERTIES
                       LABELS "install;examples;no-sanitize" TIMEOUT 900)
endif()

# The element layer's promise, no Simbody, checked on the built library.
add_test(NAME ElementLayer.BuiltLibraryHasNoSimbody
         COMMAND ${CMAKE_COMMAND} -DLIBRARY=$<TARGET_FILE:flexmech_element>
                 "-DLINKS=$<JOIN:$<TARGET_PROPERTY:flexmech_element,INTERFACE_LINK_LIBRARIES>,|>"
                 -DNM=${CMAKE_NM} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_simbody.cmake)
set_tests_properties(ElementLayer.BuiltLibraryHasNoSimbody PROPERTIES LABELS "element;install")
# The library holds no data of the paper's machine (validation/paper/ does) and no
# reference a user cannot follow (private notes, issue numbers): every file under plugin/,
# and the rules themselves on a fixture whose lines say whether they must be flagged.
add_test(NAME LibrarySources.HoldNoPaperDataOrPrivateReferences
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_library_sources.py ${PROJECT_SOURCE_DIR}/plugin)
add_test(NAME LibrarySources.RulesFlagExactlyTheFixturesBadLines
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_library_sources.py --self-test
                 ${CMAKE_CURRENT_SOURCE_DIR}/library_sources_fixture)
set_tests_properties(LibrarySources.HoldNoPaperDataOrPrivateReferences LibrarySources.RulesFlagExactlyTheFixturesBadLines
                     PROPERTIES LABELS "install;python;no-sanitize" TIMEOUT 60)

flexmech_add_simbody_test(test_FlexibleShaft)
# The description a shaft and a rod share: one set of checks and messages, the node inertias.
flexmech_add_simbody_test(test_BeamDescription)
# Their element force (stiffness and stiffness-proportional damping).
flexmech_add_simbody_test(test_BeamElasticForce)
flexmech_add_simbody_test(test_EnergyAccount flexmech_paper)
flexmech_add_test(test_SceneReader flexmech_scene)

# The plot script (Debian's python3 with matplotlib) makes its PNGs from CSV.
add_test(NAME FlexmechPlot.MakesPngsFromCsv
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_flexmech_plot.py)
set_tests_properties(FlexmechPlot.MakesPngsFromCsv PROPERTIES LABELS "python;no-sanitize" TIMEOUT 300)
flexmech_add_simbody_test(test_RotorModal flexmech_validation_support flexmech_paper)
flexmech_add_simbody_test(test_RotorModel)
flexmech_add_simbody_test(test_GearMesh flexmech_paper)
flexmech_add_simbody_test(test_NodeMobilizer)
flexmech_add_test(test_SimulationRunner)
# The implicit generalized-alpha stepper (issue 14): order, energy, joint residual,
# Newton failures, the stiff node rod.
flexmech_add_test(test_GeneralizedAlphaStepper flexmech_scene)
target_compile_definitions(test_GeneralizedAlphaStepper PRIVATE FLEXMECH_EXAMPLE_SCENES_DIR="${PROJECT_SOURCE_DIR}/examples/scenes")
flexmech_add_test(test_QuickReturnGeometry)
flexmech_add_test(test_RodCenterline)
flexmech_add_simbody_test(test_FlexibleRod flexmech_paper)
flexmech_add_simbody_test(test_SlidingJoint flexmech_validation_support flexmech_paper)
flexmech_add_test(test_ReferenceFormulation flexmech_reference)
flexmech_add_test(test_SceneModel flexmech_scene flexmech_paper)
# Issue 17 analyses: statics, frequency response, log decrement and stability.
flexmech_add_simbody_test(test_StaticAnalysis flexmech_scene)
flexmech_add_simbody_test(test_FrequencyResponse flexmech_scene)
flexmech_add_simbody_test(test_StabilityMap flexmech_scene)
target_compile_definitions(test_SceneModel PRIVATE
  FLEXMECH_TEST_SCENES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenes"
  FLEXMECH_EXAMPLE_SCENES_DIR="${PROJECT_SOURCE_DIR}/examples/scenes")
flexmech_add_simbody_test(test_RotaryLoad)
# Several drives and loads, speed profiles, run-up and the work probes (issue 17).
flexmech_add_test(test_SceneLoads flexmech_scene)
target_compile_definitions(test_SceneLoads PRIVATE FLEXMECH_TEST_SCENES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenes")
flexmech_add_simbody_test(test_SceneBodies flexmech_scene)
# Shafts along any axis ([[shafts]] axis).
flexmech_add_simbody_test(test_ShaftAxis flexmech_scene)
target_compile_definitions(test_ShaftAxis PRIVATE FLEXMECH_EXAMPLE_SCENES_DIR="${PROJECT_SOURCE_DIR}/examples/scenes")
target_compile_definitions(test_SceneBodies PRIVATE FLEXMECH_EXAMPLE_SCENES_DIR="${PROJECT_SOURCE_DIR}/examples/scenes")

# The flexmech command end to end (exit codes, records, reruns from a record).
add_test(NAME FlexmechCli.ExitCodesRecordsAndReruns
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_flexmech_cli.py
                 $<TARGET_FILE:flexmech_cli> ${PROJECT_SOURCE_DIR}/examples/scenes)
set_tests_properties(FlexmechCli.ExitCodesRecordsAndReruns PROPERTIES LABELS "python;cli" TIMEOUT 600)
# Bad input and faults (issue 15): a generated corpus of a few hundred bad inputs, each
# exit 2 naming the place with nothing written; SIGTERM/SIGINT part way, unwritable
# outputs and the CPU limit, each exit 1 with its rows and record.
add_test(NAME FlexmechCli.MalformedInputExits2NamingThePlaceAndWritesNothing
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_flexmech_malformed.py
                 $<TARGET_FILE:flexmech_cli> ${PROJECT_SOURCE_DIR}/examples/scenes
                 ${CMAKE_CURRENT_SOURCE_DIR}/scenes/malformed)
set_tests_properties(FlexmechCli.MalformedInputExits2NamingThePlaceAndWritesNothing
                     PROPERTIES LABELS "python;cli;malformed" TIMEOUT 300)
# Modal scenes (issue 13) against the node-body model, reduced windows.
add_test(NAME FlexmechModal.ModalScenesAgreeWithTheNodeModelAndConverge
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_modal_scenes.py
                 $<TARGET_FILE:flexmech_cli> ${PROJECT_SOURCE_DIR}/examples/scenes)
set_tests_properties(FlexmechModal.ModalScenesAgreeWithTheNodeModelAndConverge PROPERTIES
                     LABELS "python;cli;study;no-sanitize" TIMEOUT 600)
# Issue 17's analyses and plots through the commands: static, response --force, log
# decrement and stability map, mode-shape and orbit plots, the GIF's views.
add_test(NAME FlexmechAnalyses.StaticFrfStabilityAndPlots
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_flexmech_analyses.py
                 $<TARGET_FILE:flexmech_cli> ${PROJECT_SOURCE_DIR}/examples/scenes)
set_tests_properties(FlexmechAnalyses.StaticFrfStabilityAndPlots PROPERTIES LABELS "python;cli;no-sanitize" TIMEOUT 600)
add_test(NAME FlexmechCli.FaultsKeepRowsAndRecords
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_flexmech_faults.py
                 $<TARGET_FILE:flexmech_cli> ${PROJECT_SOURCE_DIR}/examples/scenes)
set_tests_properties(FlexmechCli.FaultsKeepRowsAndRecords PROPERTIES LABELS "python;cli" TIMEOUT 300)
flexmech_add_simbody_test(test_QuickReturnMechanism flexmech_analytic flexmech_validation_support flexmech_paper)

# Sweeps on local cores and under mpirun (2 ranks), resume and failed points.
add_test(NAME FlexmechSweep.LocalMpiResumeAndFailures
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_flexmech_sweep.py
                 $<TARGET_FILE:flexmech_cli> ${PROJECT_SOURCE_DIR}/examples/scenes)
set_tests_properties(FlexmechSweep.LocalMpiResumeAndFailures PROPERTIES LABELS "python;cli;mpi;no-sanitize" TIMEOUT 600)
flexmech_add_simbody_test(test_PolylineDecorations flexmech_scene flexmech_paper)
target_compile_definitions(test_PolylineDecorations PRIVATE FLEXMECH_EXAMPLE_SCENES_DIR="${PROJECT_SOURCE_DIR}/examples/scenes")

# run --visualize without a display, with a broken one, and on Xvfb.
add_test(NAME FlexmechVisualize.FailsClearlyWithoutDisplayAndShowsFramesOnXvfb
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_flexmech_visualize.py
                 $<TARGET_FILE:flexmech_cli> ${PROJECT_SOURCE_DIR}/examples/scenes)
set_tests_properties(FlexmechVisualize.FailsClearlyWithoutDisplayAndShowsFramesOnXvfb
                     PROPERTIES LABELS "python;cli;no-sanitize" TIMEOUT 600)

# Stability at the extremes, reduced grid (issue 8; the full grid is
# validation/stability/stability.py without --reduced): every point ends with a
# bounded residual and no NaN, or with a clear failure and the documented exit code.
add_test(NAME StabilityStudy.ReducedGridEndsInResultsOrClearFailures
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/validation/stability/stability.py
                 $<TARGET_FILE:flexmech_cli> ${PROJECT_SOURCE_DIR}/examples/scenes
                 ${CMAKE_CURRENT_BINARY_DIR}/stability_reduced --reduced)
set_tests_properties(StabilityStudy.ReducedGridEndsInResultsOrClearFailures
                     PROPERTIES LABELS "study;no-sanitize" TIMEOUT 300)
# Modes of the quick-return mechanism coupled to the geared rotor (CoupledModes.h).
flexmech_add_simbody_test(test_CoupledModes flexmech_scene flexmech_paper)
target_compile_definitions(test_CoupledModes PRIVATE FLEXMECH_EXAMPLE_SCENES_DIR="${PROJECT_SOURCE_DIR}/examples/scenes")

# The parameter study's claim measures (RMS, amplitude at a frequency, residual
# oscillation) on synthetic signals with known answers.
add_test(NAME ParameterStudy.ClaimMetricsOnSyntheticSignals
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_parameter_study_metrics.py)
set_tests_properties(ParameterStudy.ClaimMetricsOnSyntheticSignals PROPERTIES LABELS "python;no-sanitize" TIMEOUT 120)
# The reference formulation reads the Simbody model's scene files (issue 6).
flexmech_add_simbody_test(test_ReferenceScene flexmech_reference_scene)
target_compile_definitions(test_ReferenceScene PRIVATE FLEXMECH_EXAMPLE_SCENES_DIR="${PROJECT_SOURCE_DIR}/examples/scenes")
# The scene schema against both readers (issue 15): every documented key accepted,
# unknown keys refused naming file:line:key.
flexmech_add_simbody_test(test_SceneSchema flexmech_scene flexmech_reference_scene)
target_compile_definitions(test_SceneSchema PRIVATE FLEXMECH_EXAMPLE_SCENES_DIR="${PROJECT_SOURCE_DIR}/examples/scenes")
# `flexmech keys` prints every key of the schema.
flexmech_add_labelled_test(cli test_FlexmechKeys flexmech_scene)
target_compile_definitions(test_FlexmechKeys PRIVATE FLEXMECH_CLI_EXE="$<TARGET_FILE:flexmech_cli>")
add_dependencies(test_FlexmechKeys flexmech_cli)
if(FLEXMECH_BUILD_VALIDATION)
  # Reduced refinement study: Simbody model against the reference (issue 6).
  add_executable(test_ReferenceComparison test_ReferenceComparison.cpp)
  target_link_libraries(test_ReferenceComparison PRIVATE flexmech_model_comparison GTest::gtest_main)
  target_compile_options(test_ReferenceComparison PRIVATE -Wall -Wextra)
  target_compile_definitions(test_ReferenceComparison PRIVATE
    FLEXMECH_EXAMPLE_SCENES_DIR="${PROJECT_SOURCE_DIR}/examples/scenes")
  add_test(NAME ReferenceComparison.RefinementStudyReduced COMMAND test_ReferenceComparison)
  set_tests_properties(ReferenceComparison.RefinementStudyReduced PROPERTIES LABELS "study;no-sanitize" TIMEOUT 300)
endif()
# Rod momentum balance against the reactions at A and at the joint.
flexmech_add_simbody_test(test_MechanismReactions flexmech_scene flexmech_validation_support flexmech_paper)
target_compile_definitions(test_MechanismReactions PRIVATE FLEXMECH_EXAMPLE_SCENES_DIR="${PROJECT_SOURCE_DIR}/examples/scenes")
# Reduced coupled convergence study (validation/mechanism_convergence.cpp): numerical, not
# a memory check, so the sanitizer pass skips it.
# One ctest entry (not gtest discovery) so that it carries both labels.
add_executable(test_CoupledConvergence test_CoupledConvergence.cpp)
target_link_libraries(test_CoupledConvergence PRIVATE flexmech_scene flexmech_validation_support GTest::gtest_main)
target_compile_options(test_CoupledConvergence PRIVATE -Wall -Wextra)
target_compile_definitions(test_CoupledConvergence PRIVATE FLEXMECH_EXAMPLE_SCENES_DIR="${PROJECT_SOURCE_DIR}/examples/scenes")
add_test(NAME CoupledConvergence.TipDeflectionConvergesWithElements COMMAND test_CoupledConvergence)
set_tests_properties(CoupledConvergence.TipDeflectionConvergesWithElements PROPERTIES LABELS "study;no-sanitize" TIMEOUT 600)

# The paper's parameter study (Figs. 7-16, ten claims), reduced: a 0.025 s window and
# fewer points; fails when a run fails, a probe is NaN or a claim's verdict differs from
# the one recorded in validation/parameter_study/claims.py. The full study:
# /usr/bin/python3 validation/parameter_study/run_study.py --flexmech build/plugin/cli/flexmech
# (here, not in validation/: CTest is enabled after that folder is read).
if(FLEXMECH_BUILD_VALIDATION)
  add_test(NAME ParameterStudy.ReducedClaimsKeepTheirVerdicts
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/validation/parameter_study/run_study.py
                   --reduced --check --fresh --jobs 2 --flexmech $<TARGET_FILE:flexmech_cli>
                   --out ${CMAKE_CURRENT_BINARY_DIR}/parameter_study_reduced/report
                   --work ${CMAKE_CURRENT_BINARY_DIR}/parameter_study_reduced/runs)
  set_tests_properties(ParameterStudy.ReducedClaimsKeepTheirVerdicts PROPERTIES
                       LABELS "study;no-sanitize" TIMEOUT 900 PROCESSORS 2)
endif()
# Every public header under `using namespace SimTK;` and flexmech's using-directive,
# with the API's fixed-size Eigen types used after the directive (issue 16).
# The header list is generated from the tree (every plugin/include/flexmech/**.h and
# the generated Version.h), so a new public header cannot be left out of the test.
file(GLOB_RECURSE flexmech_public_headers CONFIGURE_DEPENDS
     RELATIVE ${PROJECT_SOURCE_DIR}/plugin/include ${PROJECT_SOURCE_DIR}/plugin/include/flexmech/*.h)
list(SORT flexmech_public_headers)
list(LENGTH flexmech_public_headers flexmech_public_header_count)
set(flexmech_all_headers "// Generated by tests/CMakeLists.txt: every public header of flexmech.\n#include \"flexmech/Version.h\"\n")
foreach(header IN LISTS flexmech_public_headers)
  string(APPEND flexmech_all_headers "#include \"${header}\"\n")
endforeach()
string(APPEND flexmech_all_headers "#define FLEXMECH_PUBLIC_HEADER_COUNT ${flexmech_public_header_count}\n")
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/AllPublicHeaders.h CONTENT "${flexmech_all_headers}")
flexmech_add_simbody_test(test_PublicApiUnderUsingNamespaceSimTK flexmech_scene)
target_include_directories(test_PublicApiUnderUsingNamespaceSimTK PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(test_PublicApiUnderUsingNamespaceSimTK PRIVATE
  FLEXMECH_PUBLIC_INCLUDE_DIR="${PROJECT_SOURCE_DIR}/plugin/include")
# Simbody's headers included with NDEBUG before flexmech's are refused at compile time
# (SimbodyHeaders.h), not left to crash in State's inline functions.
add_executable(compile_fail_simbody_before_flexmech EXCLUDE_FROM_ALL compile_fail/simbody_before_flexmech.cpp)
target_link_libraries(compile_fail_simbody_before_flexmech PRIVATE flexmech)
target_compile_definitions(compile_fail_simbody_before_flexmech PRIVATE NDEBUG)
add_test(NAME SimbodyHeaders.IncludedWithNdebugBeforeFlexmechIsRefused
         COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target compile_fail_simbody_before_flexmech)
set_tests_properties(SimbodyHeaders.IncludedWithNdebugBeforeFlexmechIsRefused PROPERTIES
  LABELS "simbody;no-sanitize" TIMEOUT 300
  PASS_REGULAR_EXPRESSION "Simbody's headers were included with NDEBUG before flexmech's")

# The Python module (issue 18), by pytest (Debian python3-pytest) on the package the
# build put in build/python: runs, modes and Campbell diagrams equal the CLI's,
# overrides, errors, interruption, sweeps, the element layer and the plots; and a
# thousand short runs in one process within a stated growth of the resident set.
# no-sanitize: the sanitizer tree does not build the module (FLEXMECH_PYTHON is off there).
if(TARGET flexmech_python)
  set(python_env "PYTHONPATH=${FLEXMECH_PYTHON_DIR}" "FLEXMECH_CLI=$<TARGET_FILE:flexmech_cli>"
                 "FLEXMECH_SCENES=${PROJECT_SOURCE_DIR}/examples/scenes" "PYTHONDONTWRITEBYTECODE=1")
  add_test(NAME Python.AgreesWithTheCliAndStopsCleanly
           COMMAND ${FLEXMECH_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/python/test_flexmech_python.py)
  add_test(NAME Python.ThousandRunsKeepTheResidentSetBounded
           COMMAND ${FLEXMECH_PYTHON_EXECUTABLE} -m pytest -q -s -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/python/test_flexmech_memory.py)
  add_test(NAME Python.ExamplesRun
           COMMAND ${FLEXMECH_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/python/test_examples.py)
  set_tests_properties(Python.AgreesWithTheCliAndStopsCleanly Python.ThousandRunsKeepTheResidentSetBounded
                       Python.ExamplesRun
                       PROPERTIES LABELS "python;no-sanitize" TIMEOUT 300 ENVIRONMENT "${python_env}")
endif()
# The tutorial (examples/tutorial, issue 16): every code block is a source file's region,
# every program and command it shows runs (short runs), and each chapter's physics holds.
# Needs the example and validation programs (tutorial_*, compare_models).
if(FLEXMECH_BUILD_EXAMPLES AND FLEXMECH_BUILD_VALIDATION)
  add_test(NAME Tutorial.CodeBlocksAreSourcesAndProgramsRun
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/examples/tutorial/check_tutorial.py
                   ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  set_tests_properties(Tutorial.CodeBlocksAreSourcesAndProgramsRun PROPERTIES
                       LABELS "tutorial;python;cli;no-sanitize" TIMEOUT 300)
endif()

# Formatting (.clang-format at the top): every tracked .h/.cpp under plugin/, tests/,
# examples/ and validation/.
find_program(FLEXMECH_CLANG_FORMAT NAMES clang-format-14 clang-format)
add_test(NAME FormatCheck.TrackedSourcesAreFormatted
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DCLANG_FORMAT=${FLEXMECH_CLANG_FORMAT}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_format.cmake)
set_tests_properties(FormatCheck.TrackedSourcesAreFormatted PROPERTIES LABELS "format;no-sanitize" TIMEOUT 300)
