target_sources(flexmech PRIVATE IntegratorSettings.cpp ProgressBar.cpp SimulationRunner.cpp VtkSeriesWriter.cpp
                               PolylineDecorations.cpp)
